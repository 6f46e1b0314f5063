// The field table of SearchSpace (docs/fitness.md §3 has the parametrisation).
#include "stereodock/estimation/search_space_fields.h"

namespace stereodock::estimation {

const params::Table<SearchSpace>& SearchSpaceFields() {
  using params::Range;
  using O = SearchSpace;
  static const params::Table<O> table = {
      params::Number<O>("x_min_m", &O::x_min_m, "m", Range::Above(0),
                        "search range along x_H (forward), lower end: in front of the cameras"),
      params::Number<O>("x_max_m", &O::x_max_m, "m", Range::Any(), "... upper end, above `x_min_m`"),
      params::Number<O>("y_min_m", &O::y_min_m, "m", Range::Any(), "along y_H (starboard), lower end"),
      params::Number<O>("y_max_m", &O::y_max_m, "m", Range::Any(), "... upper end, above `y_min_m`"),
      params::Number<O>("z_min_m", &O::z_min_m, "m", Range::Any(), "along z_H (down), lower end"),
      params::Number<O>("z_max_m", &O::z_max_m, "m", Range::Any(), "... upper end, above `z_min_m`"),
      params::Number<O>("epsilon_max", &O::epsilon_max, "–", Range{0, 0.5, true, true},
                        "bound on each of ε1, ε2, ε3 (0.15: ±17.25°)"),
      params::Choice<O>("dof", {"4", "6"}, [](const O& s) { return s.dof == SearchDof::kFour ? 0 : 1; },
                        [](O& s, int i) { s.dof = i == 0 ? SearchDof::kFour : SearchDof::kSix; },
                        "6: (x, y, z, ε1, ε2, ε3); 4: (x, y, z, ε3); the scenario's `estimator.dof`")
          .NotInFile(),
  };
  return table;
}

}  // namespace stereodock::estimation
