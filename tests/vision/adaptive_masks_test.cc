// Adaptive colour masks (docs/colour.md) on rendered pool frames: in turbid water they
// recover the spheres' silhouettes where the fixed saturation gate loses them, in clear
// water they cover them as the fixed gates do, and no marker colour appears in frames
// without the marker (with or without turbidity, light changes).
#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "stereodock/estimation/pose_estimator.h"
#include "stereodock/geometry/sphere_silhouette.h"
#include "stereodock/render/scene_renderer.h"
#include "stereodock/report/sweep.h"
#include "stereodock/vision/hue_masks.h"
#include "tests/test_util.h"

namespace stereodock::vision {
namespace {

using geometry::Isometry3;
using geometry::Vec2;
using geometry::Vec3;

struct Scene {
  geometry::StereoRig rig = geometry::StereoRig::Default();
  world::World world = world::DefaultWorld();
  render::SceneRenderer renderer{rig, world, render::SceneRenderOptions{}};
};

const Scene& TheScene() {
  static const Scene s;
  return s;
}

// Normalized elliptical radius of pixel `px` in the silhouette `e` (1 on its boundary).
double EllipseRho(const geometry::PinholeCamera& cam, const geometry::SilhouetteEllipse& e, const Vec2& px) {
  const Vec2 q = cam.PixelToNormalized(px) - e.center;
  const Vec2 v(-e.major_dir.y(), e.major_dir.x());
  const double a = q.dot(e.major_dir) / e.semi_major, b = q.dot(v) / e.semi_minor;
  return std::sqrt(a * a + b * b);
}

struct Coverage {
  int inside = 0, inside_hit = 0;  ///< pixels within 0.85 of the silhouette, and those with the bit
  int ring = 0, ring_hit = 0;      ///< pixels from 1.15 to 2 times it (where the fitness's ring samples)
};

// Sphere i's bit against its exact silhouette in one camera.
Coverage SphereCoverage(const Scene& s, int cam, const cv::Mat& code, int i, const Isometry3& H_T_M) {
  Coverage c;
  const auto& sp = s.world.marker.spheres[static_cast<std::size_t>(i)];
  const auto e = geometry::SphereSilhouette(s.rig.C_T_H(geometry::kSides[cam]) * (H_T_M * sp.center_M), sp.radius_m);
  if (!e) return c;
  const auto& camera = s.rig.camera(geometry::kSides[cam]);
  const Vec2 centre = camera.NormalizedToPixel(e->center);
  const int r = static_cast<int>(std::ceil(2.2 * e->semi_major * camera.intrinsics().fx)) + 2;
  for (int y = std::max(0, static_cast<int>(centre.y()) - r); y <= std::min(code.rows - 1, static_cast<int>(centre.y()) + r); ++y)
    for (int x = std::max(0, static_cast<int>(centre.x()) - r); x <= std::min(code.cols - 1, static_cast<int>(centre.x()) + r); ++x) {
      const double rho = EllipseRho(camera, *e, Vec2(x, y));
      const bool hit = (code.at<std::uint8_t>(y, x) >> i) & 1;
      if (rho < 0.85) {
        ++c.inside;
        c.inside_hit += hit;
      } else if (rho > 1.15 && rho < 2.0) {
        ++c.ring;
        c.ring_hit += hit;
      }
    }
  return c;
}

std::vector<Isometry3> Poses(int n, std::uint64_t seed) {
  report::SweepConfig cfg;
  cfg.seed = seed;
  cfg.poses = n;
  cfg.marker_min_m = 0.4;
  cfg.marker_max_m = 0.9;
  return report::SweepPoses(cfg, TheScene().rig, TheScene().world, false);
}

struct TurbidResult {
  double fixed_good = 0, adaptive_good = 0;  ///< fraction of (pose, camera, sphere) with >= 85 % covered
  double adaptive_mean = 0, fixed_mean = 0;  ///< mean covered fraction
  double adaptive_ring = 0;                  ///< fraction of ring pixels with the sphere's bit
};

TurbidResult MeasureTurbid(double tau, int n) {
  const Scene& s = TheScene();
  HueMasker fixed(s.world.marker), adaptive(s.world.marker, MaskOptions{});
  TurbidResult out;
  int count = 0;
  long ring = 0, ring_hit = 0;
  const auto poses = Poses(n, 17);
  for (std::size_t p = 0; p < poses.size(); ++p) {
    render::FrameEffects fx;
    fx.turbidity = tau;
    fx.noise_seed = 1000 + p;
    const render::StereoImages im = s.renderer.Render(s.renderer.VehiclePoseFor(poses[p]), fx);
    StereoCodes fc, ac;
    for (int c = 0; c < 2; ++c) fixed.Compute(im.image[c], &fc.code[c]);
    adaptive.ComputeStereo(im.image[0], im.image[1], &ac);
    for (int c = 0; c < 2; ++c)
      for (int i = 0; i < s.world.marker.size(); ++i) {
        const Coverage f = SphereCoverage(s, c, fc.code[c], i, poses[p]);
        const Coverage a = SphereCoverage(s, c, ac.code[c], i, poses[p]);
        if (f.inside < 20) continue;
        const double fcov = double(f.inside_hit) / f.inside, acov = double(a.inside_hit) / a.inside;
        out.fixed_good += fcov >= 0.85;
        out.adaptive_good += acov >= 0.85;
        out.fixed_mean += fcov;
        out.adaptive_mean += acov;
        ring += a.ring;
        ring_hit += a.ring_hit;
        ++count;
      }
  }
  out.fixed_good /= count;
  out.adaptive_good /= count;
  out.fixed_mean /= count;
  out.adaptive_mean /= count;
  out.adaptive_ring = ring ? double(ring_hit) / ring : 0.0;
  return out;
}

TEST(AdaptiveMasksTest, RecoverTheSilhouettesInTurbidWaterWhereTheFixedGateFails) {
  const int n = testing::Scaled(40, 8);
  for (const double tau : {0.75, 1.0}) {
    const TurbidResult r = MeasureTurbid(tau, n);
    std::printf("tau %.2f: spheres >= 85 %% covered: fixed %.2f, adaptive %.2f; mean cover fixed %.2f, "
                "adaptive %.2f; ring hits %.4f\n",
                tau, r.fixed_good, r.adaptive_good, r.fixed_mean, r.adaptive_mean, r.adaptive_ring);
    // Measured (40 poses): τ 0.75: fixed 0.38 / mean 0.53, adaptive 0.97 / 0.99; τ 1: fixed
    // 0.02 / 0.09, adaptive 0.77 / 0.90 (the red sphere beyond ~0.7 m is nearly grey).
    EXPECT_LT(r.fixed_good, 0.5) << tau;  // the fixed gate loses most spheres
    EXPECT_LT(r.fixed_mean, 0.6) << tau;
    EXPECT_GT(r.adaptive_good, tau < 0.9 ? 0.9 : 0.65) << tau;
    EXPECT_GT(r.adaptive_mean, tau < 0.9 ? 0.95 : 0.85) << tau;
    EXPECT_LT(r.adaptive_ring, 0.01) << tau;  // no halo: the ring stays clean
  }
}

TEST(AdaptiveMasksTest, CoverTheSilhouettesInClearWaterAsTheFixedGatesDo) {
  const TurbidResult r = MeasureTurbid(0.0, testing::Scaled(20, 5));
  EXPECT_GT(r.adaptive_good, 0.99);
  EXPECT_GT(r.adaptive_mean, r.fixed_mean - 0.01);
  EXPECT_LT(r.adaptive_ring, 0.005);
}

// Marker bits in frames without the marker: the vehicle all over the pool (walls, floor,
// surface, the station from behind and the side, the marker out of view), clear to murky
// water, dim to bright light. The adapted gates are low, so scattered pixels of the tiles,
// the grey station parts and noise do pass (measured over 30 frames: median 0.001 %, p90
// 0.13 %, max 3.5 % of an image, red in clear dim water); none forms a marker: the RM-GA
// detects nothing.
TEST(AdaptiveMasksTest, NoMarkerInFramesWithoutTheMarker) {
  const Scene& s = TheScene();
  HueMasker adaptive(s.world.marker, MaskOptions{});
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> ux(-1.2, 1.0), uy(-0.8, 0.8), uz(0.15, 0.6), yaw(-M_PI, M_PI),
      tilt(-0.35, 0.35);
  int frames = 0;
  std::vector<double> fractions;
  const int wanted = testing::Scaled(30, 6);
  for (int k = 0; frames < wanted && k < 1000; ++k) {
    const Isometry3 W_T_H = geometry::MakeIsometry(
        geometry::RotationFromRollPitchYaw(0.5 * tilt(rng), tilt(rng), yaw(rng)), Vec3(ux(rng), uy(rng), uz(rng)));
    const Isometry3 H_T_M = world::RelativeMarkerPose(W_T_H, s.world.station.W_T_M);
    // Keep only frames where no sphere can be in view of either camera.
    bool visible = false;
    for (int c = 0; c < 2; ++c)
      for (const auto& sp : s.world.marker.spheres) {
        const Vec3 p = s.rig.C_T_H(geometry::kSides[c]) * (H_T_M * sp.center_M);
        if (p.z() > 0.0) {
          const auto px = s.rig.camera(geometry::kSides[c]).Project(p);
          visible |= px && px->x() > -50 && px->x() < 690 && px->y() > -50 && px->y() < 530;
        }
      }
    if (visible) continue;
    render::FrameEffects fx;
    fx.turbidity = std::array<double, 4>{0.0, 0.5, 0.75, 1.0}[frames % 4];
    fx.light_gain = std::array<double, 3>{1.0, 0.4, 2.0}[frames % 3];
    fx.noise_seed = 300 + k;
    const render::StereoImages im = s.renderer.Render(W_T_H, fx);
    StereoCodes codes;
    adaptive.ComputeStereo(im.image[0], im.image[1], &codes);
    for (int c = 0; c < 2; ++c)
      for (int i = 0; i < s.world.marker.size(); ++i) {
        const cv::Mat bit = codes.code[c] & cv::Scalar(1u << i);
        const double f = cv::countNonZero(bit) / static_cast<double>(bit.total());
        fractions.push_back(f);
        EXPECT_LT(f, 0.05) << "frame " << k << " camera " << c << " sphere " << i << " tau " << *fx.turbidity
                           << " light " << fx.light_gain;
      }
    estimation::PoseEstimator est(s.rig, s.world.marker, estimation::EstimatorOptions{}, 100 + k);
    estimation::FrameEstimate e;
    for (int f = 0; f < 5; ++f) e = est.ProcessFrame(im.image[0], im.image[1], estimation::FrameBudget::Generations(30));
    EXPECT_FALSE(e.detected) << "frame " << k << " tau " << *fx.turbidity << " light " << fx.light_gain
                             << " F " << e.fitness;
    ++frames;
  }
  EXPECT_EQ(frames, wanted);
  std::printf("marker bits in marker-free images: median %.5f, p90 %.5f, max %.5f of the pixels\n",
              testing::Quantile(fractions, 0.5), testing::Quantile(fractions, 0.9), testing::Quantile(fractions, 1.0));
  EXPECT_LT(testing::Quantile(fractions, 0.5), 0.001);
}

}  // namespace
}  // namespace stereodock::vision
