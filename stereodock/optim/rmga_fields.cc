// The field table of RmgaOptions (docs/fitness.md §3 has the algorithm).
#include "stereodock/optim/rmga_fields.h"

namespace stereodock::optim {

const params::Table<RmgaOptions>& RmgaFields() {
  using params::Range;
  using O = RmgaOptions;
  static const params::Table<O> table = {
      params::Integer<O>("population_size", &O::population_size, "individuals", Range::AtLeast(3),
                         "individuals carried from frame to frame (paper Table 2)"),
      params::Integer<O>("bits_per_gene", &O::bits_per_gene, "bits", Range::Closed(1, 16),
                         "binary code, linear map onto the range"),
      params::Number<O>("selection_fraction", &O::selection_fraction, "–", Range::OpenClosed(0, 1),
                        "fittest fraction that breeds (elite included; at least 2 individuals)"),
      params::Number<O>("mutation_rate", &O::mutation_rate, "probability per child", Range::Closed(0, 1),
                        "one random bit flipped"),
      params::Flag<O>("elitism", &O::elitism, "best passes unchanged"),
  };
  return table;
}

}  // namespace stereodock::optim
