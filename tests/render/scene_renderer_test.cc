// Scene renderer honesty checks (docs/rendering.md): sphere masks cover their exact
// silhouettes and nothing else matches a sphere colour, turbidity desaturates, the LED
// hotspot favours near objects, bubbles/occluders/noise behave, the marker lands where the
// rig projects it (also with distortion), and the estimator finds the pose in the pool.
#include "stereodock/render/scene_renderer.h"

#include <cstdio>
#include <random>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "stereodock/common/check.h"
#include "stereodock/estimation/pose_estimator.h"
#include "stereodock/geometry/sphere_silhouette.h"
#include "stereodock/vision/hue_masks.h"
#include "tests/test_util.h"

namespace stereodock::render {
namespace {

using geometry::Isometry3;
using geometry::Side;
using geometry::Vec2;
using geometry::Vec3;

// Marker poses in H: the paper's servoing and docked set points (paper §5.4.2), with a small
// offset and yaw so that nothing is symmetric by accident.
Isometry3 MarkerPose(double x, double y = 0.01, double z = -0.067, double yaw = 0.04) {
  return geometry::MakeIsometry(geometry::RotationFromRollPitchYaw(0.0, 0.0, yaw), Vec3(x, y, z));
}
const Isometry3 kServoing = MarkerPose(0.600);
const Isometry3 kDocked = MarkerPose(0.350, 0.0, -0.067, 0.0);

struct Scene {
  geometry::StereoRig rig = geometry::StereoRig::Default();
  world::World world = world::DefaultWorld();
};

// Normalized elliptical radius of pixel `px` in the silhouette `e` (1 on its boundary).
double EllipseRho(const geometry::PinholeCamera& cam, const geometry::SilhouetteEllipse& e, const Vec2& px) {
  const Vec2 q = cam.PixelToNormalized(px) - e.center;
  const Vec2 v(-e.major_dir.y(), e.major_dir.x());
  const double a = q.dot(e.major_dir) / e.semi_major, b = q.dot(v) / e.semi_minor;
  return std::sqrt(a * a + b * b);
}

// Per camera and sphere: the silhouette (empty when not wholly in front).
std::vector<std::optional<geometry::SilhouetteEllipse>> Silhouettes(const Scene& s, int cam,
                                                                   const Isometry3& H_T_M) {
  std::vector<std::optional<geometry::SilhouetteEllipse>> out;
  for (const auto& sp : s.world.marker.spheres)
    out.push_back(geometry::SphereSilhouette(s.rig.C_T_H(geometry::kSides[cam]) * (H_T_M * sp.center_M),
                                             sp.radius_m));
  return out;
}

struct MaskStats {
  int inside = 0, inside_hit = 0, far_hit = 0;
};

// Sphere i's mask against its silhouette: hits inside 0.85 of it, hits beyond 1.15 (up to
// 3 x, the sphere's neighbourhood where the fitness samples; the whole image is checked by
// NothingElseInThePoolMatchesASphereColour).
MaskStats SphereMaskStats(const geometry::PinholeCamera& cam, const cv::Mat& code, int i,
                          const geometry::SilhouetteEllipse& e) {
  MaskStats m;
  for (int y = 0; y < code.rows; ++y)
    for (int x = 0; x < code.cols; ++x) {
      const double rho = EllipseRho(cam, e, Vec2(x, y));
      const bool hit = (code.at<std::uint8_t>(y, x) >> i) & 1;
      if (rho < 0.85) {
        ++m.inside;
        m.inside_hit += hit;
      }
      if (rho > 1.15 && rho < 3.0 && hit) ++m.far_hit;
    }
  return m;
}

// Pixels of each sphere bit outside every sphere's 1.15 silhouette (for spheres only a few
// pixels across: 1.5 px beyond it, where the antialiased fringe still shows the colour).
std::vector<int> StrayMatches(const Scene& s, int cam, const cv::Mat& code, const Isometry3* H_T_M) {
  const auto& camera = s.rig.camera(geometry::kSides[cam]);
  std::vector<std::optional<geometry::SilhouetteEllipse>> sil;
  if (H_T_M) sil = Silhouettes(s, cam, *H_T_M);
  std::vector<int> stray(s.world.marker.size(), 0);
  for (int y = 0; y < code.rows; ++y)
    for (int x = 0; x < code.cols; ++x) {
      const std::uint8_t c = code.at<std::uint8_t>(y, x);
      if (!c) continue;
      bool near_sphere = false;
      for (const auto& e : sil) {
        if (!e) continue;
        const double r_px = e->semi_minor * camera.intrinsics().fx;
        if (EllipseRho(camera, *e, Vec2(x, y)) <= 1.0 + std::max(0.15, 1.5 / r_px)) near_sphere = true;
      }
      if (near_sphere) continue;
      for (int i = 0; i < s.world.marker.size(); ++i) stray[i] += (c >> i) & 1;
    }
  return stray;
}

cv::Mat Codes(const Scene& s, const cv::Mat& bgr) {
  vision::HueMasker masker(s.world.marker);
  cv::Mat code;
  masker.Compute(bgr, &code);
  return code;
}

// Mean saturation (0..1) of the pixels inside 0.85 of a silhouette, counted along the
// sphere's own hue (S · cos(hue - hue_sphere)): once the sphere's colour is lost in the
// water colour, more water adds saturation of another hue, which this does not count.
double MeanSaturation(const geometry::PinholeCamera& cam, const cv::Mat& bgr, const geometry::SilhouetteEllipse& e,
                      double hue_deg) {
  cv::Mat hsv;
  cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV_FULL);
  double sum = 0.0;
  int n = 0;
  for (int y = 0; y < bgr.rows; ++y)
    for (int x = 0; x < bgr.cols; ++x)
      if (EllipseRho(cam, e, Vec2(x, y)) < 0.85) {
        const cv::Vec3b p = hsv.at<cv::Vec3b>(y, x);
        const double dh = (p[0] * 360.0 / 256.0 - hue_deg) * M_PI / 180.0;
        sum += p[1] / 255.0 * std::cos(dh);
        ++n;
      }
  return n ? sum / n : 0.0;
}

// Mean of the three channels over a (2r+1)² patch around a pixel.
double PatchMean(const cv::Mat& bgr, const Vec2& px, int r = 3) {
  const cv::Rect rect(static_cast<int>(std::lround(px.x())) - r, static_cast<int>(std::lround(px.y())) - r,
                      2 * r + 1, 2 * r + 1);
  const cv::Scalar m = cv::mean(bgr(rect & cv::Rect(0, 0, bgr.cols, bgr.rows)));
  return (m[0] + m[1] + m[2]) / 3.0;
}

TEST(SceneRendererTest, SphereMasksCoverTheirExactSilhouettesAtServoingAndDocked) {
  const Scene s;
  const SceneRenderer renderer(s.rig, s.world, SceneRenderOptions{});
  for (const Isometry3& H_T_M : {kServoing, kDocked}) {
    FrameEffects fx;
    fx.noise_seed = 7;
    const StereoImages im = renderer.Render(renderer.VehiclePoseFor(H_T_M), fx);
    for (int c = 0; c < 2; ++c) {
      const cv::Mat code = Codes(s, im.image[c]);
      const auto sil = Silhouettes(s, c, H_T_M);
      for (int i = 0; i < s.world.marker.size(); ++i) {
        ASSERT_TRUE(sil[i]);
        const MaskStats m = SphereMaskStats(s.rig.camera(geometry::kSides[c]), code, i, *sil[i]);
        const std::string where = "x=" + std::to_string(H_T_M.translation().x()) + " " +
                                  geometry::SideName(geometry::kSides[c]) + " " + s.world.marker.spheres[i].name;
        EXPECT_GT(m.inside, 200) << where;
        EXPECT_GT(m.inside_hit, 0.95 * m.inside) << where << ": " << m.inside_hit << "/" << m.inside;
        EXPECT_EQ(m.far_hit, 0) << where;
      }
    }
  }
}

TEST(SceneRendererTest, NothingElseInThePoolMatchesASphereColour) {
  const Scene s;
  const SceneRenderer renderer(s.rig, s.world, SceneRenderOptions{});
  // The set points (with bubbles in view, away from the spheres), then vehicle poses all
  // over the pool looking at walls, floor, surface and the station from the side.
  FrameEffects fx;
  fx.noise_seed = 11;
  fx.bubbles = {{Vec3(0.12, -0.05, 0.06), 0.004}, {Vec3(0.20, 0.09, 0.08), 0.006}};
  for (const Isometry3& H_T_M : {kServoing, kDocked}) {
    const StereoImages im = renderer.Render(renderer.VehiclePoseFor(H_T_M), fx);
    for (int c = 0; c < 2; ++c) {
      const auto stray = StrayMatches(s, c, Codes(s, im.image[c]), &H_T_M);
      for (int i = 0; i < s.world.marker.size(); ++i)
        EXPECT_LE(stray[i], 5) << "x=" << H_T_M.translation().x() << " camera " << c << " sphere " << i;
    }
  }
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> ux(-1.2, 1.0), uy(-0.8, 0.8), uz(0.15, 0.6), yaw(-M_PI, M_PI),
      tilt(-0.35, 0.35);
  for (int k = 0; k < testing::Scaled(12, 4); ++k) {
    const Isometry3 W_T_H = geometry::MakeIsometry(geometry::RotationFromRollPitchYaw(0.5 * tilt(rng), tilt(rng), yaw(rng)),
                                                   Vec3(ux(rng), uy(rng), uz(rng)));
    const Isometry3 H_T_M = world::RelativeMarkerPose(W_T_H, s.world.station.W_T_M);
    fx.noise_seed = 100 + k;
    const StereoImages im = renderer.Render(W_T_H, fx);
    for (int c = 0; c < 2; ++c) {
      const auto stray = StrayMatches(s, c, Codes(s, im.image[c]), &H_T_M);
      for (int i = 0; i < s.world.marker.size(); ++i) EXPECT_LE(stray[i], 5) << "pose " << k << " camera " << c;
    }
  }
}

TEST(SceneRendererTest, TurbidityDesaturatesSpheresMonotonicallyAndFarOnesMore) {
  const Scene s;
  SceneRenderOptions o;
  o.sensor.noise_sigma = 0.0;
  const SceneRenderer renderer(s.rig, s.world, o);
  const Isometry3 near_pose = MarkerPose(0.40), far_pose = MarkerPose(0.95);
  double loss[2] = {0, 0};
  for (int p = 0; p < 2; ++p) {
    const Isometry3& H_T_M = p == 0 ? near_pose : far_pose;
    const auto sil = Silhouettes(s, 0, H_T_M);
    std::vector<double> prev(s.world.marker.size(), 2.0);
    double first = 0, last = 0;
    for (double t : {0.0, 0.25, 0.5, 0.75, 1.0}) {
      FrameEffects fx;
      fx.turbidity = t;
      const StereoImages im = renderer.Render(renderer.VehiclePoseFor(H_T_M), fx);
      double mean = 0;
      for (int i = 0; i < s.world.marker.size(); ++i) {
        const double sat = MeanSaturation(s.rig.camera(Side::kLeft), im.image[0], *sil[i],
                                          s.world.marker.spheres[i].hue_deg);
        // Down to where the sphere's own colour is gone (the red one first: red light is
        // absorbed fastest); beyond, the water colour is all that is left.
        if (prev[i] > 0.1) {
          EXPECT_LT(sat, prev[i] - 0.01) << "turbidity " << t << " sphere " << i << " at x=" << H_T_M.translation().x();
        }
        prev[i] = sat;
        mean += sat / s.world.marker.size();
      }
      if (t == 0.0) first = mean;
      last = mean;
    }
    loss[p] = first - last;
    std::printf("marker at %.2f m: mean sphere saturation %.2f clear -> %.2f at turbidity 1\n",
                H_T_M.translation().x(), first, last);
  }
  EXPECT_GT(loss[1], loss[0] + 0.05);
}

TEST(SceneRendererTest, LedHotspotBrightensNearObjectsMoreThanFarOnes) {
  const Scene s;
  SceneRenderOptions on, off;
  on.sensor.noise_sigma = off.sensor.noise_sigma = 0.0;
  off.light.leds_on = false;
  const SceneRenderer r_on(s.rig, s.world, on), r_off(s.rig, s.world, off);
  const auto& st = s.world.station;
  // Near: the block's face beside the hole; far: the end wall left of the station.
  const Vec3 face_M(st.face_x_m, 0.5 * (st.block_y_min_m + st.hole_y_m - st.hole_radius_m), st.hole_z_m);
  const Vec2 far_px(60, 300);  // the end wall, left of the station, at both distances
  for (const Isometry3& H_T_M : {kServoing, kDocked}) {
    const Isometry3 W_T_H = r_on.VehiclePoseFor(H_T_M);
    const StereoImages a = r_on.Render(W_T_H, {}), b = r_off.Render(W_T_H, {});
    const Side side = Side::kRight;  // sees the block at both distances
    const auto near_px = s.rig.Project(side, H_T_M * face_M);
    ASSERT_TRUE(near_px && s.rig.camera(side).InImage(*near_px));
    const double near_gain = PatchMean(a.image[1], *near_px) - PatchMean(b.image[1], *near_px);
    const double far_gain = PatchMean(a.image[1], far_px) - PatchMean(b.image[1], far_px);
    std::printf("x=%.2f: LED adds %.1f DN on the block face, %.1f DN on the end wall\n", H_T_M.translation().x(),
                near_gain, far_gain);
    EXPECT_GT(near_gain, 3.0 * std::max(far_gain, 1.0));
    EXPECT_GE(far_gain, 0.0);
  }
}

TEST(SceneRendererTest, BubblesChangeThePixelsTheyCoverAndNothingElse) {
  const Scene s;
  const SceneRenderer renderer(s.rig, s.world, SceneRenderOptions{});
  const Isometry3 W_T_H = renderer.VehiclePoseFor(kServoing);
  FrameEffects fx;
  fx.noise_seed = 3;
  const StereoImages clean = renderer.Render(W_T_H, fx);
  const Bubble bubble{Vec3(0.15, -0.12, 0.05), 0.006};  // in the left camera's lower left
  fx.bubbles = {bubble};
  const StereoImages with = renderer.Render(W_T_H, fx);
  const auto& cam = s.rig.camera(Side::kLeft);
  const auto e = geometry::SphereSilhouette(s.rig.C_T_H(Side::kLeft) * bubble.center_H, bubble.radius_m);
  ASSERT_TRUE(e);
  double inside_diff = 0, rim_v = 0, centre_v = 0;
  int inside = 0, rim = 0, centre = 0, outside_changed = 0;
  cv::Mat hsv;
  cv::cvtColor(with.image[0], hsv, cv::COLOR_BGR2HSV_FULL);
  for (int y = 0; y < 480; ++y)
    for (int x = 0; x < 640; ++x) {
      const double rho = EllipseRho(cam, *e, Vec2(x, y));
      const cv::Vec3b a = clean.image[0].at<cv::Vec3b>(y, x), b = with.image[0].at<cv::Vec3b>(y, x);
      const double d = std::abs(a[0] - b[0]) + std::abs(a[1] - b[1]) + std::abs(a[2] - b[2]);
      if (rho < 0.9) {
        inside_diff += d;
        ++inside;
      } else if (rho > 1.2) {
        outside_changed += d > 0;
      }
      if (rho > 0.85 && rho < 0.97) rim_v += hsv.at<cv::Vec3b>(y, x)[2], ++rim;
      if (rho < 0.4) centre_v += hsv.at<cv::Vec3b>(y, x)[2], ++centre;
    }
  ASSERT_GT(inside, 50);
  EXPECT_GT(inside_diff / inside, 15.0);
  EXPECT_EQ(outside_changed, 0);
  EXPECT_GT(rim_v / rim, centre_v / centre + 10.0) << "the totally reflecting rim is brighter";
  EXPECT_EQ(cv::norm(clean.image[1], with.image[1], cv::NORM_L1), 0.0) << "the bubble is out of the right view";
}

TEST(SceneRendererTest, OccluderHidesTheSphereBehindIt) {
  const Scene s;
  const SceneRenderer renderer(s.rig, s.world, SceneRenderOptions{});
  const Isometry3 W_T_H = renderer.VehiclePoseFor(kServoing);
  // A grey sphere 10 cm in front of the red sphere on the left camera's line of sight.
  const Vec3 red_W = s.world.station.W_T_M * s.world.marker.spheres[0].center_M;
  const Vec3 cam_W = W_T_H * s.rig.H_T_C(Side::kLeft).translation();
  FrameEffects fx;
  fx.noise_seed = 4;
  const StereoImages clean = renderer.Render(W_T_H, fx);
  fx.occluders = {{red_W + 0.1 * (cam_W - red_W).normalized(), 0.03, {0.4, 0.4, 0.4}}};
  const StereoImages with = renderer.Render(W_T_H, fx);
  const cv::Mat c0 = Codes(s, clean.image[0]), c1 = Codes(s, with.image[0]);
  const int before = cv::countNonZero(vision::SphereMask(c0, 0));
  const int after = cv::countNonZero(vision::SphereMask(c1, 0));
  EXPECT_GT(before, 300);
  EXPECT_LE(after, 5);
  EXPECT_GT(cv::norm(clean.image[0], with.image[0], cv::NORM_L1), 0.0);
  // The other spheres keep their masks.
  for (int i = 1; i < 3; ++i)
    EXPECT_NEAR(cv::countNonZero(vision::SphereMask(c1, i)), cv::countNonZero(vision::SphereMask(c0, i)), 5);
  EXPECT_THROW(
      {
        FrameEffects many;
        many.occluders.resize(SceneRenderer::kMaxOccluders + 1);
        (void)renderer.Render(W_T_H, many);
      },
      stereodock::InvariantError);
}

TEST(SceneRendererTest, NoiseIsSeededAndHasItsSigma) {
  const Scene s;
  SceneRenderOptions o;
  o.sensor.noise_sigma = 3.0;
  const SceneRenderer renderer(s.rig, s.world, o);
  const Isometry3 W_T_H = renderer.VehiclePoseFor(kServoing);
  FrameEffects fx;
  fx.noise_seed = 21;
  const StereoImages a = renderer.Render(W_T_H, fx), b = renderer.Render(W_T_H, fx);
  fx.noise_seed = 22;
  const StereoImages c = renderer.Render(W_T_H, fx);
  for (int k = 0; k < 2; ++k) {
    EXPECT_EQ(cv::norm(a.image[k], b.image[k], cv::NORM_L1), 0.0);
    EXPECT_GT(cv::norm(a.image[k], c.image[k], cv::NORM_L1), 0.0);
  }
  // The difference of two noise draws has sigma √2 · 3 DN (mid-grey pixels: no clipping).
  cv::Mat d;
  cv::subtract(a.image[0], c.image[0], d, cv::noArray(), CV_32F);
  cv::Scalar mean, sd;
  cv::meanStdDev(d.reshape(1), mean, sd);
  EXPECT_NEAR(sd[0], std::sqrt(2.0) * 3.0, 0.6);
  EXPECT_NEAR(mean[0], 0.0, 0.1);
  // A renderer built with another sensor seed draws other noise for the same frame seed.
  o.sensor.seed = 2;
  const StereoImages e = SceneRenderer(s.rig, s.world, o).Render(W_T_H, fx);
  EXPECT_GT(cv::norm(c.image[0], e.image[0], cv::NORM_L1), 0.0);
}

// Centroid (pixels) of a closed polygon.
Vec2 PolygonCentroid(const std::vector<Vec2>& p) {
  double a = 0, cx = 0, cy = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec2& u = p[i];
    const Vec2& v = p[(i + 1) % p.size()];
    const double cr = u.x() * v.y() - v.x() * u.y();
    a += cr;
    cx += (u.x() + v.x()) * cr;
    cy += (u.y() + v.y()) * cr;
  }
  return Vec2(cx / (3 * a), cy / (3 * a));
}

TEST(SceneRendererTest, MarkerLandsWhereTheRigProjectsTheRelativePose) {
  // A lens with distortion, and a vehicle somewhere in the pool, rolled, pitched, yawed.
  geometry::CameraIntrinsics k;
  k.distortion = {-0.22, 0.06, 0.001, -0.0008, 0.0};
  const geometry::StereoRig rig(k, k, geometry::RotationFromRollPitchYaw(0.0, 0.01, 0.0), Vec3(-0.16, 0.002, 0.0));
  Scene s;
  s.rig = rig;
  SceneRenderOptions o;
  o.sensor.noise_sigma = 0.0;
  const SceneRenderer renderer(s.rig, s.world, o);
  const Isometry3 W_T_M = s.world.station.W_T_M;
  const Isometry3 W_T_H = W_T_M * geometry::MakeIsometry(geometry::RotationFromRollPitchYaw(0.04, -0.05, 0.12),
                                                         Vec3(0.52, 0.07, -0.04))
                                      .inverse();
  const Isometry3 H_T_M = world::RelativeMarkerPose(W_T_H, W_T_M);
  EXPECT_TRUE(H_T_M.isApprox(W_T_H.inverse() * W_T_M));
  const StereoImages im = renderer.Render(W_T_H, {});
  for (int c = 0; c < 2; ++c) {
    const Side side = geometry::kSides[c];
    const cv::Mat code = Codes(s, im.image[c]);
    for (int i = 0; i < s.world.marker.size(); ++i) {
      const Vec3 p_H = H_T_M * s.world.marker.spheres[i].center_M;
      const auto e = geometry::SphereSilhouette(s.rig.C_T_H(side) * p_H, s.world.marker.spheres[i].radius_m);
      ASSERT_TRUE(e);
      const Vec2 expected = PolygonCentroid(geometry::SilhouettePolyline(s.rig.camera(side), *e, 1.0, 256));
      const cv::Moments m = cv::moments(vision::SphereMask(code, i), true);
      ASSERT_GT(m.m00, 100);
      const Vec2 got(m.m10 / m.m00, m.m01 / m.m00);
      EXPECT_LT((got - expected).norm(), 0.3) << geometry::SideName(side) << " sphere " << i;
      // And the centre projects inside the mask, near its centroid.
      const auto centre = s.rig.Project(side, p_H);
      ASSERT_TRUE(centre);
      EXPECT_LT((got - *centre).norm(), 2.0);
    }
  }
}

TEST(SceneRendererTest, EstimatorFindsThePoseInThePoolWithinTwoMillimetres) {
  const Scene s;
  const SceneRenderer renderer(s.rig, s.world, SceneRenderOptions{});
  const Isometry3 truth = geometry::MakeIsometry(geometry::RotationFromRollPitchYaw(0.0, 0.0, 0.05),
                                                 Vec3(0.600, 0.015, -0.060));
  const Isometry3 W_T_H = renderer.VehiclePoseFor(truth);
  estimation::PoseEstimator est(s.rig, s.world.marker, estimation::EstimatorOptions{}, 17);
  estimation::FrameEstimate r;
  for (int f = 0; f < 30; ++f) {
    FrameEffects fx;
    fx.noise_seed = 1000 + f;  // a still scene filmed for one second: fresh noise each frame
    const StereoImages im = renderer.Render(W_T_H, fx);
    r = est.ProcessFrame(im.image[0], im.image[1], estimation::FrameBudget::Generations(100));
  }
  const double err_mm = 1000.0 * testing::PositionError(r.H_T_M, truth);
  std::printf("pool scene: fitness %.3f, refined %d, error %.2f mm, %.2f deg\n", r.fitness, r.refined, err_mm,
              testing::RotationError(r.H_T_M, truth) * 180.0 / M_PI);
  EXPECT_TRUE(r.detected);
  EXPECT_LT(err_mm, 2.0);
}

TEST(SceneRendererTest, ReducedBackgroundAgreesWithTheFullResolutionReference) {
  const Scene s;
  SceneRenderOptions fast, ref;
  fast.sensor.noise_sigma = ref.sensor.noise_sigma = 0.0;
  ref.background_scale = 1;
  const SceneRenderer a(s.rig, s.world, fast), b(s.rig, s.world, ref);
  for (const Isometry3& H_T_M : {kServoing, kDocked}) {
    const Isometry3 W_T_H = a.VehiclePoseFor(H_T_M);
    const StereoImages x = a.Render(W_T_H, {}), y = b.Render(W_T_H, {});
    for (int c = 0; c < 2; ++c) {
      cv::Mat d;
      cv::absdiff(x.image[c], y.image[c], d);
      const double mean = cv::mean(d.reshape(1))[0];
      EXPECT_LT(mean, 3.0) << "camera " << c << " at x=" << H_T_M.translation().x();
      // The spheres (full resolution in both) are the same.
      const cv::Mat cx = Codes(s, x.image[c]), cy = Codes(s, y.image[c]);
      for (int i = 0; i < 3; ++i)
        EXPECT_NEAR(cv::countNonZero(vision::SphereMask(cx, i)), cv::countNonZero(vision::SphereMask(cy, i)), 8);
    }
  }
}

TEST(SceneRendererTest, LightGainScalesTheImage) {
  const Scene s;
  SceneRenderOptions o;
  o.sensor.noise_sigma = 0.0;
  const SceneRenderer renderer(s.rig, s.world, o);
  const Isometry3 W_T_H = renderer.VehiclePoseFor(kServoing);
  FrameEffects fx;
  const double full = cv::mean(renderer.Render(W_T_H, fx).image[0].reshape(1))[0];
  fx.light_gain = 0.5;
  const double half = cv::mean(renderer.Render(W_T_H, fx).image[0].reshape(1))[0];
  EXPECT_NEAR(half / full, 0.5, 0.05);
}

TEST(SceneRendererTest, RenderIntoReusesBuffersAndMatchesRender) {
  const Scene s;
  const SceneRenderer renderer(s.rig, s.world, SceneRenderOptions{});
  const Isometry3 W_T_H = renderer.VehiclePoseFor(kDocked);
  FrameEffects fx;
  fx.noise_seed = 9;
  StereoImages out;
  renderer.RenderInto(W_T_H, fx, &out);
  const std::uint8_t* data = out.image[0].data;
  RenderStats st;
  renderer.RenderInto(W_T_H, fx, &out, &st);
  EXPECT_EQ(out.image[0].data, data);
  const StereoImages ref = renderer.Render(W_T_H, fx);
  EXPECT_EQ(cv::norm(out.image[0], ref.image[0], cv::NORM_L1), 0.0);
  EXPECT_EQ(cv::norm(out.image[1], ref.image[1], cv::NORM_L1), 0.0);
  EXPECT_EQ(st.background_samples, 2L * 160 * 120);
  EXPECT_GT(st.detail_pixels, 0);
}

// The AVX2 kernels (the 8-wide small-object query and shading, the box samples, the boxes
// of full-resolution background pixels, the pool rows and the output rows) do the scalar and
// SSE2 code's operations in the same order: the images are the same byte for byte, over
// random marker poses from docked to far, with turbidity, bubbles, occluders (one of them
// coloured), a light step and another noise seed, and with LEDs off. (Where the CPU has no
// AVX2 both renders take the same path and the test checks nothing new.)
TEST(SceneRendererTest, Avx2KernelsGiveTheSameImagesAsTheSse2Code) {
  const Scene s;
  SceneRenderer avx2(s.rig, s.world, SceneRenderOptions{});
  SceneRenderer sse2(s.rig, s.world, SceneRenderOptions{});
  sse2.ForceSse2(true);
  EXPECT_FALSE(sse2.UsesAvx2());
  SceneRenderOptions dark;
  dark.light.leds_on = false;
  SceneRenderer avx2_dark(s.rig, s.world, dark), sse2_dark(s.rig, s.world, dark);
  sse2_dark.ForceSse2(true);
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  long pixels = 0, small = 0;
  for (int k = 0; k < 12; ++k) {
    const Isometry3 H_T_M =
        MarkerPose(0.35 + 0.4 * (k / 11.0) + 0.03 * u(rng), 0.08 * u(rng), -0.067 + 0.05 * u(rng), 0.25 * u(rng));
    const Isometry3 W_T_H = avx2.VehiclePoseFor(H_T_M);
    FrameEffects fx;
    fx.noise_seed = static_cast<std::uint64_t>(k);
    if (k % 3 == 1) {
      fx.turbidity = 0.6;
      for (int b = 0; b < 6; ++b)
        fx.bubbles.push_back({Vec3(0.12 + 0.03 * b, -0.1 + 0.04 * b, 0.08), 0.003});
    }
    if (k % 3 == 2) {
      fx.light_gain = 0.7;
      fx.occluders.push_back({W_T_H * Vec3(0.45, 0.03, -0.05), 0.02, {0.3, 0.3, 0.3}});
      fx.occluders.push_back({W_T_H * Vec3(0.62, -0.08, -0.02), 0.03, {0.1, 0.2, 0.8}});
    }
    RenderStats st;
    const StereoImages a = avx2.Render(W_T_H, fx, &st);
    const StereoImages b = sse2.Render(W_T_H, fx);
    const StereoImages c = avx2_dark.Render(W_T_H, fx);
    const StereoImages d = sse2_dark.Render(W_T_H, fx);
    for (int cam = 0; cam < 2; ++cam) {
      EXPECT_EQ(cv::norm(a.image[cam], b.image[cam], cv::NORM_INF), 0.0) << "pose " << k << " camera " << cam;
      EXPECT_EQ(cv::norm(c.image[cam], d.image[cam], cv::NORM_INF), 0.0) << "LEDs off, pose " << k << " camera " << cam;
    }
    pixels += 2L * a.image[0].total();
    small += st.detail_pixels;
  }
  EXPECT_GT(small, pixels / 50);  // the full-resolution pass was exercised
}

// Same frame effects, same image, whatever was rendered before (with bubbles too): the
// simulator's reproducibility rests on it.
TEST(SceneRendererTest, BubbleFramesAreReproducibleWhateverCameBefore) {
  const Scene s;
  const SceneRenderer renderer(s.rig, s.world, SceneRenderOptions{});
  const Isometry3 W_T_H = renderer.VehiclePoseFor(kDocked);
  FrameEffects fx;
  fx.noise_seed = 5;
  for (int k = 0; k < 30; ++k)
    fx.bubbles.push_back({Vec3(0.06 + 0.008 * k, -0.18 + 0.012 * k, 0.14 - 0.01 * k), 0.002 + 0.0002 * k});
  const StereoImages a = renderer.Render(W_T_H, fx);
  StereoImages reused;
  FrameEffects other;
  other.noise_seed = 77;
  other.bubbles = {{Vec3(0.1, 0.05, 0.0), 0.006}};
  renderer.RenderInto(renderer.VehiclePoseFor(kServoing), other, &reused);
  renderer.RenderInto(W_T_H, fx, &reused);
  const StereoImages b = renderer.Render(W_T_H, fx);
  for (int c = 0; c < 2; ++c) {
    EXPECT_EQ(cv::norm(a.image[c], b.image[c], cv::NORM_L1), 0.0) << "camera " << c;
    EXPECT_EQ(cv::norm(a.image[c], reused.image[c], cv::NORM_L1), 0.0) << "camera " << c;
  }
}

// A bubble whose centre lies just outside the image is drawn from its visible part only.
// Its refracted view comes from a region magnified about the (outside) centre, which can
// end before the visible part does; the renderer once read past its copy of that region
// there (one garbage pixel at the image's bottom row in the bubble scenarios, run to run
// different). Under AddressSanitizer the read is caught; here, each frame must also be the
// same whatever was rendered before it.
TEST(SceneRendererTest, BubblesStraddlingTheImageEdgeAreDrawnFromTheirVisiblePart) {
  const Scene s;
  const SceneRenderer renderer(s.rig, s.world, SceneRenderOptions{});
  const Isometry3 W_T_H = renderer.VehiclePoseFor(kServoing);
  const double depth = 0.15, radius = 0.006;
  int frames = 0;
  for (int c = 0; c < 2; ++c) {
    const Side side = geometry::kSides[c];
    const auto& cam = s.rig.camera(side);
    const double r_px = cam.intrinsics().fx * radius / depth;
    const double W = cam.width(), H = cam.height();
    for (double beyond : {0.15, 0.5, 0.85}) {
      const double o = beyond * r_px;
      const Vec2 centres[] = {{0.5 * W, H + o}, {0.5 * W, -o}, {-o, 0.5 * H}, {W + o, 0.5 * H},
                              {W + o, H + o}, {-o, -o}};
      for (const Vec2& px : centres) {
        const Vec3 ray = cam.PixelRay(px);
        const Vec3 c_C = ray * (depth / ray.z());
        FrameEffects fx;
        fx.noise_seed = 9;
        fx.bubbles = {{s.rig.C_T_H(side).inverse() * c_C, radius}};
        const StereoImages a = renderer.Render(W_T_H, fx);
        FrameEffects other;  // a different, larger bubble in between
        other.noise_seed = 9;
        other.bubbles = {{s.rig.C_T_H(side).inverse() * Vec3(0.0, 0.0, 0.12), 0.012}};
        StereoImages scratch = renderer.Render(W_T_H, other);
        renderer.RenderInto(W_T_H, fx, &scratch);
        const StereoImages plain = renderer.Render(W_T_H, [] { FrameEffects f; f.noise_seed = 9; return f; }());
        EXPECT_EQ(cv::norm(a.image[c], scratch.image[c], cv::NORM_L1), 0.0)
            << "camera " << c << ", centre at pixel (" << px.x() << ", " << px.y() << ")";
        // The bubble is visible: it changed some pixels of its camera.
        EXPECT_GT(cv::norm(a.image[c], plain.image[c], cv::NORM_L1), 0.0)
            << "camera " << c << ", centre at pixel (" << px.x() << ", " << px.y() << ")";
        ++frames;
      }
    }
  }
  EXPECT_EQ(frames, 36);
}

TEST(SceneRendererTest, InvalidOptionsAreRejected) {
  const Scene s;
  std::string why;
  EXPECT_TRUE(SceneRenderOptions{}.IsValid(&why)) << why;
  auto bad = [&](auto&& edit, const char* field) {
    SceneRenderOptions o;
    edit(o);
    std::string w;
    EXPECT_FALSE(o.IsValid(&w)) << field;
    EXPECT_NE(w.find(field), std::string::npos) << w;
    EXPECT_THROW(SceneRenderer(s.rig, s.world, o), std::invalid_argument) << field;
  };
  bad([](SceneRenderOptions& o) { o.water.turbidity = 1.5; }, "turbidity");
  bad([](SceneRenderOptions& o) { o.water.attenuation_per_m[2] = -0.1; }, "attenuation");
  bad([](SceneRenderOptions& o) { o.light.led_half_angle_deg = 0.0; }, "led_half_angle_deg");
  bad([](SceneRenderOptions& o) { o.light.sky_dir_W = Vec3::Zero(); }, "sky_dir_W");
  bad([](SceneRenderOptions& o) { o.sensor.noise_sigma = -1.0; }, "noise_sigma");
  bad([](SceneRenderOptions& o) { o.sensor.vignetting = 1.0; }, "vignetting");
  bad([](SceneRenderOptions& o) { o.supersample = 0; }, "supersample");
  bad([](SceneRenderOptions& o) { o.background_scale = 9; }, "background_scale");
  bad([](SceneRenderOptions& o) { o.look.grout_width_m = 0.2; }, "grout_width_m");
}

}  // namespace
}  // namespace stereodock::render
