// Number cells of the report tables.
#include "stereodock/report/number_format.h"

#include <cmath>
#include <iomanip>
#include <sstream>

namespace stereodock::report {

std::string FixedOrEmpty(double v, int digits) {
  if (!std::isfinite(v)) return "";
  std::ostringstream os;
  os << std::fixed << std::setprecision(digits) << v;
  return os.str();
}

std::string FixedOr(double v, int digits, const std::string& missing) {
  return std::isfinite(v) ? FixedOrEmpty(v, digits) : missing;
}

}  // namespace stereodock::report
