// The scene renderer's fidelity options (docs/rendering.md "Fidelity options"): shadows
// darken the station's boxes exactly where the marker blocks a light's ray and nowhere else,
// the backing plate spans the marker, the grey of the arms changes the arms only, the
// cameras' responses act per camera, the AVX2 and SSE2 paths still agree, and on pale
// backgrounds and under flat or key light the colour masks still find the spheres.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "stereodock/geometry/sphere_silhouette.h"
#include "stereodock/render/lighting_presets.h"
#include "stereodock/render/scene_renderer.h"
#include "stereodock/vision/hue_masks.h"
#include "tests/test_util.h"

namespace stereodock::render {
namespace {

using geometry::Isometry3;
using geometry::Side;
using geometry::Vec2;
using geometry::Vec3;

Isometry3 MarkerPose(double x, double y = 0.01, double z = -0.067, double yaw = 0.04) {
  return geometry::MakeIsometry(geometry::RotationFromRollPitchYaw(0.0, 0.0, yaw), Vec3(x, y, z));
}

struct Scene {
  geometry::StereoRig rig = geometry::StereoRig::Default();
  world::World world = world::DefaultWorld();
};

// Smallest distance between the ray p + s d (0 < s < s_max) and the segment a-b: golden-
// section search over the segment of the (convex) distance to the ray. Independent of
// shadows.cc's closed form.
double RaySegmentDistance(const Vec3& p, const Vec3& d, double s_max, const Vec3& a, const Vec3& b) {
  auto dist = [&](double t) {
    const Vec3 q = a + t * (b - a);
    const double s = std::clamp((q - p).dot(d), 0.0, s_max);
    return (p + s * d - q).norm();
  };
  constexpr double kG = 0.6180339887498949;
  double lo = 0.0, hi = 1.0, m1 = hi - kG, m2 = lo + kG, f1 = dist(m1), f2 = dist(m2);
  for (int i = 0; i < 30; ++i) {  // 0.618^30: 5e-7 of the segment
    if (f1 < f2) {
      hi = m2, m2 = m1, f2 = f1;
      m1 = hi - kG * (hi - lo), f1 = dist(m1);
    } else {
      lo = m1, m1 = m2, f1 = f2;
      m2 = lo + kG * (hi - lo), f2 = dist(m2);
    }
  }
  return std::min({dist(0.0), dist(1.0), dist(0.5 * (lo + hi))});
}

struct Part {
  Vec3 a, b;
  double r;
};
// The marker's parts in M: spheres, arms, hub, post (docs/rendering.md, the scene table).
std::vector<Part> MarkerParts(const world::World& w) {
  std::vector<Part> out;
  for (const auto& sp : w.marker.spheres) {
    out.push_back({sp.center_M, sp.center_M, sp.radius_m});
    out.push_back({Vec3::Zero(), sp.center_M, w.station.arm_radius_m});
  }
  out.push_back({Vec3::Zero(), Vec3::Zero(), w.station.post_radius_m});
  out.push_back({Vec3::Zero(), Vec3(w.station.back_x_m, 0, 0), w.station.post_radius_m});
  return out;
}

// Entry t of the ray o + t d into the box [lo, hi] (kNo when missed), and the entry normal.
constexpr double kNo = 1e30;
double BoxEntry(const Vec3& o, const Vec3& d, const Vec3& lo, const Vec3& hi, Vec3* n) {
  double t0 = -kNo, t1 = kNo;
  int axis = -1;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d[k]) < 1e-12) {
      if (o[k] < lo[k] || o[k] > hi[k]) return kNo;
      continue;
    }
    double a = (lo[k] - o[k]) / d[k], b = (hi[k] - o[k]) / d[k];
    if (a > b) std::swap(a, b);
    if (a > t0) {
      t0 = a;
      axis = k;
    }
    t1 = std::min(t1, b);
  }
  if (t0 > t1 || t0 <= 0.0 || axis < 0) return kNo;
  *n = Vec3::Zero();
  (*n)[axis] = d[axis] > 0 ? -1.0 : 1.0;
  return t0;
}

enum Cls : int { kOther = 0, kLit = 1, kBlocked = 2, kUnsure = 3, kSkipped = 4 };

// Per pixel of one camera: what the ray sees first among the marker's parts, the block and the
// plate (the renderer's backing plate, computed here from the world), and for a box point
// whether any of `lights` (M; direction when w = 0, position when w = 1) is blocked by a part.
// Under the sanitizers only every third pixel in x and y is classified (the others kSkipped).
cv::Mat Classify(const Scene& s, const SceneRenderOptions& o, int cam, const Isometry3& W_T_H,
                 const std::vector<Eigen::Vector4d>& lights) {
  const auto& st = s.world.station;
  const auto parts = MarkerParts(s.world);
  double py0 = std::min(st.block_y_min_m, -st.post_radius_m), py1 = std::max(st.block_y_max_m, st.post_radius_m);
  double pz0 = std::min(st.block_z_min_m, -st.post_radius_m), pz1 = std::max(st.block_z_max_m, st.post_radius_m);
  for (const auto& sp : s.world.marker.spheres) {
    py0 = std::min(py0, sp.center_M.y() - sp.radius_m);
    py1 = std::max(py1, sp.center_M.y() + sp.radius_m);
    pz0 = std::min(pz0, sp.center_M.z() - sp.radius_m);
    pz1 = std::max(pz1, sp.center_M.z() + sp.radius_m);
  }
  const double m = o.look.backing_plate_margin_m;
  const Vec3 plo(st.back_x_m, py0 - m, pz0 - m), phi(st.back_x_m + o.look.plate_thickness_m, py1 + m, pz1 + m);
  const Vec3 blo(st.face_x_m, st.block_y_min_m, st.block_z_min_m), bhi(st.back_x_m, st.block_y_max_m, st.block_z_max_m);
  const Side side = geometry::kSides[cam];
  const auto& camera = s.rig.camera(side);
  const Isometry3 M_T_C = st.W_T_M.inverse() * W_T_H * s.rig.H_T_C(side);
  const Vec3 o_M = M_T_C.translation();
  const double px_rad = 1.0 / camera.intrinsics().fx;
  // Quick reject: every part lies within 0.15 m of M's origin.
  auto near_marker = [](const Vec3& from, const Vec3& dir, double s_max) {
    const double along = std::clamp(-from.dot(dir), 0.0, s_max);
    return (from + along * dir).norm() < 0.15;
  };
  const int step = testing::Sanitized() ? 3 : 1;
  cv::Mat cls(camera.height(), camera.width(), CV_8UC1, cv::Scalar(step == 1 ? kOther : kSkipped));
  for (int y = 0; y < cls.rows; y += step)
    for (int x = 0; x < cls.cols; x += step) {
      cls.at<std::uint8_t>(y, x) = kOther;
      const Vec3 d = M_T_C.linear() * camera.PixelRay(Vec2(x, y));
      Vec3 nb, np;
      const double tb = BoxEntry(o_M, d, blo, bhi, &nb), tp = BoxEntry(o_M, d, plo, phi, &np);
      const double t = std::min(tb, tp);
      if (t >= kNo) continue;
      const Vec3 n = tb < tp ? nb : np;
      const Vec3 P = o_M + t * d;
      bool unsure = false, in_front = false;
      for (const Part& q : parts) {
        if (!near_marker(o_M, d, t)) break;
        const double dist = RaySegmentDistance(o_M, d, t, q.a, q.b);
        const double slack = 2.0 * px_rad * (q.a - o_M).norm();
        in_front |= dist < q.r + slack;
      }
      if (in_front) continue;  // a part (or its antialiased rim) in front: not a receiver pixel
      if (tb < tp && std::hypot(P.y() - st.hole_y_m, P.z() - st.hole_z_m) < st.hole_radius_m + 0.005) {
        cls.at<std::uint8_t>(y, x) = kUnsure;  // the docking hole (no shadows inside)
        continue;
      }
      bool blocked = false;
      for (const auto& L : lights) {
        Vec3 l = L.head<3>();
        double range = 1e3;
        if (L[3] == 1.0) {
          range = (l - P).norm();
          l = (l - P) / range;
        }
        if (n.dot(l) <= 0.0) continue;  // the face does not see the light
        if (!near_marker(P, l, range)) continue;
        for (const Part& q : parts) {
          const double dist = RaySegmentDistance(P + 1e-6 * n, l, range, q.a, q.b);
          if (std::abs(dist - q.r) < 5e-4) unsure = true;
          if (dist < q.r) blocked = true;
        }
      }
      cls.at<std::uint8_t>(y, x) = unsure ? kUnsure : blocked ? kBlocked : kLit;
    }
  return cls;
}

// Pixels whose (2r+1)² neighbourhood all have class `c` (the background is interpolated
// from every 4th pixel, so its values mix over ±4 px); skipped pixels do not count.
bool Uniform(const cv::Mat& cls, int x, int y, int r, int c) {
  for (int v = std::max(0, y - r); v <= std::min(cls.rows - 1, y + r); ++v)
    for (int u = std::max(0, x - r); u <= std::min(cls.cols - 1, x + r); ++u) {
      const int k = cls.at<std::uint8_t>(v, u);
      if (k != c && k != kSkipped) return false;
    }
  return true;
}

void ExpectShadowsExactlyWhereBlocked(const Scene& s, const SceneRenderOptions& lit_o, const Isometry3& H_T_M,
                                      bool sky, bool leds, double min_dark_dn) {
  SceneRenderOptions shadow_o = lit_o;
  shadow_o.shadows.enabled = true;
  const SceneRenderer lit(s.rig, s.world, lit_o), shadowed(s.rig, s.world, shadow_o);
  const Isometry3 W_T_H = lit.VehiclePoseFor(H_T_M);
  FrameEffects fx;
  const StereoImages a = lit.Render(W_T_H, fx), b = shadowed.Render(W_T_H, fx);
  const Isometry3 M_T_W = s.world.station.W_T_M.inverse();
  std::vector<Eigen::Vector4d> lights;
  if (sky) {
    Eigen::Vector4d L;
    L << M_T_W.linear() * lit_o.light.sky_dir_W.normalized(), 0.0;
    lights.push_back(L);
  }
  if (leds)
    for (const Vec3& p_H : {s.world.vehicle.led_left_H, s.world.vehicle.led_right_H}) {
      Eigen::Vector4d L;
      L << M_T_W * (W_T_H * p_H), 1.0;
      lights.push_back(L);
    }
  const int cam = 0;  // the left camera: the rod stays out of its view
  const cv::Mat cls = Classify(s, lit_o, cam, W_T_H, lights);
  int n_blocked = 0, n_lit = 0, n_other = 0;
  for (int y = 0; y < cls.rows; ++y)
    for (int x = 0; x < cls.cols; ++x) {
      const cv::Vec3b pa = a.image[cam].at<cv::Vec3b>(y, x), pb = b.image[cam].at<cv::Vec3b>(y, x);
      const int c = cls.at<std::uint8_t>(y, x);
      // ±5 px alike (±8 px of the classified grid under the sanitizers).
      if (c == kUnsure || c == kSkipped || !Uniform(cls, x, y, testing::Sanitized() ? 8 : 5, c)) continue;
      if (c == kBlocked) {
        ++n_blocked;
        for (int k = 0; k < 3; ++k)
          ASSERT_GE(pa[k] - pb[k], min_dark_dn) << "not darkened at (" << x << ", " << y << ") channel " << k;
      } else {
        (c == kLit ? n_lit : n_other) += 1;
        ASSERT_EQ(pa, pb) << "changed at (" << x << ", " << y << "), class " << c;
      }
    }
  const int per = testing::Sanitized() ? 9 : 1;  // pixels per classified one
  // The pose and lights put a shadow in view (sphere shadows ~25 px across).
  EXPECT_GT(n_blocked * per, testing::Sanitized() ? 20 : 50);
  EXPECT_GT(n_lit * per, 1000);
  EXPECT_GT(n_other * per, 1000);
}

SceneRenderOptions PlateOptions() {
  SceneRenderOptions o;
  o.sensor.noise_sigma = 0.0;  // pixel for pixel: the same image except the shadows
  o.look.backing_plate = true;
  return o;
}

TEST(SceneFidelityTest, KeyLightShadowDarkensTheBoxesWhereItsRayIsBlockedAndNowhereElse) {
  const Scene s;
  SceneRenderOptions o = PlateOptions();
  o.light = KeyLighting(0.9, o.light);
  o.light.leds_on = false;
  ExpectShadowsExactlyWhereBlocked(s, o, MarkerPose(0.55), true, false, 20.0);
}

TEST(SceneFidelityTest, LedShadowsDarkenTheBoxesWhereTheirRaysAreBlockedAndNowhereElse) {
  const Scene s;
  SceneRenderOptions o = PlateOptions();
  o.light = FlatLighting(o.light);
  o.light.led_power *= 3.0;
  ExpectShadowsExactlyWhereBlocked(s, o, MarkerPose(0.40, 0.02, -0.05), false, true, 4.0);
}

TEST(SceneFidelityTest, SoftShadowsLieBetweenLitAndHardAndBlurTheEdge) {
  const Scene s;
  SceneRenderOptions o = PlateOptions();
  o.light = KeyLighting(0.9, o.light);
  o.light.leds_on = false;
  SceneRenderOptions hard = o, soft = o;
  hard.shadows.enabled = soft.shadows.enabled = true;
  soft.shadows.sky_angular_radius_deg = 3.0;
  const SceneRenderer rl(s.rig, s.world, o), rh(s.rig, s.world, hard), rs(s.rig, s.world, soft);
  const Isometry3 W_T_H = rl.VehiclePoseFor(MarkerPose(0.55));
  const cv::Mat L = rl.Render(W_T_H, {}).image[0], H = rh.Render(W_T_H, {}).image[0], S = rs.Render(W_T_H, {}).image[0];
  long between = 0, partial = 0, hard_partial = 0;
  for (int y = 0; y < L.rows; ++y)
    for (int x = 0; x < L.cols; ++x) {
      const int l = L.at<cv::Vec3b>(y, x)[1], h = H.at<cv::Vec3b>(y, x)[1], sv = S.at<cv::Vec3b>(y, x)[1];
      if (l == h && l == sv) continue;
      between += sv >= std::min(l, h) - 1 && sv <= std::max(l, h) + 1;
      partial += sv < l - 2 && sv > h + 2;   // half-shadow where the hard one is dark
      hard_partial += h < l - 2 && h > l - 10;  // the hard edge's interpolation ramp only
      ASSERT_LE(sv, l + 1) << "(" << x << ", " << y << ")";  // a shadow never brightens
    }
  EXPECT_GT(between, 0);
  EXPECT_GT(partial, 3 * hard_partial) << "the penumbra is wider than the hard edge's ramp";
}

TEST(SceneFidelityTest, BackingPlateSpansTheMarkerAndTheDefaultPlateDoesNot) {
  const Scene s;
  SceneRenderOptions o;
  o.sensor.noise_sigma = 0.0;
  o.look.plate_bgr = {0.9, 0.1, 0.9};  // magenta, for this test: unlike anything in the pool
  SceneRenderOptions p = o;
  p.look.backing_plate = true;
  const SceneRenderer r0(s.rig, s.world, o), r1(s.rig, s.world, p);
  const Isometry3 H_T_M = MarkerPose(0.6);
  const cv::Mat a = r0.Render(r0.VehiclePoseFor(H_T_M), {}).image[0], b = r1.Render(r1.VehiclePoseFor(H_T_M), {}).image[0];
  // Up-left of the marker and left of it, on the plate's plane: pool behind the default
  // plate (which spans only the block and the post), the plate with the option; the block's
  // face shows in both.
  const auto& cam = s.rig.camera(Side::kLeft);
  const auto& st = s.world.station;
  for (const Vec3& p_M : {Vec3(st.back_x_m, -0.12, -0.08), Vec3(st.back_x_m, -0.18, 0.05)}) {
    const auto px = cam.Project(s.rig.C_T_H(Side::kLeft) * (H_T_M * p_M));
    ASSERT_TRUE(px);
    const cv::Vec3b pa = a.at<cv::Vec3b>(cvRound(px->y()), cvRound(px->x()));
    const cv::Vec3b pb = b.at<cv::Vec3b>(cvRound(px->y()), cvRound(px->x()));
    EXPECT_LT(pa[0] - pa[1], 20) << p_M.transpose() << ": pool (aqua) without the backing plate";
    EXPECT_GT(pb[0] - pb[1], 40) << p_M.transpose() << ": the magenta plate with it";
  }
  const auto face = cam.Project(s.rig.C_T_H(Side::kLeft) * (H_T_M * Vec3(st.face_x_m, 0.5 * (st.block_y_min_m + st.hole_y_m - st.hole_radius_m), st.block_z_min_m + 0.01)));
  ASSERT_TRUE(face);
  EXPECT_EQ(a.at<cv::Vec3b>(cvRound(face->y()), cvRound(face->x())), b.at<cv::Vec3b>(cvRound(face->y()), cvRound(face->x())));
}

TEST(SceneFidelityTest, ArmGreyAndGlossChangeOnlyTheArmsHubAndPost) {
  const Scene s;
  SceneRenderOptions o;
  o.sensor.noise_sigma = 0.0;
  SceneRenderOptions m = o;
  m.look.metal_bgr = {0.9, 0.9, 0.9};
  m.look.metal_gloss = 3.0;
  const SceneRenderer r0(s.rig, s.world, o), r1(s.rig, s.world, m);
  const Isometry3 H_T_M = MarkerPose(0.5);
  const Isometry3 W_T_H = r0.VehiclePoseFor(H_T_M);
  const StereoImages a = r0.Render(W_T_H, {}), b = r1.Render(W_T_H, {});
  const auto parts = MarkerParts(s.world);
  for (int c = 0; c < 2; ++c) {
    const Side side = geometry::kSides[c];
    const auto& cam = s.rig.camera(side);
    const Isometry3 M_T_C = (s.rig.C_T_H(side) * H_T_M).inverse();
    int changed = 0, brighter = 0;
    for (int y = 0; y < cam.height(); ++y)
      for (int x = 0; x < cam.width(); ++x) {
        const cv::Vec3b pa = a.image[c].at<cv::Vec3b>(y, x), pb = b.image[c].at<cv::Vec3b>(y, x);
        if (pa == pb) continue;
        ++changed;
        brighter += pb[1] > pa[1];
        // The pixel's ray passes within the metal parts' radius + 1.5 px (their rims).
        const Vec3 d = M_T_C.linear() * cam.PixelRay(Vec2(x, y)), o_M = M_T_C.translation();
        double best = 1e9;
        for (std::size_t k = 0; k < parts.size(); ++k) {
          if (parts[k].r == s.world.marker.spheres[0].radius_m && parts[k].a == parts[k].b) continue;  // spheres
          best = std::min(best, RaySegmentDistance(o_M, d, 10.0, parts[k].a, parts[k].b) - parts[k].r -
                                    1.5 * (parts[k].a - o_M).norm() / cam.intrinsics().fx);
        }
        ASSERT_LT(best, 0.0) << "changed pixel (" << x << ", " << y << ") away from the arms, camera " << c;
      }
    EXPECT_GT(changed, 100) << c;
    EXPECT_GT(brighter, 0.9 * changed) << c;
  }
}

TEST(SceneFidelityTest, EachCamerasResponseActsOnItsOwnImage) {
  const Scene s;
  SceneRenderOptions o;
  SceneRenderOptions w = o;
  w.response[1].gain_bgr = WarmerGains(0.1);  // the right camera 10 % warmer
  SceneRenderOptions g = o;
  g.response[0].curve = ToneCurve::kSrgb;
  g.response[1].curve = ToneCurve::kGamma;
  g.response[1].gamma = 2.2;
  const SceneRenderer r0(s.rig, s.world, o), rw(s.rig, s.world, w), rg(s.rig, s.world, g);
  const Isometry3 W_T_H = r0.VehiclePoseFor(MarkerPose(0.6));
  FrameEffects fx;
  fx.noise_seed = 3;
  const StereoImages a = r0.Render(W_T_H, fx), b = rw.Render(W_T_H, fx), c = rg.Render(W_T_H, fx);
  EXPECT_EQ(cv::norm(a.image[0], b.image[0], cv::NORM_INF), 0.0);  // left untouched
  // Right: every pixel is the default's times the gain (rounded, clipped), so the mean of
  // each channel moves by its gain.
  const cv::Vec3d gain = w.response[1].gain_bgr;
  cv::Vec3d sa(0, 0, 0), sb(0, 0, 0);
  for (int y = 0; y < a.image[1].rows; ++y)
    for (int x = 0; x < a.image[1].cols; ++x) {
      const cv::Vec3b pa = a.image[1].at<cv::Vec3b>(y, x), pb = b.image[1].at<cv::Vec3b>(y, x);
      bool clipped = false;
      for (int k = 0; k < 3; ++k) {
        ASSERT_LE(std::abs(pb[k] - std::min(255.0, gain[k] * pa[k])), 0.5 + 1e-9) << x << " " << y << " " << k;
        clipped |= pa[k] == 255 || gain[k] * pa[k] > 254.5;
      }
      if (clipped) continue;  // the means over the pixels the gain does not clip
      for (int k = 0; k < 3; ++k) {
        sa[k] += pa[k];
        sb[k] += pb[k];
      }
    }
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(sb[k] / sa[k], gain[k], 0.005) << k;
  // Tone curves: each camera its own table.
  const auto tl = ResponseTable(g.response[0]), tr = ResponseTable(g.response[1]);
  for (int cam = 0; cam < 2; ++cam)
    for (int y = 0; y < a.image[cam].rows; y += 3)
      for (int x = 0; x < a.image[cam].cols; x += 3)
        for (int k = 0; k < 3; ++k)
          ASSERT_EQ(c.image[cam].at<cv::Vec3b>(y, x)[k], (cam ? tr : tl)[k][a.image[cam].at<cv::Vec3b>(y, x)[k]]);
}

TEST(SceneFidelityTest, FidelityOptionsGiveTheSameImagesWithAndWithoutAvx2) {
  const Scene s;
  SceneRenderOptions o;
  o.look.backing_plate = true;
  o.look.metal_bgr = {0.8, 0.8, 0.8};
  o.look.metal_gloss = 2.0;
  o.light = KeyLighting(0.7, o.light);
  o.shadows.enabled = true;
  o.shadows.sky_angular_radius_deg = 2.0;
  o.shadows.led_radius_m = 0.02;
  o.response[1].curve = ToneCurve::kSrgb;
  o.response[1].gain_bgr = WarmerGains(0.1);
  SceneRenderer r(s.rig, s.world, o);
  if (!r.UsesAvx2()) GTEST_SKIP() << "no AVX2 on this CPU";
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < testing::Scaled(4, 2); ++k) {
    const Isometry3 H_T_M = MarkerPose(0.45 + 0.15 * (u(rng) + 1.0), 0.05 * u(rng), -0.06 + 0.04 * u(rng), 0.1 * u(rng));
    FrameEffects fx;
    fx.noise_seed = static_cast<std::uint64_t>(k);
    r.ForceSse2(false);
    const StereoImages a = r.Render(r.VehiclePoseFor(H_T_M), fx);
    r.ForceSse2(true);
    const StereoImages b = r.Render(r.VehiclePoseFor(H_T_M), fx);
    for (int c = 0; c < 2; ++c) EXPECT_EQ(cv::norm(a.image[c], b.image[c], cv::NORM_INF), 0.0) << k << " " << c;
  }
}

// Pale and white backgrounds, flat and key light: the estimator's (adaptive) colour masks
// still cover each sphere's silhouette and nothing around it. (Farther away they do mark a few
// scattered noisy pixels in dark regions and, in the right camera, the grey rod as red: 68
// pixels at 0.8 m in the default scene, 173 with the white plate; docs/rendering.md.)
TEST(SceneFidelityTest, MasksStillFindTheSpheresOnPaleBackgroundsAndUnderFlatOrKeyLight) {
  const Scene s;
  struct Case {
    const char* name;
    SceneRenderOptions o;
  };
  std::vector<Case> cases;
  SceneRenderOptions white_plate;
  white_plate.look.backing_plate = true;
  white_plate.look.plate_bgr = {0.95, 0.95, 0.95};
  cases.push_back({"white plate", white_plate});
  SceneRenderOptions pale_pool;
  pale_pool.look.tile_bgr = {0.92, 0.92, 0.92};
  pale_pool.look.grout_bgr = {0.85, 0.85, 0.85};
  cases.push_back({"white pool", pale_pool});
  SceneRenderOptions flat;
  flat.light = FlatLighting(flat.light);
  cases.push_back({"flat light", flat});
  SceneRenderOptions key = white_plate;
  key.light = KeyLighting(0.8, key.light);
  key.shadows.enabled = true;
  cases.push_back({"key light, shadows on the white plate", key});
  for (const Case& c : cases) {
    const SceneRenderer r(s.rig, s.world, c.o);
    for (const Isometry3& H_T_M : {MarkerPose(0.45), MarkerPose(0.8, -0.05, -0.02, -0.1)}) {
      FrameEffects fx;
      fx.noise_seed = 5;
      const StereoImages im = r.Render(r.VehiclePoseFor(H_T_M), fx);
      vision::HueMasker masker(s.world.marker);
      vision::StereoCodes codes;
      masker.ComputeStereo(im.image[0], im.image[1], &codes);
      for (int cam = 0; cam < 2; ++cam) {
        const Side side = geometry::kSides[cam];
        const auto& camera = s.rig.camera(side);
        for (int i = 0; i < s.world.marker.size(); ++i) {
          const auto& sp = s.world.marker.spheres[i];
          const auto e = geometry::SphereSilhouette(s.rig.C_T_H(side) * (H_T_M * sp.center_M), sp.radius_m);
          ASSERT_TRUE(e);
          int inside = 0, hit = 0, stray = 0;
          for (int y = 0; y < camera.height(); ++y)
            for (int x = 0; x < camera.width(); ++x) {
              const bool on = (codes.code[cam].at<std::uint8_t>(y, x) >> i) & 1;
              const Vec2 q = camera.PixelToNormalized(Vec2(x, y)) - e->center;
              const Vec2 v(-e->major_dir.y(), e->major_dir.x());
              const double a = q.dot(e->major_dir) / e->semi_major, b = q.dot(v) / e->semi_minor;
              const double rho = std::sqrt(a * a + b * b);
              if (rho < 0.85) {
                ++inside;
                hit += on;
              } else if (rho > 1.3 && rho < 3.0 && on) {
                ++stray;  // in the sphere's neighbourhood, where the fitness samples
              }
            }
          SCOPED_TRACE(std::string(c.name) + ", x " + std::to_string(H_T_M.translation().x()) + ", " +
                       geometry::SideName(side) + " " + sp.name);
          EXPECT_GT(hit, 0.9 * inside) << hit << "/" << inside;
          EXPECT_LE(stray, 3);
        }
      }
    }
  }
}

// What the sweep's bad cells do to the (adaptive) colour masks, on one frame at 0.7 m: the
// spheres stay covered, and the test prints per camera and sphere the pixels of its bit
// beyond 1.5× its silhouette and the offset of the mask's centroid (within 1.5×) from the
// silhouette's centre (docs/robustness.md "Renderer fidelity" quotes them).
TEST(SceneFidelityTest, MasksUnderKeyLightGammaAndWhiteBalanceDifferences) {
  const Scene s;
  struct Case {
    const char* name;
    SceneRenderOptions o;
  };
  std::vector<Case> cases(5);
  cases[0].name = "default";
  cases[1].name = "key light 0.9";
  cases[1].o.light = KeyLighting(0.9, cases[1].o.light);
  cases[2].name = "gamma 2.2 both";
  for (auto& r : cases[2].o.response) {
    r.curve = ToneCurve::kGamma;
    r.gamma = 2.2;
  }
  cases[3].name = "gamma 2.2 right";
  cases[3].o.response[1] = cases[2].o.response[1];
  cases[4].name = "right 20 % warmer";
  cases[4].o.response[1].gain_bgr = WarmerGains(0.2);
  const Isometry3 H_T_M = geometry::MakeIsometry(geometry::RotationFromRollPitchYaw(0.01, -0.02, 0.08), Vec3(0.7, 0.05, -0.03));
  for (const Case& c : cases) {
    const SceneRenderer r(s.rig, s.world, c.o);
    FrameEffects fx;
    fx.noise_seed = 5;
    const StereoImages im = r.Render(r.VehiclePoseFor(H_T_M), fx);
    vision::HueMasker masker(s.world.marker);
    vision::StereoCodes codes;
    masker.ComputeStereo(im.image[0], im.image[1], &codes);
    std::printf("%-18s", c.name);
    for (int cam = 0; cam < 2; ++cam) {
      const Side side = geometry::kSides[cam];
      const auto& camera = s.rig.camera(side);
      for (int i = 0; i < s.world.marker.size(); ++i) {
        const auto& sp = s.world.marker.spheres[i];
        const auto e = geometry::SphereSilhouette(s.rig.C_T_H(side) * (H_T_M * sp.center_M), sp.radius_m);
        ASSERT_TRUE(e);
        int inside = 0, hit = 0, far = 0, n = 0;
        Vec2 sum = Vec2::Zero();
        for (int y = 0; y < camera.height(); ++y)
          for (int x = 0; x < camera.width(); ++x) {
            const bool on = (codes.code[cam].at<std::uint8_t>(y, x) >> i) & 1;
            const Vec2 q = camera.PixelToNormalized(Vec2(x, y)) - e->center;
            const Vec2 v(-e->major_dir.y(), e->major_dir.x());
            const double a = q.dot(e->major_dir) / e->semi_major, b = q.dot(v) / e->semi_minor;
            const double rho = std::sqrt(a * a + b * b);
            if (rho < 0.85) {
              ++inside;
              hit += on;
            }
            if (!on) continue;
            if (rho < 1.5) {
              sum += Vec2(x, y);
              ++n;
            } else {
              ++far;
            }
          }
        EXPECT_GT(hit, 0.9 * inside) << c.name << " " << geometry::SideName(side) << " " << sp.name;
        const Vec2 off = sum / std::max(1, n) - camera.NormalizedToPixel(e->center);
        std::printf(" | %s %c far %5d off %+.2f %+.2f", geometry::SideName(side), sp.name[0], far, off.x(), off.y());
      }
    }
    std::printf("\n");
  }
}

TEST(SceneFidelityTest, KeyLightingKeepsTheFrontFacesLightAndSplitsItAsAsked) {
  const double E = FrontFaceIrradiance(LightingOptions{});
  EXPECT_NEAR(E, 0.62 * 0.775, 1e-12);  // the default's sky light does not reach a face towards -x_W
  for (double s : {0.0, 0.3, 0.6, 0.9, 0.98}) {
    const LightingOptions o = KeyLighting(s);
    EXPECT_NEAR(FrontFaceIrradiance(o), E, 1e-12) << s;
    EXPECT_NEAR(o.sky * -o.sky_dir_W.normalized().x() / E, s, 1e-12) << s;
    std::string why;
    EXPECT_TRUE(o.IsValid(&why)) << why;
  }
  EXPECT_EQ(FlatLighting().sky, 0.0);
  EXPECT_EQ(FlatLighting().ground_fraction, 1.0);
  EXPECT_NEAR(KeyLightDirW().norm(), 1.0, 1e-12);
}

TEST(SceneFidelityTest, InvalidFidelityOptionsAreRejected) {
  const Scene s;
  auto rejected = [&](const SceneRenderOptions& o, const std::string& word) {
    std::string why;
    EXPECT_FALSE(o.IsValid(&why));
    EXPECT_NE(why.find(word), std::string::npos) << why;
    EXPECT_THROW(SceneRenderer(s.rig, s.world, o), std::invalid_argument);
  };
  SceneRenderOptions o;
  o.look.metal_gloss = -1.0;
  rejected(o, "metal_gloss");
  o = SceneRenderOptions{};
  o.look.backing_plate_margin_m = 2.0;
  rejected(o, "backing_plate_margin_m");
  o = SceneRenderOptions{};
  o.shadows.sky_angular_radius_deg = 45.0;
  rejected(o, "sky_angular_radius_deg");
  o = SceneRenderOptions{};
  o.response[1].gain_bgr = {1.0, 0.0, 1.0};
  rejected(o, "right");
}

}  // namespace
}  // namespace stereodock::render
