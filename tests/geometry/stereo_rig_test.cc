// Stereo rig: the vehicle frame H derived from an OpenCV calibration (docs/frames.md, docs/files.md).
#include "stereodock/geometry/stereo_rig.h"

#include <random>

#include <gtest/gtest.h>

namespace stereodock::geometry {
namespace {

TEST(StereoRigTest, DefaultCamerasSitAtHalfBaselineEachSide) {
  const StereoRig rig = StereoRig::Default();
  EXPECT_NEAR(rig.baseline_m(), 0.16, 1e-15);
  // Camera centres in H: left at y = -b/2 (port), right at y = +b/2 (starboard).
  EXPECT_LT((rig.H_T_C(Side::kLeft).translation() - Vec3(0, -0.08, 0)).norm(), 1e-12);
  EXPECT_LT((rig.H_T_C(Side::kRight).translation() - Vec3(0, 0.08, 0)).norm(), 1e-12);
}

TEST(StereoRigTest, BothCamerasLookAlongPlusXOfH) {
  const StereoRig rig = StereoRig::Default();
  for (Side s : kSides) {
    const Vec3 optical_axis_H = rig.H_T_C(s).linear() * Vec3::UnitZ();
    EXPECT_LT((optical_axis_H - Vec3::UnitX()).norm(), 1e-12);
    // Image x (right) is starboard (+y_H), image y (down) is +z_H.
    EXPECT_LT((rig.H_T_C(s).linear() * Vec3::UnitX() - Vec3::UnitY()).norm(), 1e-12);
    EXPECT_LT((rig.H_T_C(s).linear() * Vec3::UnitY() - Vec3::UnitZ()).norm(), 1e-12);
  }
}

TEST(StereoRigTest, PointAheadHasPositiveDisparity) {
  const StereoRig rig = StereoRig::Default();
  const Vec3 p_H(0.6, 0.0, 0.0);
  const auto l = rig.Project(Side::kLeft, p_H), r = rig.Project(Side::kRight, p_H);
  ASSERT_TRUE(l && r);
  // disparity = f b / Z
  EXPECT_NEAR(l->x() - r->x(), 400.0 * 0.16 / 0.6, 1e-9);
  EXPECT_NEAR(l->y(), r->y(), 1e-12);
}

TEST(StereoRigTest, ExtrinsicsFollowOpenCvConvention) {
  // For random rigs: X_R = R X_L + T, H origin at the midpoint of the camera centres,
  // H axes are the left camera's relabelled.
  std::mt19937_64 rng(6);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 100; ++k) {
    const Mat3 R = Eigen::AngleAxisd(0.1 * u(rng), Vec3(u(rng), u(rng), u(rng)).normalized())
                       .toRotationMatrix();
    const Vec3 T(-0.1 - 0.1 * std::abs(u(rng)), 0.01 * u(rng), 0.01 * u(rng));
    const StereoRig rig(CameraIntrinsics{}, CameraIntrinsics{}, R, T);
    const Isometry3 R_T_L = rig.C_T_H(Side::kRight) * rig.H_T_C(Side::kLeft);
    EXPECT_LT((R_T_L.linear() - R).norm(), 1e-12);
    EXPECT_LT((R_T_L.translation() - T).norm(), 1e-12);
    const Vec3 mid = 0.5 * (rig.H_T_C(Side::kLeft).translation() + rig.H_T_C(Side::kRight).translation());
    EXPECT_LT(mid.norm(), 1e-12);
    EXPECT_LT((rig.H_T_C(Side::kLeft).linear() - VehicleFromLeftCameraAxes()).norm(), 1e-12);
    EXPECT_NEAR(rig.baseline_m(), T.norm(), 1e-15);
  }
}

}  // namespace
}  // namespace stereodock::geometry
