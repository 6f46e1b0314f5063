// The estimator end to end through the pool renderer when one sphere is occluded (the
// partial pose of docs/occlusion.md) and when only distractors are in view (it must never
// fire). Properties over seeded random poses, the sweep's poses and occluder placement
// (report::SweepPoses, render::OccluderForFraction), 10 still frames x 30 generations from a
// cold start as in the sweep.
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "stereodock/docking/docking_state_machine.h"
#include "stereodock/estimation/pose_estimator.h"
#include "stereodock/render/marker_renderer.h"
#include "stereodock/render/occluder_placement.h"
#include "stereodock/render/scene_renderer.h"
#include "stereodock/report/sweep.h"
#include "tests/test_util.h"

namespace stereodock::estimation {
namespace {

using geometry::Isometry3;
using geometry::Vec3;

constexpr int kFrames = 10;
constexpr int kGenerations = 30;

struct Pool {
  geometry::StereoRig rig = geometry::StereoRig::Default();
  world::World world = world::DefaultWorld();
  render::SceneRenderer renderer{rig, world, render::SceneRenderOptions{}};

  std::vector<Vec3> EyesW(const Isometry3& W_T_H) const {
    return {W_T_H * rig.H_T_C(geometry::Side::kLeft).translation(),
            W_T_H * rig.H_T_C(geometry::Side::kRight).translation()};
  }
  // The last of kFrames estimates of a still scene, cold start.
  FrameEstimate Run(const render::StereoImages& im, std::uint64_t seed,
                    const EstimatorOptions& o = EstimatorOptions{}) const {
    PoseEstimator est(rig, world.marker, o, seed);
    FrameEstimate r;
    for (int f = 0; f < kFrames; ++f)
      r = est.ProcessFrame(im.image[0], im.image[1], FrameBudget::Generations(kGenerations));
    return r;
  }
};

std::vector<Isometry3> Poses(const Pool& pool, int n, std::uint64_t seed) {
  report::SweepConfig c;
  c.poses = n;
  c.seed = seed;
  return report::SweepPoses(c, pool.rig, pool.world);
}

// The occluder hiding `fraction` of sphere `i` from both cameras (as the sweep places it).
render::Occluder OccluderFor(const Pool& pool, const Isometry3& W_T_H, int i, double fraction) {
  const auto& sp = pool.world.marker.spheres[static_cast<std::size_t>(i)];
  const Isometry3& W_T_M = pool.world.station.W_T_M;
  return render::OccluderForFraction(W_T_M * sp.center_M, sp.radius_m, pool.EyesW(W_T_H), fraction,
                                     W_T_M.linear() * sp.center_M);
}

// The estimate of a still scene at `H_T_M` with sphere `hidden` wholly hidden from both cameras.
FrameEstimate RunWhollyHidden(const Pool& pool, const Isometry3& H_T_M, int hidden,
                              std::uint64_t noise_seed, std::uint64_t estimator_seed) {
  const Isometry3 W_T_H = pool.renderer.VehiclePoseFor(H_T_M);
  render::FrameEffects fx;
  fx.noise_seed = noise_seed;
  fx.occluders = {OccluderFor(pool, W_T_H, hidden, 1.0)};
  return pool.Run(pool.renderer.Render(W_T_H, fx), estimator_seed);
}

TEST(OcclusionTest, OneSphereWhollyHiddenIsDetectedFromTheOtherTwo) {
  const Pool pool;
  const int n = testing::Scaled(24, 6);
  const auto poses = Poses(pool, n, 11);
  std::vector<double> err_mm;
  int detected = 0, partial = 0;
  for (int k = 0; k < n; ++k) {
    const int hidden = k % 3;
    const FrameEstimate r = RunWhollyHidden(pool, poses[k], hidden, 500 + k, 900 + k);
    if (!r.detected) continue;
    ++detected;
    const double e = 1e3 * testing::PositionError(r.H_T_M, poses[k]);
    err_mm.push_back(e);
    EXPECT_TRUE(r.refined) << "pose " << k;
    EXPECT_LT(e, 20.0) << "pose " << k << ": a false lock";
    if (SpheresUsedCount(r.spheres_used) == 2) {
      ++partial;
      EXPECT_EQ(r.spheres_used, 7u & ~(1u << hidden)) << "pose " << k;
    }
    // The hidden sphere shows no colour under its silhouette; the others are covered.
    for (int i = 0; i < 3; ++i) {
      if (i == hidden) {
        EXPECT_LE(r.sphere_cover[i], 0.05) << "pose " << k;
      } else {
        EXPECT_GE(r.sphere_cover[i], 0.8) << "pose " << k << " sphere " << i;
      }
    }
    EXPECT_DOUBLE_EQ(r.weakest_sphere_cover, r.sphere_cover[hidden]) << "pose " << k;
  }
  std::printf("one sphere wholly hidden: %d/%d detected (%d partial), median %.2f mm, max %.2f mm\n",
              detected, n, partial, err_mm.empty() ? 0.0 : testing::Quantile(err_mm, 0.5),
              err_mm.empty() ? 0.0 : testing::Quantile(err_mm, 1.0));
  EXPECT_GE(detected, (3 * n) / 4);
  EXPECT_EQ(partial, detected);
  if (!err_mm.empty()) {
    EXPECT_LE(testing::Quantile(err_mm, 0.5), 10.0);
  }
}

// Close in, where the docking ends (marker 0.36-0.45 m ahead): the red sphere's edge fit
// has a tangent RMS of 0.5-0.63 px there, above the fixed 0.5 px that refused every
// two-sphere pose with green or blue hidden (the stress runs of docs/robustness.md timed out
// with 18 docking attempts); the limit now grows with the sphere's image radius.
TEST(OcclusionTest, OneSphereWhollyHiddenCloseInIsDetectedFromTheOtherTwo) {
  const Pool pool;
  const int n = 12;  // with the fixed 0.5 px limit 4 of these 12 were detected
  // Poses of the docking phase: the marker near the set point's line (y ≈ 0, z ≈ z_d), level,
  // nearly straight ahead, x from 0.37 to 0.45 m.
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Isometry3> poses;
  for (int k = 0; k < n; ++k)
    poses.push_back(geometry::MakeIsometry(geometry::RotationFromRollPitchYaw(0, 0, 0.03 * u(rng)),
                                           Vec3(0.41 + 0.04 * u(rng), 0.01 * u(rng), -0.067 + 0.01 * u(rng))));
  std::vector<double> err_mm;
  int detected = 0;
  for (int k = 0; k < n; ++k) {
    const int hidden = 1 + k % 2;  // green, blue: the pair left includes the red sphere
    const FrameEstimate r = RunWhollyHidden(pool, poses[k], hidden, 700 + k, 1300 + k);
    if (!r.detected) continue;
    ++detected;
    EXPECT_EQ(r.spheres_used, 7u & ~(1u << hidden)) << "pose " << k;
    err_mm.push_back(1e3 * testing::PositionError(r.H_T_M, poses[k]));
    EXPECT_LT(err_mm.back(), 20.0) << "pose " << k << ": a false lock";
  }
  std::printf("close in, green or blue wholly hidden: %d/%d detected, median %.2f mm\n", detected, n,
              err_mm.empty() ? 0.0 : testing::Quantile(err_mm, 0.5));
  EXPECT_GE(detected, (3 * n) / 4);
  if (!err_mm.empty()) {
    EXPECT_LE(testing::Quantile(err_mm, 0.5), 5.0);
  }
}

TEST(OcclusionTest, OneSphereMostlyHiddenKeepsMillimetres) {
  // 70 % and 90 % of one sphere hidden: whatever pose is detected (full, or partial with
  // the mangled sphere left out) stays within the p95 <= 8 mm.
  const Pool pool;
  const int n = testing::Scaled(18, 6);
  const auto poses = Poses(pool, n, 16);
  std::vector<double> err_mm;
  int detected = 0;
  for (int k = 0; k < n; ++k) {
    const int hidden = k % 3;
    const double fraction = k % 2 == 0 ? 0.7 : 0.9;
    const Isometry3 W_T_H = pool.renderer.VehiclePoseFor(poses[k]);
    render::FrameEffects fx;
    fx.noise_seed = 550 + k;
    fx.occluders = {OccluderFor(pool, W_T_H, hidden, fraction)};
    const FrameEstimate r = pool.Run(pool.renderer.Render(W_T_H, fx), 920 + k);
    if (!r.detected) continue;
    ++detected;
    err_mm.push_back(1e3 * testing::PositionError(r.H_T_M, poses[k]));
    EXPECT_LT(err_mm.back(), 20.0) << "pose " << k << ": a false lock";
  }
  std::printf("one sphere 70/90 %% hidden: %d/%d detected, p95 %.2f mm\n", detected, n,
              err_mm.empty() ? 0.0 : testing::Quantile(err_mm, 0.95));
  EXPECT_GE(detected, n / 2);
  if (!err_mm.empty()) {
    EXPECT_LE(testing::Quantile(err_mm, 0.95), 8.0);
  }
}

// A sphere hidden wholly from the left camera and partly visible in the right (the occluder
// on the left eye's line of sight, 8 cm in front of it): the two-sphere pose takes its turn
// about the pair's axis from the right camera's edges of that sphere instead of the level
// prior alone. Marker roll and pitch up to 6 degrees, so the prior is wrong by that much.
TEST(OcclusionTest, ASphereHiddenInOneImageTurnsThePoseByWhatTheOtherShows) {
  const Pool pool;
  report::SweepConfig c;
  c.poses = testing::Scaled(18, 6);
  c.seed = 41;
  c.roll_pitch_abs_deg = 6.0;
  const auto poses = report::SweepPoses(c, pool.rig, pool.world);
  EstimatorOptions prior_only;
  prior_only.refine.partial_turn_from_missing = false;
  std::vector<double> err_turned, err_prior, rot_turned, rot_prior;
  int turned = 0, cases = 0, detected_turned = 0, detected_prior = 0;
  for (int k = 0; k < static_cast<int>(poses.size()); ++k) {
    const int hidden = k % 3;
    const Isometry3 W_T_H = pool.renderer.VehiclePoseFor(poses[k]);
    const auto& sp = pool.world.marker.spheres[static_cast<std::size_t>(hidden)];
    const Vec3 centre_W = pool.world.station.W_T_M * sp.center_M;
    const auto eyes = pool.EyesW(W_T_H);
    const render::Occluder occ = render::OccluderForFraction(
        centre_W, sp.radius_m, {eyes[0]}, 1.0, pool.world.station.W_T_M.linear() * sp.center_M, 0.08);
    const double right_hidden = render::HiddenFraction(eyes[1], centre_W, sp.radius_m, occ.center_W, occ.radius_m);
    if (right_hidden < 0.2 || right_hidden > 0.85) continue;  // the right camera must show a part
    ++cases;
    render::FrameEffects fx;
    fx.noise_seed = 700 + k;
    fx.occluders = {occ};
    const render::StereoImages im = pool.renderer.Render(W_T_H, fx);
    const FrameEstimate a = pool.Run(im, 300 + k);
    const FrameEstimate b = pool.Run(im, 300 + k, prior_only);
    detected_turned += a.detected;
    detected_prior += b.detected;
    if (!(a.detected && b.detected)) continue;
    turned += a.message.find("turned") != std::string::npos;
    err_turned.push_back(1e3 * testing::PositionError(a.H_T_M, poses[k]));
    err_prior.push_back(1e3 * testing::PositionError(b.H_T_M, poses[k]));
    rot_turned.push_back(testing::RotationError(a.H_T_M, poses[k]) * 180.0 / M_PI);
    rot_prior.push_back(testing::RotationError(b.H_T_M, poses[k]) * 180.0 / M_PI);
  }
  ASSERT_GE(cases, c.poses / 3);
  const double med_t = testing::Quantile(err_turned, 0.5), med_p = testing::Quantile(err_prior, 0.5);
  std::printf("hidden in one image (%d cases, %d and %d detected, %d turned): position median %.2f mm "
              "(prior alone %.2f), max %.2f (%.2f); rotation median %.2f deg (%.2f)\n",
              cases, detected_turned, detected_prior, turned, med_t, med_p, testing::Quantile(err_turned, 1.0), testing::Quantile(err_prior, 1.0),
              testing::Quantile(rot_turned, 0.5), testing::Quantile(rot_prior, 0.5));
  EXPECT_GE(detected_turned, detected_prior);
  EXPECT_GE(detected_turned, (4 * cases) / 5);
  EXPECT_GE(turned, (3 * detected_turned) / 4);
  EXPECT_LT(med_t, 0.6 * med_p);
  EXPECT_LT(testing::Quantile(rot_turned, 0.5), 0.6 * testing::Quantile(rot_prior, 0.5));
  EXPECT_LT(testing::Quantile(err_turned, 1.0), 5.0);
}

TEST(OcclusionTest, OptionsAreValidated) {
  EstimatorOptions o;
  std::string why;
  EXPECT_TRUE(o.IsValid(&why)) << why;
  o.partial_missing_min_fitness = -1.5;
  EXPECT_FALSE(o.IsValid(&why));
  o = EstimatorOptions{};
  o.refine_min_fitness = 1.5;
  EXPECT_FALSE(o.IsValid(&why));
  o = EstimatorOptions{};
  o.refine.partial_pair_tol_m = -1.0;
  EXPECT_FALSE(o.IsValid(&why));
  o = EstimatorOptions{};
  o.refine.partial_turn_max_deg = 0.0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("partial_turn_max_deg"), std::string::npos) << why;
  o = EstimatorOptions{};
  o.refine.partial_turn_min_edges = 2;
  EXPECT_FALSE(o.IsValid(&why));
  o = EstimatorOptions{};
  o.refine.partial_turn_max_outside_fraction = 1.5;
  EXPECT_FALSE(o.IsValid(&why));
}

TEST(OcclusionTest, PartialPoseSwitchedOffDetectsNoWhollyHiddenSphere) {
  // The old behaviour, kept behind RefineOptions::partial_pose: the refinement cannot
  // confirm the GA's pose and an unconfirmed pose needs F >= 0.85, which two spheres of
  // three never reach.
  const Pool pool;
  const auto poses = Poses(pool, 3, 12);
  EstimatorOptions o;
  o.refine.partial_pose = false;
  for (int k = 0; k < 3; ++k) {
    const Isometry3 W_T_H = pool.renderer.VehiclePoseFor(poses[k]);
    render::FrameEffects fx;
    fx.noise_seed = 600 + k;
    fx.occluders = {OccluderFor(pool, W_T_H, k, 1.0)};
    const FrameEstimate r = pool.Run(pool.renderer.Render(W_T_H, fx), 950 + k, o);
    EXPECT_FALSE(r.detected) << "pose " << k;
    EXPECT_EQ(SpheresUsedCount(r.spheres_used), 0);
  }
}

TEST(OcclusionTest, DistractorsWithoutTheMarkerAreNeverDetected) {
  // The vehicle turned 60-120° away from the station (no marker in view) with 3-6 spheres
  // of the marker's colours and size scattered in view: not one detection, whole or
  // partial.
  const Pool pool;
  const auto poses = Poses(pool, testing::Scaled(30, 6), 13);
  const auto& marker = pool.world.marker;
  std::mt19937_64 rng(14);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int fired = 0, would_hold = 0, f_hold = 0;
  const docking::DockingOptions hold;  // the approach hold's two tests at their defaults
  for (std::size_t k = 0; k < poses.size(); ++k) {
    const double yaw = (60.0 + 60.0 * u(rng)) * M_PI / 180 * (u(rng) < 0.5 ? -1.0 : 1.0);
    const Isometry3 W_T_H = pool.renderer.VehiclePoseFor(poses[k]) *
                            geometry::MakeIsometry(geometry::RotationFromRollPitchYaw(0, 0, yaw), Vec3::Zero());
    render::FrameEffects fx;
    fx.noise_seed = 700 + k;
    const int count = 3 + static_cast<int>(k % 4);
    std::vector<Vec3> taken;
    for (int d = 0; d < count; ++d) {
      for (int attempt = 0; attempt < 1000; ++attempt) {
        const double x = 0.3 + 0.5 * u(rng);
        const Vec3 p(x, x * 0.6 * (2 * u(rng) - 1), x * 0.4 * (2 * u(rng) - 1));
        bool ok = true;
        for (const Vec3& q : taken) ok &= (p - q).norm() > 0.06;
        if (!ok) continue;
        taken.push_back(p);
        const auto& sp = marker.spheres[static_cast<std::size_t>(d) % marker.spheres.size()];
        render::Occluder o;
        o.center_W = W_T_H * p;
        o.radius_m = sp.radius_m;
        o.bgr = render::HsvToBgr(sp.hue_deg, pool.renderer.options().look.sphere_saturation,
                                 pool.renderer.options().look.sphere_value) / 255.0;
        fx.occluders.push_back(o);
        break;
      }
    }
    const FrameEstimate r = pool.Run(pool.renderer.Render(W_T_H, fx), 1000 + k);
    // Would the approach hold steer on this pose? F alone often says yes; the cover test no.
    if (r.fitness >= hold.approach_hold_fitness) {
      ++f_hold;
      if (r.weakest_sphere_cover >= hold.approach_hold_min_cover) {
        ++would_hold;
        ADD_FAILURE() << "frame " << k << ": the hold would steer (F = " << r.fitness
                      << ", weakest sphere cover " << r.weakest_sphere_cover << ")";
      }
    }
    if (r.detected) {
      ++fired;
      ADD_FAILURE() << "frame " << k << " (" << count << " distractors): detected with F = " << r.fitness
                    << ", spheres used " << SpheresUsedCount(r.spheres_used);
    }
  }
  std::printf("distractors: %d of %zu frames with F >= %.2f, %d of them with every sphere covered\n", f_hold,
              poses.size(), hold.approach_hold_fitness, would_hold);
  EXPECT_EQ(fired, 0);
  EXPECT_EQ(would_hold, 0);
}

TEST(OcclusionTest, TwoDistractorsTooFarApartForTheMarkerGiveNoPartialPose) {
  // A red and a green sphere 40 mm farther apart than the marker's (a pair the GA can
  // match two spheres of its model to, 2/3 of F, but whose centres do not form the
  // marker's pair): never detected.
  const Pool pool;
  const auto& marker = pool.world.marker;
  const double gap = (marker.spheres[0].center_M - marker.spheres[1].center_M).norm() + 0.04;
  const auto poses = Poses(pool, testing::Scaled(8, 3), 15);
  for (std::size_t k = 0; k < poses.size(); ++k) {
    const Isometry3 W_T_H = pool.renderer.VehiclePoseFor(poses[k]) *
                            geometry::MakeIsometry(geometry::RotationFromRollPitchYaw(0, 0, 1.2), Vec3::Zero());
    render::FrameEffects fx;
    fx.noise_seed = 800 + k;
    const Vec3 a(0.55, -0.03 + 0.01 * static_cast<double>(k), -0.06);
    const Vec3 pts[2] = {a, a + Vec3(0.0, -gap * std::sin(0.5), gap * std::cos(0.5))};
    for (int i = 0; i < 2; ++i) {
      render::Occluder o;
      o.center_W = W_T_H * pts[i];
      o.radius_m = marker.spheres[static_cast<std::size_t>(i)].radius_m;
      o.bgr = render::HsvToBgr(marker.spheres[static_cast<std::size_t>(i)].hue_deg,
                               pool.renderer.options().look.sphere_saturation,
                               pool.renderer.options().look.sphere_value) / 255.0;
      fx.occluders.push_back(o);
    }
    const FrameEstimate r = pool.Run(pool.renderer.Render(W_T_H, fx), 1100 + k);
    EXPECT_FALSE(r.detected) << "frame " << k << ": F = " << r.fitness;
  }
}

}  // namespace
}  // namespace stereodock::estimation
