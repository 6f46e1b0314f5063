// Number cells of the report tables (sweep, validation): fixed decimals, and what stands for
// a figure that does not exist (NaN: no case, nothing detected).
#pragma once

#include <string>

namespace stereodock::report {

/// `v` with `digits` decimals (std::fixed); "" when v is NaN or infinite.
std::string FixedOrEmpty(double v, int digits);
/// As FixedOrEmpty, with `missing` (e.g. "—") in place of "".
std::string FixedOr(double v, int digits, const std::string& missing);

}  // namespace stereodock::report
