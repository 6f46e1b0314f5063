// The field table of a bubbles entry (docs/scenarios.md "disturbances", docs/rendering.md).
#include "stereodock/sim/disturbance_fields.h"

namespace stereodock::sim {

const params::Table<ImageDisturbanceParams::Bubbles>& BubblesFields() {
  using params::Range;
  using B = ImageDisturbanceParams::Bubbles;
  static const params::Table<B> table = {
      params::Number<B>("rate_per_s", &B::rate_per_s, "1/s", Range::Above(0),
                        "bubbles released per second (Poisson, mean `rate_per_s` · T per period)"),
      params::Number<B>("radius_min_m", &B::radius_min_m, "m", Range::Above(0),
                        "uniform radius range, lower end"),
      params::Number<B>("radius_max_m", &B::radius_max_m, "m", Range::Above(0),
                        "uniform radius range, upper end; not below `radius_min_m`"),
      params::Number<B>("rise_speed_mps", &B::rise_speed_mps, "m/s", Range::Above(0),
                        "upwards (−z_H); each bubble rises at the speed of the entry that released it"),
  };
  return table;
}

}  // namespace stereodock::sim
