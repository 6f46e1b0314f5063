// The field table of FitnessOptions (docs/fitness.md §2 has the function).
#include "stereodock/estimation/fitness_fields.h"

namespace stereodock::estimation {

const params::Table<FitnessOptions>& FitnessFields() {
  using params::Range;
  using O = FitnessOptions;
  static const params::Table<O> table = {
      params::Integer<O>("inner_points", &O::inner_points, "points per sphere and camera", Range::Closed(1, 4096),
                         "samples in the silhouette")
          .NotInFile(),
      params::Integer<O>("outer_points", &O::outer_points, "points per sphere and camera", Range::Closed(1, 4096),
                         "samples in the ring")
          .NotInFile(),
      params::Number<O>("outer_scale", &O::outer_scale, "× silhouette radius", Range::OpenClosed(1, 4),
                        "outer radius of the ring (docs/fitness.md §2)")
          .NotInFile(),
      params::Number<O>("outer_weight", &O::outer_weight, "–", Range::AtLeast(0), "w_out").NotInFile(),
  };
  return table;
}

}  // namespace stereodock::estimation
