// The field table of FrameGuardOptions (docs/faults.md has the checks they tune).
#include "stereodock/estimation/frame_guard_fields.h"

namespace stereodock::estimation {

const params::Table<FrameGuardOptions>& FrameGuardFields() {
  using params::Range;
  using O = FrameGuardOptions;
  static const params::Table<O> table = {
      params::Number<O>("black_max_mean", &O::black_max_mean, "DN (0..255)", Range::ClosedOpen(0, 255),
                        "a frame whose mean intensity (over all pixels and channels) is at or below this is "
                        "`black`"),
      params::Integer<O>("frozen_after", &O::frozen_after, "repeats", Range::AtLeast(1),
                         "this many bit-identical repeats in a row of one camera's image count as `frozen` (1: "
                         "the first repeat)"),
  };
  return table;
}

}  // namespace stereodock::estimation
