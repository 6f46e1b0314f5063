// Geometric prediction of a mismatched estimate: project with the truth, triangulate and fit
// with the estimator's models.
#include "stereodock/report/mismatch_prediction.h"

#include <Eigen/Geometry>

#include "stereodock/common/check.h"

namespace stereodock::report {

using geometry::Isometry3;
using geometry::Vec3;

Vec3 TriangulateMidpoint(const Vec3& o0, const Vec3& d0, const Vec3& o1, const Vec3& d1) {
  // Minimise |o0 + s d0 - (o1 + t d1)|: the 2x2 normal equations.
  const Vec3 w = o0 - o1;
  const double a = d0.dot(d0), b = d0.dot(d1), c = d1.dot(d1), d = d0.dot(w), e = d1.dot(w);
  const double den = a * c - b * b;
  double s = 0.0, t = 0.0;
  if (std::abs(den) > 1e-15 * a * c) {
    s = (b * e - c * d) / den;
    t = (a * e - b * d) / den;
  } else {
    t = e / c;
  }
  return 0.5 * ((o0 + s * d0) + (o1 + t * d1));
}

Isometry3 PredictMismatchedPose(const geometry::StereoRig& true_rig, const geometry::StereoRig& estimator_rig,
                                const marker::MarkerModel& true_marker, const marker::MarkerModel& estimator_marker,
                                const Isometry3& H_T_M) {
  STEREODOCK_CHECK(true_marker.size() == estimator_marker.size() && true_marker.size() >= 3);
  const int n = true_marker.size();
  Eigen::Matrix3Xd model(3, n), seen(3, n);
  for (int i = 0; i < n; ++i) {
    const Vec3 p_H = H_T_M * true_marker.spheres[static_cast<std::size_t>(i)].center_M;
    Vec3 origin[2], dir[2];
    for (const auto side : geometry::kSides) {
      const int c = static_cast<int>(side);
      const auto px = true_rig.Project(side, p_H);
      STEREODOCK_CHECK(px.has_value());
      const Isometry3& H_T_C = estimator_rig.H_T_C(side);
      origin[c] = H_T_C.translation();
      dir[c] = H_T_C.linear() * estimator_rig.camera(side).PixelRay(*px);
    }
    seen.col(i) = TriangulateMidpoint(origin[0], dir[0], origin[1], dir[1]);
    model.col(i) = estimator_marker.spheres[static_cast<std::size_t>(i)].center_M;
  }
  Isometry3 T = Isometry3::Identity();
  T.matrix() = Eigen::umeyama(model, seen, false);
  return T;
}

}  // namespace stereodock::report
