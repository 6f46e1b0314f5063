// Model mismatch (sim/model_mismatch.h) and its geometric prediction
// (report/mismatch_prediction.h): a zero mismatch leaves the models bit for bit, each
// calibration error changes what it says and nothing else, the marker's perturbation is
// seeded and of the size asked for, and on rendered frames a focal error of +2 % makes both
// estimators' depth 2 % larger, as the prediction says.
#include "stereodock/sim/model_mismatch.h"

#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "stereodock/estimation/estimator_select.h"
#include "stereodock/render/scene_renderer.h"
#include "stereodock/report/mismatch_prediction.h"
#include "stereodock/sim/scenario_io.h"
#include "stereodock/world/world.h"
#include "tests/test_util.h"
#include "stereodock_source_dir.h"

namespace stereodock::sim {
namespace {

using geometry::Isometry3;
using geometry::Side;
using geometry::StereoRig;
using geometry::Vec3;

constexpr double kDeg = M_PI / 180.0;

// A rig with distortion, unequal cameras and a small toe-in, like a calibrated one.
StereoRig RealisticRig() {
  geometry::CameraIntrinsics l, r;
  l.fx = 452.6, l.fy = 450.9, l.cx = 317.2, l.cy = 244.8, l.distortion = {-0.14, 0.021, -0.0004, 0.0007, 0.0};
  r.fx = 448.1, r.fy = 447.4, r.cx = 323.9, r.cy = 236.1, r.distortion = {-0.155, 0.027, 0.0005, -0.0003, 0.0};
  const geometry::Mat3 R = Eigen::AngleAxisd(0.8 * kDeg, Vec3::UnitY()).toRotationMatrix();
  return StereoRig(l, r, R, Vec3(-0.14, -0.0005, 0.002));
}

void ExpectSameRig(const StereoRig& a, const StereoRig& b) {
  for (const Side s : geometry::kSides) {
    const auto& ka = a.camera(s).intrinsics();
    const auto& kb = b.camera(s).intrinsics();
    EXPECT_EQ(ka.fx, kb.fx);
    EXPECT_EQ(ka.fy, kb.fy);
    EXPECT_EQ(ka.cx, kb.cx);
    EXPECT_EQ(ka.cy, kb.cy);
    EXPECT_EQ(ka.distortion, kb.distortion);
    EXPECT_EQ(a.C_T_H(s).matrix(), b.C_T_H(s).matrix());
  }
}

Vec3 RightCentre_L(const StereoRig& rig) { return -rig.R_R_L().transpose() * rig.t_R_L(); }

TEST(ModelMismatchTest, ZeroMismatchLeavesRigAndMarkerBitForBit) {
  const StereoRig rig = RealisticRig();
  ExpectSameRig(EstimatorRig(rig, CalibrationMismatch{}), rig);
  const marker::MarkerModel m = marker::MarkerModel::Default();
  const marker::MarkerModel e = EstimatorMarker(m, MarkerMismatch{}, 7);
  for (int i = 0; i < m.size(); ++i) {
    EXPECT_EQ(e.spheres[i].center_M, m.spheres[i].center_M);
    EXPECT_EQ(e.spheres[i].radius_m, m.spheres[i].radius_m);
    EXPECT_EQ(e.spheres[i].hue_deg, m.spheres[i].hue_deg);
  }
  EXPECT_TRUE(EstimatorFrame_T_H(rig, rig).isApprox(Isometry3::Identity(), 1e-15));
}

TEST(ModelMismatchTest, EachCalibrationErrorChangesWhatItSays) {
  const StereoRig rig = RealisticRig();
  const auto& kl = rig.camera(Side::kLeft).intrinsics();
  const auto& kr = rig.camera(Side::kRight).intrinsics();
  {
    CalibrationMismatch m;
    m.focal_error_rel = 0.01;
    m.focal_error_right_rel = -0.005;
    const StereoRig e = EstimatorRig(rig, m);
    EXPECT_DOUBLE_EQ(e.camera(Side::kLeft).intrinsics().fx, 1.01 * kl.fx);
    EXPECT_DOUBLE_EQ(e.camera(Side::kLeft).intrinsics().fy, 1.01 * kl.fy);
    EXPECT_DOUBLE_EQ(e.camera(Side::kRight).intrinsics().fx, 1.005 * kr.fx);
    EXPECT_EQ(e.camera(Side::kRight).intrinsics().cx, kr.cx);
    EXPECT_EQ(e.C_T_H(Side::kRight).matrix(), rig.C_T_H(Side::kRight).matrix());
  }
  {
    CalibrationMismatch m;
    m.principal_point_error_right_px = geometry::Vec2(2.0, -1.0);
    const StereoRig e = EstimatorRig(rig, m);
    EXPECT_DOUBLE_EQ(e.camera(Side::kRight).intrinsics().cx, kr.cx + 2.0);
    EXPECT_DOUBLE_EQ(e.camera(Side::kRight).intrinsics().cy, kr.cy - 1.0);
    EXPECT_EQ(e.camera(Side::kLeft).intrinsics().cx, kl.cx);
  }
  {
    // The baseline: the right centre moves along the baseline, the left camera stays, and
    // H' (the midpoint) moves by half of it.
    CalibrationMismatch m;
    m.baseline_error_m = 0.001;
    const StereoRig e = EstimatorRig(rig, m);
    EXPECT_NEAR(e.baseline_m(), rig.baseline_m() + 0.001, 1e-12);
    const Vec3 moved = RightCentre_L(e) - RightCentre_L(rig);
    EXPECT_NEAR(moved.norm(), 0.001, 1e-12);
    EXPECT_NEAR(moved.normalized().dot(RightCentre_L(rig).normalized()), 1.0, 1e-12);
    EXPECT_TRUE(e.R_R_L().isApprox(rig.R_R_L(), 1e-15));
    const Isometry3 Hp_T_H = EstimatorFrame_T_H(rig, e);
    EXPECT_NEAR(Hp_T_H.translation().norm(), 0.0005, 1e-12);
    EXPECT_TRUE(Hp_T_H.linear().isApprox(geometry::Mat3::Identity(), 1e-15));
  }
  {
    // The rotation: about the right camera's own y axis, its centre kept; positive turns its
    // optical axis towards +x_R (starboard, away from the left camera).
    CalibrationMismatch m;
    m.rotation_error_rad = 0.3 * kDeg;
    const StereoRig e = EstimatorRig(rig, m);
    EXPECT_LT((RightCentre_L(e) - RightCentre_L(rig)).norm(), 1e-15);
    const Eigen::AngleAxisd d(rig.R_R_L() * e.R_R_L().transpose());  // R'-axes in R
    EXPECT_NEAR(d.angle(), 0.3 * kDeg, 1e-12);
    EXPECT_NEAR(std::abs(d.axis().y()), 1.0, 1e-9);
    const Vec3 axis_in_R = rig.R_R_L() * e.R_R_L().transpose() * Vec3::UnitZ();  // z of R' in R
    EXPECT_GT(axis_in_R.x(), 0.0);
    EXPECT_TRUE(EstimatorFrame_T_H(rig, e).isApprox(Isometry3::Identity(), 1e-12));
  }
  {
    CalibrationMismatch m;
    m.distortion_ignored_fraction = 1.0;
    const StereoRig e = EstimatorRig(rig, m);
    for (const Side s : geometry::kSides) EXPECT_FALSE(e.camera(s).has_distortion());
    EXPECT_EQ(e.camera(Side::kLeft).intrinsics().fx, kl.fx);
  }
}

TEST(ModelMismatchTest, AnImpossibleBaselineIsRefusedNamingTheField) {
  CalibrationMismatch m;
  m.baseline_error_m = -0.045;  // leaves 0.115 m of the default rig's 0.16 m
  std::string field, why;
  EXPECT_TRUE(m.FitsRig(StereoRig::Default(), &field, &why)) << why;
  m.baseline_error_m = -0.05;  // leaves 0.01 m of a 0.06 m rig: below a quarter of it
  geometry::CameraIntrinsics k;
  const StereoRig narrow(k, k, geometry::Mat3::Identity(), Vec3(-0.06, 0, 0));
  EXPECT_FALSE(m.FitsRig(narrow, &field, &why));
  EXPECT_EQ(field, "baseline_error_m");
  EXPECT_THROW(EstimatorRig(narrow, m), std::invalid_argument);
}

TEST(ModelMismatchTest, SphereCentresMoveByTheErrorInSeededDirections) {
  const marker::MarkerModel m = marker::MarkerModel::Default();
  MarkerMismatch mm;
  mm.sphere_center_error_m = 0.001;
  mm.sphere_radius_error_m = 0.0005;
  mm.sphere_hue_error_deg = -10.0;
  const auto a = EstimatorMarker(m, mm, 1), b = EstimatorMarker(m, mm, 1), c = EstimatorMarker(m, mm, 2);
  double moved_apart = 0.0;
  for (int i = 0; i < m.size(); ++i) {
    EXPECT_NEAR((a.spheres[i].center_M - m.spheres[i].center_M).norm(), 0.001, 1e-12);
    EXPECT_EQ(a.spheres[i].center_M, b.spheres[i].center_M);
    moved_apart += (a.spheres[i].center_M - c.spheres[i].center_M).norm();
    EXPECT_DOUBLE_EQ(a.spheres[i].radius_m, m.spheres[i].radius_m + 0.0005);
    EXPECT_NEAR(a.spheres[i].hue_deg, std::fmod(m.spheres[i].hue_deg - 10.0 + 360.0, 360.0), 1e-12);
  }
  EXPECT_GT(moved_apart, 1e-4) << "another seed, other directions";
  // An explicit seed overrides the run's; a given offset is added to one sphere only.
  mm.seed = 5;
  mm.sphere_center_error_m = 0.0;
  mm.sphere_center_offsets = {{"blue", Vec3(0.0, 0.0, 0.002)}};
  const auto d = EstimatorMarker(m, mm, 99);
  EXPECT_EQ(d.spheres[2].center_M, m.spheres[2].center_M + Vec3(0.0, 0.0, 0.002));
  EXPECT_EQ(d.spheres[0].center_M, m.spheres[0].center_M);
  std::string field, why;
  mm.sphere_center_offsets = {{"purple", Vec3::Zero()}};
  EXPECT_FALSE(mm.IsValid(m, &field, &why));
  EXPECT_EQ(field, "sphere_center_offsets[0].sphere");
  mm.sphere_center_offsets.clear();
  mm.sphere_radius_error_m = -0.019;
  EXPECT_FALSE(mm.IsValid(m, &field, &why));
  EXPECT_EQ(field, "sphere_radius_error_m");
}

TEST(MismatchPredictionTest, NoMismatchPredictsTheTruthAndTheMidpointIsExact) {
  const Vec3 p(0.6, 0.05, -0.07), o0(0, -0.08, 0), o1(0, 0.08, 0);
  EXPECT_LT((report::TriangulateMidpoint(o0, p - o0, o1, 2.0 * (p - o1)) - p).norm(), 1e-12);
  const StereoRig rig = RealisticRig();
  const marker::MarkerModel m = marker::MarkerModel::Default();
  std::mt19937_64 rng(3);
  for (int k = 0; k < 20; ++k) {
    const Isometry3 T = testing::RandomVisiblePose(rig, m, {}, rng);
    const Isometry3 P = report::PredictMismatchedPose(rig, rig, m, m, T);
    EXPECT_LT(testing::PositionError(P, T), 1e-6);
    EXPECT_LT(testing::RotationError(P, T), 1e-6);
  }
}

// The property of the brief: on rendered frames (the renderer has the true rig), an
// estimator built with focal lengths 2 % too long puts the marker 2 % farther away (a
// pinhole with f' = 1.02 f sees the same image of a scene 1.02 times deeper), and the
// geometric prediction says so too. Both estimators, seeded poses.
TEST(ModelMismatchTest, FocalTwoPercentLongMakesTheEstimatedDepthTwoPercentLarger) {
  const StereoRig rig = StereoRig::Default();
  const world::World world = world::DefaultWorld();
  const render::SceneRenderer renderer(rig, world, render::SceneRenderOptions{});
  CalibrationMismatch m;
  m.focal_error_rel = 0.02;
  const StereoRig est_rig = EstimatorRig(rig, m);
  testing::PoseRanges ranges;
  ranges.x_min_m = 0.45, ranges.x_max_m = 0.85, ranges.y_abs_m = 0.12, ranges.z_abs_m = 0.08;
  ranges.yaw_abs_deg = 8.0, ranges.roll_abs_deg = 2.0, ranges.pitch_abs_deg = 2.0, ranges.margin_px = 6.0;
  std::mt19937_64 rng(16);
  const int n = testing::Scaled(12, 4);
  std::vector<double> ratio[2], predicted;
  for (int k = 0; k < n; ++k) {
    const Isometry3 T = testing::RandomVisiblePose(rig, world.marker, ranges, rng);
    render::FrameEffects fx;
    fx.noise_seed = 100 + static_cast<std::uint64_t>(k);
    const render::StereoImages im = renderer.Render(renderer.VehiclePoseFor(T), fx);
    predicted.push_back(report::PredictMismatchedPose(rig, est_rig, world.marker, world.marker, T).translation().x() /
                        T.translation().x());
    const estimation::EstimatorKind kinds[2] = {estimation::EstimatorKind::kRmga, estimation::EstimatorKind::kBlob};
    for (int e = 0; e < 2; ++e) {
      auto est = estimation::AnyEstimator::Make(kinds[e], est_rig, world.marker, {}, {}, 7 + k);
      estimation::FrameEstimate r;
      for (int f = 0; f < (e == 0 ? 8 : 1); ++f)
        r = est.ProcessFrame(im.image[0], im.image[1], estimation::FrameBudget::Generations(30));
      ASSERT_TRUE(r.detected) << estimation::EstimatorKindName(kinds[e]) << " pose " << k;
      ratio[e].push_back(r.H_T_M.translation().x() / T.translation().x());
    }
  }
  // The prediction: 1.02 to within the rigid fit of a stretched triangle.
  EXPECT_NEAR(testing::Quantile(predicted, 0.5), 1.02, 0.001);
  for (int e = 0; e < 2; ++e) {
    SCOPED_TRACE(e == 0 ? "rmga" : "blob");
    // Unperturbed, both are within ~0.3 % in depth here (0.9-1.4 mm p95 at 0.4-0.9 m,
    // docs/robustness.md); so the median ratio is 1.02 within 0.4 %, and no single pose is
    // far from it.
    EXPECT_NEAR(testing::Quantile(ratio[e], 0.5), 1.02, 0.004);
    for (double r : ratio[e]) EXPECT_NEAR(r, 1.02, 0.01);
  }
}

// scenarios/dock-front-mismatch.yaml is one consistent error set of a real calibration
// (tests/vision/calibration_uncertainty_test.cc): its parameters are each about 1σ off, but
// together they move the triangulated depth by little more than the 0.11-0.12 % (1σ) a
// real calibration's depth has. Printed for docs/mismatch.md.
TEST(ModelMismatchTest, TheTypicalCalibrationMismatchKeepsTheDepthWithinTwoSigma) {
  const Scenario s = sim::LoadScenario(std::string(STEREODOCK_SOURCE_DIR) + "/scenarios/dock-front-mismatch.yaml");
  const StereoRig rig = StereoRig::Default();
  const StereoRig est = EstimatorRig(rig, s.mismatch.calibration);
  const marker::MarkerModel m = marker::MarkerModel::Default();
  for (const double x : {0.35, 0.6, 1.0}) {
    const Isometry3 T = geometry::MakeIsometry(geometry::Mat3::Identity(), Vec3(x, 0.0, -0.067));
    const Isometry3 P = report::PredictMismatchedPose(rig, est, m, m, T);
    const Vec3 d_mm = 1e3 * (P.translation() - T.translation());
    const double depth_pct = 100.0 * (P.translation().x() - x) / x;
    std::printf("dock-front-mismatch, marker ahead at x %.2f m: depth %+.3f %%, error (%+.2f, %+.2f, %+.2f) mm, yaw %+.3f deg\n",
                x, depth_pct, d_mm.x(), d_mm.y(), d_mm.z(), geometry::RollPitchYaw(P.rotation()).z() / kDeg);
    if (x < 0.9) {
      EXPECT_LT(std::abs(depth_pct), 0.25) << x;  // docking distances: within 2σ
    }
    EXPECT_LT(d_mm.norm(), 3.0) << x;
  }
}

}  // namespace
}  // namespace stereodock::sim
