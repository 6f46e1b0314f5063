// The sweep's renderer-fidelity kinds (report/sweep_fidelity.h): they parse with their
// ranges, give valid renderer options that differ from the default, the sphere-size poses
// image the spheres at the radius asked for, a radius no pose can give is an InputError, and
// a tiny cell of each kind of render change still detects the marker.
#include "stereodock/report/sweep_fidelity.h"

#include <gtest/gtest.h>

#include "stereodock/common/errors.h"
#include "stereodock/marker/marker_view.h"
#include "tests/test_util.h"
#include "stereodock_source_dir.h"

namespace stereodock::report {
namespace {

std::string ErrorOf(const std::string& yaml) {
  try {
    ParseSweepConfig(yaml, "bad.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(SweepFidelityTest, KindsParseWithTheirRangesAndTheRepositoryFileLoads) {
  const SweepConfig c = LoadSweepConfig(std::string(STEREODOCK_SOURCE_DIR) + "/sweeps/fidelity.yaml");
  int fidelity = 0;
  for (const auto& d : c.disturbances) fidelity += IsFidelityKind(d.kind);
  EXPECT_GE(fidelity, 10);
  for (const char* kind : {"key_light", "shadows", "hard_shadows", "arm_grey", "white_plate", "pale_pool", "sphere_px",
                           "gamma", "gamma_right", "white_balance_right"}) {
    const SweepConfig one = ParseSweepConfig(std::string("disturbances:\n  - kind: ") + kind +
                                                 "\n    severities: [" + (std::string(kind) == "sphere_px" ? "20" : "0.5") + "]\n",
                                             "ok.yaml");
    EXPECT_STREQ(DisturbanceKindName(one.disturbances[0].kind), kind);
  }
  const std::string e = ErrorOf("disturbances:\n  - kind: sphere_px\n    severities: [1]\n");
  EXPECT_NE(e.find("disturbances[0].severities[0]"), std::string::npos) << e;
  EXPECT_NE(e.find("sphere_px"), std::string::npos) << e;
  EXPECT_NE(ErrorOf("disturbances:\n  - kind: key_light\n    severities: [1.5]\n").find("key_light"), std::string::npos);
}

TEST(SweepFidelityTest, RenderOptionsAreValidAndChangeWhatTheKindSays) {
  const render::SceneRenderOptions d;
  const auto key = FidelityRenderOptions(DisturbanceKind::kKeyLight, 0.9);
  EXPECT_GT(key.light.sky, d.light.sky);
  EXPECT_LT(key.light.ambient, d.light.ambient);
  const auto flat = FidelityRenderOptions(DisturbanceKind::kKeyLight, 0.0);
  EXPECT_EQ(flat.light.sky, 0.0);
  const auto sh = FidelityRenderOptions(DisturbanceKind::kShadows, 0.6);
  EXPECT_TRUE(sh.shadows.enabled && sh.look.backing_plate);
  EXPECT_GT(sh.shadows.sky_angular_radius_deg, 0.0);
  const auto hard = FidelityRenderOptions(DisturbanceKind::kHardShadows, 0.6);
  EXPECT_TRUE(hard.shadows.enabled);
  EXPECT_EQ(hard.shadows.sky_angular_radius_deg, 0.0);
  EXPECT_EQ(FidelityRenderOptions(DisturbanceKind::kArmGrey, 0.2).look.metal_bgr, cv::Vec3d(0.2, 0.2, 0.2));
  const auto plate = FidelityRenderOptions(DisturbanceKind::kWhitePlate, 0.95);
  EXPECT_TRUE(plate.look.backing_plate);
  EXPECT_EQ(plate.look.plate_bgr, cv::Vec3d(0.95, 0.95, 0.95));
  EXPECT_EQ(FidelityRenderOptions(DisturbanceKind::kPalePool, 1.0).look.tile_bgr,
            cv::Vec3d(kPaleTileAlbedo, kPaleTileAlbedo, kPaleTileAlbedo));
  const auto g = FidelityRenderOptions(DisturbanceKind::kGamma, 2.2);
  EXPECT_TRUE(g.response[0].curve == render::ToneCurve::kGamma && g.response[1].curve == render::ToneCurve::kGamma);
  const auto gr = FidelityRenderOptions(DisturbanceKind::kGammaRight, 2.2);
  EXPECT_TRUE(gr.response[0].IsIdentity() && !gr.response[1].IsIdentity());
  const auto wb = FidelityRenderOptions(DisturbanceKind::kWhiteBalanceRight, 0.1);
  EXPECT_TRUE(wb.response[0].IsIdentity());
  EXPECT_DOUBLE_EQ(wb.response[1].gain_bgr[2], 1.1);
  EXPECT_DOUBLE_EQ(wb.response[1].gain_bgr[0], 0.9);
  EXPECT_FALSE(IsFidelityKind(DisturbanceKind::kNoise));
}

TEST(SweepFidelityTest, SpherePxPosesImageTheSpheresAtTheRadiusAskedFor) {
  SweepConfig c = ParseSweepConfig("disturbances:\n  - kind: clean\n", "ok.yaml");
  c.poses = testing::Scaled(12, 4);
  const auto rig = geometry::StereoRig::Default();
  const world::World w = world::DefaultWorld();
  for (double px : {5.0, 12.0, 30.0}) {
    const auto poses = SpherePxPoses(c, rig, w, px);
    ASSERT_EQ(static_cast<int>(poses.size()), c.poses);
    for (const auto& T : poses) {
      const double r = MeanSphereRadiusPx(rig, w.marker, T);
      // ±5 % from the distance, and up to ~10 % more off the axis (an oblique silhouette).
      EXPECT_GT(r, 0.94 * px) << "x " << T.translation().x();
      EXPECT_LT(r, 1.16 * px) << "x " << T.translation().x();
      EXPECT_TRUE(marker::AllSpheresInside(rig, w.marker, T, 3.0));
    }
  }
  // f = 400 px, r = 20 mm: 40 px needs the marker at 0.20 m, where the overlap of the two
  // views (0.16 m wide) is narrower than the marker (0.17 m).
  EXPECT_NEAR(DistanceForSphereRadius(400.0, 0.02, 40.0), 0.201, 0.001);
  EXPECT_THROW(SpherePxPoses(c, rig, w, 45.0), InputError);
}

class TinyFidelitySweep : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    config_ = new SweepConfig(ParseSweepConfig("disturbances:\n  - kind: clean\n", "tiny.yaml"));
    config_->poses = 2;
    config_->frames = 8;
    evaluator_ = new SweepEvaluator(*config_, geometry::StereoRig::Default(), world::DefaultWorld());
  }
  static void TearDownTestSuite() {
    delete evaluator_;
    delete config_;
  }
  static SweepConfig* config_;
  static SweepEvaluator* evaluator_;
};
SweepConfig* TinyFidelitySweep::config_ = nullptr;
SweepEvaluator* TinyFidelitySweep::evaluator_ = nullptr;

TEST_F(TinyFidelitySweep, ShadowAndSpherePxCellsDetectAndMeasure) {
  DisturbanceSpec sh;
  sh.kind = DisturbanceKind::kShadows;
  sh.name = "shadows";
  for (const auto& r : evaluator_->Evaluate(sh, 0.6)) {
    SCOPED_TRACE(estimation::EstimatorKindName(r.estimator));
    EXPECT_EQ(r.detected, 2);
    EXPECT_LT(r.pos_p95_mm, 5.0);
  }
  DisturbanceSpec px;
  px.kind = DisturbanceKind::kSpherePx;
  px.name = "sphere_px";
  for (const auto& r : evaluator_->Evaluate(px, 20.0)) {
    EXPECT_EQ(r.measure_name, "sphere_radius_px");
    EXPECT_NEAR(r.measure, 20.0, 1.6);
  }
}

}  // namespace
}  // namespace stereodock::report
