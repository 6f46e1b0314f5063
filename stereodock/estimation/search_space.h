// The pose search space of the RM-GA in the vehicle frame H (paper Table 2, docs/fitness.md §3) and
// the mapping between a GA candidate vector and a pose H_T_M.
// 6-DoF candidates are (x, y, z, ε1, ε2, ε3); 4-DoF candidates are (x, y, z, ε3) with
// ε1 = ε2 = 0 (roll and pitch assumed level, as the paper's controller does).
#pragma once

#include <string>
#include <vector>

#include "stereodock/geometry/pose.h"
#include "stereodock/optim/search_box.h"

namespace stereodock::estimation {

enum class SearchDof { kFour = 4, kSix = 6 };

struct SearchSpace {
  double x_min_m = 0.2, x_max_m = 1.0;    ///< m, along x_H (forward)
  double y_min_m = -0.4, y_max_m = 0.4;   ///< m, along y_H (starboard)
  double z_min_m = -0.2, z_max_m = 0.2;   ///< m, along z_H (down)
  double epsilon_max = 0.15;              ///< |ε_k| bound (0.15 = ±17.3°)
  SearchDof dof = SearchDof::kSix;

  bool IsValid(std::string* why) const;
  int dim() const { return static_cast<int>(dof); }
  optim::SearchBox Box() const;
  /// Candidate vector -> H_T_M.
  geometry::Isometry3 ToPose(const double* params) const;
  /// H_T_M -> candidate vector (4-DoF drops ε1, ε2).
  std::vector<double> FromPose(const geometry::Isometry3& H_T_M) const;
  /// True when the pose's parameters lie inside the box.
  bool Contains(const geometry::Isometry3& H_T_M) const;
};

}  // namespace stereodock::estimation
