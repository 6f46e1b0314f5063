// Test helper: the first harmonics of silhouette edge points' offsets from the exact
// silhouette, as the edge tests (limb, camera tone) and issue 16's image diagnostic measure them.
#pragma once

#include <cmath>
#include <vector>

#include <Eigen/Dense>

#include "stereodock/geometry/camera.h"
#include "stereodock/geometry/sphere_silhouette.h"

namespace stereodock::report {

// Least squares of the edge points' radial offsets from the exact silhouette ellipse `e` on
// a + b_x cos + b_y sin of the direction, px: (mean offset a, x shift of the edges' centre b_x).
inline Eigen::Vector2d EdgeOffsetAndShiftX(const geometry::PinholeCamera& cam, const geometry::SilhouetteEllipse& e,
                                           const std::vector<geometry::Vec2>& edges) {
  const geometry::Vec2 centre_px = cam.NormalizedToPixel(e.center);
  const geometry::Vec2 u = e.major_dir, v(-u.y(), u.x());
  Eigen::MatrixXd a(static_cast<Eigen::Index>(edges.size()), 3);
  Eigen::VectorXd b(static_cast<Eigen::Index>(edges.size()));
  for (std::size_t k = 0; k < edges.size(); ++k) {
    const geometry::Vec2 d = edges[k] - centre_px;
    const geometry::Vec2 rel = cam.PixelToNormalized(edges[k]) - e.center;
    const double rho = std::hypot(rel.dot(u) / e.semi_major, rel.dot(v) / e.semi_minor);
    const double angle = std::atan2(d.y(), d.x());
    a.row(static_cast<Eigen::Index>(k)) << 1.0, std::cos(angle), std::sin(angle);
    b[static_cast<Eigen::Index>(k)] = (1.0 - 1.0 / rho) * d.norm();
  }
  const Eigen::Vector3d x = a.colPivHouseholderQr().solve(b);
  return {x[0], x[1]};
}

}  // namespace stereodock::report
