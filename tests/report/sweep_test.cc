// Robustness sweep (report/sweep.h) and occluder placement (render/occluder_placement.h):
// config errors name file and field, a tiny sweep gives sane numbers on clean frames, hiding
// every sphere means no detection, occluders hide the fraction asked for, the image
// disturbances are seeded and bounded, CSV rows match the header.
#include "stereodock/report/sweep.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "stereodock/common/errors.h"
#include "stereodock/marker/marker_view.h"
#include "stereodock/render/occluder_placement.h"
#include "tests/test_util.h"
#include "stereodock_source_dir.h"

namespace stereodock::report {
namespace {

using geometry::Vec3;

std::string ErrorOf(const std::string& yaml) {
  try {
    ParseSweepConfig(yaml, "bad.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

void ExpectError(const std::string& yaml, const std::string& field, const std::string& reason) {
  const std::string e = ErrorOf(yaml);
  ASSERT_FALSE(e.empty()) << "accepted:\n" << yaml;
  EXPECT_NE(e.find("bad.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find(field), std::string::npos) << e;
  EXPECT_NE(e.find(reason), std::string::npos) << e;
}

const char* kMinimal = "disturbances:\n  - kind: clean\n";

TEST(SweepConfigTest, MinimalFileTakesTheDefaults) {
  const SweepConfig c = ParseSweepConfig(kMinimal, "ok.yaml");
  EXPECT_EQ(c.poses, 40);
  EXPECT_EQ(c.frames, 10);
  EXPECT_EQ(c.generations, 30);
  ASSERT_EQ(c.disturbances.size(), 1u);
  EXPECT_EQ(c.disturbances[0].name, "clean");
  EXPECT_EQ(c.estimators.size(), 2u);
}

TEST(SweepConfigTest, RepositorySweepFilesParse) {
  const SweepConfig d = LoadSweepConfig(std::string(STEREODOCK_SOURCE_DIR) + "/sweeps/default.yaml");
  EXPECT_GE(d.disturbances.size(), 10u);
  const SweepConfig s = LoadSweepConfig(std::string(STEREODOCK_SOURCE_DIR) + "/sweeps/smoke.yaml");
  EXPECT_LE(s.poses, 3);
  const SweepConfig o = LoadSweepConfig(std::string(STEREODOCK_SOURCE_DIR) + "/sweeps/occlusion.yaml");
  EXPECT_EQ(o.poses, 100);
  EXPECT_TRUE(o.rmga_partial_pose);
  const SweepConfig off = ParseSweepConfig("rmga_partial_pose: false\ndisturbances:\n  - kind: clean\n", "off.yaml");
  EXPECT_FALSE(off.rmga_partial_pose);
}

TEST(SweepConfigTest, BadFilesNameFileAndField) {
  ExpectError("poses: 3\nbogus: 1\ndisturbances:\n  - kind: clean\n", "bogus", "unknown key");
  ExpectError("disturbances:\n  - kind: clean\n    colour: red\n", "disturbances[0].colour", "unknown key");
  ExpectError("disturbances:\n  - kind: smoke\n", "disturbances[0].kind", "smoke");
  ExpectError("poses: many\ndisturbances:\n  - kind: clean\n", "poses", "");
  ExpectError("poses: 0\ndisturbances:\n  - kind: clean\n", "poses", "1..");
  ExpectError("disturbances:\n  - kind: occlusion\n    severities: [0.5]\n", "disturbances[0].sphere", "missing");
  ExpectError("disturbances:\n  - kind: occlusion\n    sphere: pink\n    severities: [0.5]\n",
              "disturbances[0].sphere", "unknown sphere 'pink'");
  ExpectError("disturbances:\n  - kind: turbidity\n    severities: [0.5, 1.5]\n",
              "disturbances[0].severities[1]", "0..1");
  ExpectError("disturbances:\n  - kind: motion_blur\n    severities: [2.5]\n",
              "disturbances[0].severities[0]", "whole number");
  ExpectError("disturbances:\n  - kind: noise\n", "disturbances[0].severities", "missing");
  ExpectError("disturbances:\n  - kind: noise\n    sphere: red\n    severities: [2]\n",
              "disturbances[0].sphere", "only for kind occlusion");
  ExpectError("estimators: [rmga, sift]\ndisturbances:\n  - kind: clean\n", "estimators[1]", "sift");
  ExpectError("disturbances:\n  - kind: clean\n  - kind: clean\n", "disturbances[1].name", "duplicate");
  ExpectError("marker_distance_m: [0.9, 0.4]\ndisturbances:\n  - kind: clean\n", "marker_distance_m", "min < max");
  ExpectError("rmga_unconfirmed_threshold: 2\ndisturbances:\n  - kind: clean\n", "rmga_unconfirmed_threshold", "");
  ExpectError("rmga_partial_pose: maybe\ndisturbances:\n  - kind: clean\n", "rmga_partial_pose", "");
  ExpectError("seed: 1\n", "disturbances", "at least one");
  ExpectError("disturbances: [\n", "", "malformed YAML");
}

TEST(SweepConfigTest, MismatchKindsParseWithTheirCameraAndUnits) {
  const SweepConfig c = ParseSweepConfig(
      "calibration: rigs/distorted.yaml\n"
      "disturbances:\n"
      "  - kind: mismatch_focal\n    severities: [-1, 2]\n"
      "  - kind: mismatch_focal\n    camera: right\n    severities: [1]\n"
      "  - kind: mismatch_principal_point\n    camera: left\n    severities: [5]\n"
      "  - kind: mismatch_baseline\n    severities: [1]\n"
      "  - kind: mismatch_rotation\n    severities: [0.3]\n"
      "  - kind: mismatch_distortion\n    severities: [1]\n"
      "  - kind: mismatch_sphere_center\n    severities: [0.5]\n"
      "  - kind: mismatch_sphere_radius\n    severities: [-1]\n"
      "  - kind: mismatch_sphere_hue\n    severities: [10]\n",
      "m.yaml");
  EXPECT_EQ(c.calibration, "rigs/distorted.yaml");
  ASSERT_EQ(c.disturbances.size(), 9u);
  EXPECT_EQ(c.disturbances[0].name, "mismatch_focal");
  EXPECT_EQ(c.disturbances[1].name, "mismatch_focal_right");
  EXPECT_EQ(c.disturbances[2].name, "mismatch_principal_point_left");
  for (const auto& d : c.disturbances) EXPECT_TRUE(IsMismatch(d.kind)) << d.name;
  EXPECT_FALSE(IsMismatch(DisturbanceKind::kClean));
  EXPECT_FALSE(IsMismatch(DisturbanceKind::kNoMarkerFar));
  // Severities in the kinds' units: %, px, mm, deg, fraction, mm, mm, deg.
  const auto& d = c.disturbances;
  EXPECT_DOUBLE_EQ(MismatchFor(d[0], 2).calibration.focal_error_rel, 0.02);
  EXPECT_DOUBLE_EQ(MismatchFor(d[1], 1).calibration.focal_error_right_rel, 0.01);
  EXPECT_EQ(MismatchFor(d[1], 1).calibration.focal_error_rel, 0.0);
  EXPECT_EQ(MismatchFor(d[2], 5).calibration.principal_point_error_left_px, geometry::Vec2(5, 0));
  EXPECT_EQ(MismatchFor(d[2], 5).calibration.principal_point_error_right_px, geometry::Vec2(0, 0));
  EXPECT_DOUBLE_EQ(MismatchFor(d[3], 1).calibration.baseline_error_m, 0.001);
  EXPECT_DOUBLE_EQ(MismatchFor(d[4], 0.3).calibration.rotation_error_rad, 0.3 * M_PI / 180.0);
  EXPECT_DOUBLE_EQ(MismatchFor(d[5], 1).calibration.distortion_ignored_fraction, 1.0);
  EXPECT_DOUBLE_EQ(MismatchFor(d[6], 0.5).marker.sphere_center_error_m, 0.0005);
  EXPECT_DOUBLE_EQ(MismatchFor(d[7], -1).marker.sphere_radius_error_m, -0.001);
  EXPECT_DOUBLE_EQ(MismatchFor(d[8], 10).marker.sphere_hue_error_deg, 10.0);
  EXPECT_TRUE(MismatchFor(d[0], 0).IsZero());

  ExpectError("disturbances:\n  - kind: mismatch_baseline\n    camera: left\n    severities: [1]\n",
              "disturbances[0].camera", "only for kinds mismatch_focal and mismatch_principal_point");
  ExpectError("disturbances:\n  - kind: mismatch_focal\n    camera: middle\n    severities: [1]\n",
              "disturbances[0].camera", "middle");
  ExpectError("disturbances:\n  - kind: mismatch_focal\n    severities: [11]\n", "disturbances[0].severities[0]", "-10..10");
  ExpectError("disturbances:\n  - kind: mismatch_distortion\n    severities: [2]\n", "disturbances[0].severities[0]", "0..1");
  ExpectError("disturbances:\n  - kind: mismatch_sphere_radius\n    severities: [1, -19]\n",
              "disturbances[0].severities[1]", "-10..10");
  marker::MarkerModel small = marker::MarkerModel::Default();
  for (auto& sp : small.spheres) sp.radius_m = 0.005;
  try {
    ParseSweepConfig("disturbances:\n  - kind: mismatch_sphere_radius\n    severities: [-4]\n", "bad.yaml", small);
    ADD_FAILURE() << "a 5 mm sphere made 1 mm accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "disturbances[0].severities[0]");
    EXPECT_NE(e.reason().find("at least"), std::string::npos) << e.what();
  }
  ExpectError("calibration: ''\ndisturbances:\n  - kind: clean\n", "calibration", "must name");
}

TEST(SweepConfigTest, TheCalibrationIsFoundBesideTheSweepFileAndMustFitTheMismatch) {
  const SweepConfig m = LoadSweepConfig(std::string(STEREODOCK_SOURCE_DIR) + "/sweeps/mismatch.yaml");
  EXPECT_TRUE(m.calibration.empty()) << "the default rig";
  for (const auto& d : m.disturbances) EXPECT_TRUE(d.kind == DisturbanceKind::kClean || IsMismatch(d.kind)) << d.name;
  const SweepConfig dist = LoadSweepConfig(std::string(STEREODOCK_SOURCE_DIR) + "/sweeps/mismatch_distortion.yaml");
  EXPECT_EQ(dist.calibration, std::filesystem::path(std::string(STEREODOCK_SOURCE_DIR) + "/../shared/validation/calib.yaml")
                                  .lexically_normal()
                                  .string());
  // The distortion kind on a rig without distortion is an error, not a cell that measures nothing.
  try {
    CheckSweepFitsRig(dist, geometry::StereoRig::Default(), "dist.yaml");
    ADD_FAILURE() << "mismatch_distortion accepted on the default rig";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "dist.yaml");
    EXPECT_NE(e.field().find(".kind"), std::string::npos) << e.what();
    EXPECT_NE(e.reason().find("lens distortion"), std::string::npos) << e.what();
  }
  SweepConfig narrow = ParseSweepConfig("disturbances:\n  - kind: mismatch_baseline\n    severities: [-45]\n", "n.yaml");
  geometry::CameraIntrinsics k;
  try {
    CheckSweepFitsRig(narrow, geometry::StereoRig(k, k, geometry::Mat3::Identity(), Vec3(-0.05, 0, 0)), "n.yaml");
    ADD_FAILURE() << "a 45 mm shorter baseline accepted on a 50 mm rig";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "disturbances[0].severities[0]") << e.what();
  }
  EXPECT_NO_THROW(CheckSweepFitsRig(narrow, geometry::StereoRig::Default(), "n.yaml"));
}

TEST(OccluderPlacementTest, HidesTheFractionAskedForSeenFromBothEyes) {
  const std::vector<Vec3> eyes = {Vec3(0, -0.08, 0), Vec3(0, 0.08, 0)};
  for (double d : {0.4, 0.6, 0.9}) {
    const Vec3 c(d, 0.05, -0.07);
    for (double f : {0.0, 0.3, 0.5, 0.7, 0.9, 1.0}) {
      const render::Occluder o = render::OccluderForFraction(c, 0.02, eyes, f, Vec3(0, 0, -1));
      double mean = 0.0, least = 1.0;
      for (const Vec3& e : eyes) {
        const double h = render::HiddenFraction(e, c, 0.02, o.center_W, o.radius_m);
        mean += h / 2.0;
        least = std::min(least, h);
      }
      EXPECT_NEAR(mean, f, 0.01) << "distance " << d << " fraction " << f;
      if (f >= 1.0) {
        EXPECT_GE(least, 1.0) << d;
      }
      EXPECT_GT((o.center_W - c).norm(), 0.02 + o.radius_m) << "the spheres intersect";
    }
  }
}

TEST(OccluderPlacementTest, DiscOverlapMatchesTheClosedLoopsEqualDiscRule) {
  for (double f : {0.1, 0.3, 0.5, 0.7, 0.95})
    EXPECT_NEAR(render::DiscCoveredFraction(1.0, 1.0, render::EqualDiscOverlapDistance(f)), f, 1e-6);
  EXPECT_DOUBLE_EQ(render::DiscCoveredFraction(1.0, 2.0, 0.5), 1.0);
  EXPECT_DOUBLE_EQ(render::DiscCoveredFraction(1.0, 1.0, 2.5), 0.0);
}

TEST(SweepImageTest, SaltPepperIsSeededAndHitsItsFraction) {
  cv::Mat a(200, 300, CV_8UC3, cv::Scalar(100, 120, 140)), b = a.clone(), c = a.clone();
  ApplySaltPepper(&a, 0.05, 7);
  ApplySaltPepper(&b, 0.05, 7);
  ApplySaltPepper(&c, 0.05, 8);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_L1), 0.0);
  EXPECT_GT(cv::norm(a, c, cv::NORM_L1), 0.0);
  cv::Mat grey;
  cv::extractChannel(a, grey, 0);
  const double changed = cv::countNonZero(grey != 100) / static_cast<double>(grey.total());
  EXPECT_NEAR(changed, 0.05, 0.01);
}

TEST(SweepImageTest, MotionBlurSpreadsAnEdgeOverItsLength) {
  cv::Mat im(10, 40, CV_8UC3, cv::Scalar(0, 0, 0));
  im.colRange(20, 40).setTo(cv::Scalar(200, 200, 200));
  ApplyMotionBlur(&im, 9);
  EXPECT_EQ(im.at<cv::Vec3b>(5, 10)[0], 0);
  EXPECT_EQ(im.at<cv::Vec3b>(5, 30)[0], 200);
  EXPECT_GT(im.at<cv::Vec3b>(5, 18)[0], 0);
  EXPECT_LT(im.at<cv::Vec3b>(5, 21)[0], 200);
}

TEST(SweepEvaluatorTest, PosesKeepTheMarkerInRangeAndVisible) {
  SweepConfig c = ParseSweepConfig(kMinimal, "ok.yaml");
  c.poses = testing::Scaled(30);
  const auto rig = geometry::StereoRig::Default();
  const auto poses = SweepPoses(c, rig, world::DefaultWorld());
  ASSERT_EQ(static_cast<int>(poses.size()), c.poses);
  for (const auto& T : poses) {
    EXPECT_GE(T.translation().x(), 0.4);
    EXPECT_LE(T.translation().x(), 0.9);
    EXPECT_TRUE(marker::AllSpheresInside(rig, marker::MarkerModel::Default(), T, 3.0));
    EXPECT_LE(std::abs(geometry::RollPitchYaw(T.rotation()).z()), 10.0 * M_PI / 180.0 + 1e-9);
  }
}

class TinySweep : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    config_ = new SweepConfig(ParseSweepConfig(kMinimal, "tiny.yaml"));
    config_->poses = 2;
    // Fixed count: fewer cold-start frames would test the GA's convergence, not the sweep
    // (2 poses x 8 frames stay fast under the sanitizers too).
    config_->frames = 8;
    config_->generations = 30;
    evaluator_ = new SweepEvaluator(*config_, geometry::StereoRig::Default(), world::DefaultWorld());
  }
  static void TearDownTestSuite() {
    delete evaluator_;
    delete config_;
  }
  static SweepConfig* config_;
  static SweepEvaluator* evaluator_;
};
SweepConfig* TinySweep::config_ = nullptr;
SweepEvaluator* TinySweep::evaluator_ = nullptr;

TEST_F(TinySweep, CleanCellBothDetectWithinThreeMillimetres) {
  const auto rows = evaluator_->Evaluate(config_->disturbances[0], 0.0);
  ASSERT_EQ(rows.size(), 2u);
  for (const auto& r : rows) {
    SCOPED_TRACE(estimation::EstimatorKindName(r.estimator));
    EXPECT_EQ(r.poses, 2);
    EXPECT_EQ(r.detected, 2);
    EXPECT_DOUBLE_EQ(r.detection_rate, 1.0);
    EXPECT_EQ(r.false_locks, 0);
    EXPECT_LT(r.pos_p95_mm, 3.0);
    EXPECT_LT(r.rot_p95_deg, 3.0);
    EXPECT_GT(r.time_ms, 0.0);
    // One CSV field per header column.
    const std::string row = SweepCsvRow(r), head = SweepCsvHeader();
    EXPECT_EQ(std::count(row.begin(), row.end(), ','), std::count(head.begin(), head.end(), ','));
    // One outcome per pose, in order, whose errors make the cell's statistics.
    ASSERT_EQ(r.pose_outcomes.size(), 2u);
    std::vector<double> errors;
    for (std::size_t i = 0; i < r.pose_outcomes.size(); ++i) {
      const PoseOutcome& p = r.pose_outcomes[i];
      EXPECT_EQ(p.pose, static_cast<int>(i));
      EXPECT_TRUE(p.detected);
      EXPECT_LE(std::abs(p.along_mm), p.error_mm + 1e-9);
      EXPECT_GT(p.true_position_H.x(), 0.3);
      errors.push_back(p.error_mm);
    }
    EXPECT_NEAR(testing::Quantile(errors, 0.95), r.pos_p95_mm, 1e-9);
    const std::string rows_csv = SweepPosesCsvRows(r), poses_head = SweepPosesCsvHeader();
    EXPECT_EQ(std::count(rows_csv.begin(), rows_csv.end(), '\n'), 2);
    const std::string first = rows_csv.substr(0, rows_csv.find('\n'));
    EXPECT_EQ(std::count(first.begin(), first.end(), ','), std::count(poses_head.begin(), poses_head.end(), ','));
  }
  const std::string md = SweepMarkdown(*config_, rows);
  EXPECT_NE(md.find("### clean"), std::string::npos) << md;
}

TEST_F(TinySweep, AllThreeSpheresFullyHiddenIsNotDetected) {
  DisturbanceSpec all;
  all.kind = DisturbanceKind::kOcclusion;
  all.sphere = "all";
  all.name = "occlusion_all";
  for (const auto& r : evaluator_->Evaluate(all, 1.0)) {
    SCOPED_TRACE(estimation::EstimatorKindName(r.estimator));
    EXPECT_EQ(r.detected, 0);
    EXPECT_NEAR(r.measure, 1.0, 1e-9);  // hidden fraction
  }
}

// A mismatch cell runs both estimators on the truth's frames with the perturbed models: at
// severity 0 it is the clean cell, bit for bit; a focal length 2 % too long puts the marker
// 2 % farther away, as the prediction says.
TEST_F(TinySweep, MismatchCellsRunWithThePerturbedModels) {
  DisturbanceSpec focal;
  focal.kind = DisturbanceKind::kMismatchFocal;
  focal.name = "mismatch_focal";
  const auto clean = evaluator_->Evaluate(config_->disturbances[0], 0.0);
  const auto zero = evaluator_->Evaluate(focal, 0.0);
  const auto two = evaluator_->Evaluate(focal, 2.0);
  ASSERT_EQ(zero.size(), clean.size());
  ASSERT_EQ(two.size(), clean.size());
  for (std::size_t e = 0; e < clean.size(); ++e) {
    SCOPED_TRACE(estimation::EstimatorKindName(clean[e].estimator));
    EXPECT_EQ(zero[e].detected, clean[e].detected);
    EXPECT_EQ(zero[e].pos_median_mm, clean[e].pos_median_mm);
    EXPECT_EQ(zero[e].depth_rel_median_pct, clean[e].depth_rel_median_pct);
    EXPECT_NEAR(zero[e].pred_pos_median_mm, 0.0, 1e-6);
    EXPECT_TRUE(std::isnan(clean[e].pred_pos_median_mm));
    ASSERT_EQ(two[e].detected, 2);
    EXPECT_NEAR(two[e].depth_rel_median_pct, 2.0, 0.5);
    EXPECT_NEAR(two[e].pred_depth_rel_median_pct, 2.0, 0.1);
    EXPECT_GT(two[e].pos_median_mm, 5.0) << "2 % of 0.4-0.9 m";
  }
  const std::string md = SweepMarkdown(*config_, two);
  EXPECT_NE(md.find("predicted pos median"), std::string::npos) << md;
}

TEST_F(TinySweep, TurnedAwayWithoutDistractorsDetectsNothing) {
  DisturbanceSpec away;
  away.kind = DisturbanceKind::kNoMarkerAway;
  away.name = "no_marker_away";
  for (const auto& r : evaluator_->Evaluate(away, 0.0)) {
    EXPECT_FALSE(r.marker_present);
    EXPECT_EQ(r.detected, 0) << estimation::EstimatorKindName(r.estimator);
    EXPECT_DOUBLE_EQ(r.false_detection_rate, 0.0);
  }
}

}  // namespace
}  // namespace stereodock::report
