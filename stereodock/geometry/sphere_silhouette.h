// Exact perspective silhouette of a sphere: the tangent cone from the camera centre cut by
// the normalized image plane z = 1 is an ellipse (docs/fitness.md §2). Its centre is NOT the
// projection of the sphere centre, and its major axis points away from the principal point.
#pragma once

#include <optional>
#include <vector>

#include "stereodock/geometry/camera.h"

namespace stereodock::geometry {

/// Ellipse in the normalized image plane: points c + a·cos(t)·u + b·sin(t)·v, where u is
/// the unit major-axis direction and v = (-u.y, u.x).
struct SilhouetteEllipse {
  Vec2 center = Vec2::Zero();
  Vec2 major_dir = Vec2::UnitX();
  double semi_major = 0.0;
  double semi_minor = 0.0;
};

/// Silhouette of the sphere with centre `center_C` (camera frame, m) and radius `radius_m`.
/// Empty unless the whole sphere lies in front of the camera plane (z > radius), the only
/// case in which the silhouette is a bounded ellipse.
///
/// With s = |(X, Y)|, Z the depth and r the radius (derivation in docs/fitness.md):
///   centre      = (X, Y) · Z / (Z² - r²)
///   semi-major  = r · sqrt(X² + Y² + Z² - r²) / (Z² - r²)   along (X, Y) / s
///   semi-minor  = r / sqrt(Z² - r²)
std::optional<SilhouetteEllipse> SphereSilhouette(const Vec3& center_C, double radius_m);

/// Signed angle (rad) between the ray `ray_C` (any length) and the sphere's tangent cone:
/// positive outside the silhouette, zero on it, negative inside.
double SilhouetteAngularResidual(const Vec3& ray_C, const Vec3& center_C, double radius_m);

/// `n` pixel points on the silhouette scaled by `scale` about its centre (scale 1 is the
/// silhouette itself), through the camera's distortion. For drawing and tests.
std::vector<Vec2> SilhouettePolyline(const PinholeCamera& camera, const SilhouetteEllipse& e,
                                     double scale, int n);

}  // namespace stereodock::geometry
