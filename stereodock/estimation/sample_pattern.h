// Fixed sample patterns of the fitness (docs/fitness.md §2): points in the unit disk (inner area) and
// in the ring 1 < rho <= outer_scale (outer area), expressed in the silhouette ellipse's own
// axes so that they scale and stretch with the projected sphere.
#pragma once

#include <vector>

namespace stereodock::estimation {

/// Points in ellipse-normalised coordinates (u along the major axis, v along the minor).
struct SamplePattern {
  std::vector<float> inner_u, inner_v;  ///< |(u, v)| <= 1
  std::vector<float> outer_u, outer_v;  ///< 1 < |(u, v)| <= outer_scale
};

/// Vogel (sunflower) spirals: area-uniform, deterministic, no clustering on any axis.
/// Inner points at rho = sqrt((k + 0.5) / n); ring points uniform in area over
/// (1, outer_scale]. Successive points turn by the golden angle.
SamplePattern MakeSunflowerPattern(int inner_points, int outer_points, double outer_scale);

}  // namespace stereodock::estimation
