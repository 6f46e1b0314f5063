// The classical baseline (blob + triangulation + Umeyama) on rendered stereo pairs with
// known truth: accuracy over 100 seeded random poses with the minimal renderer and in the
// pool scene, the perspective-bias correction against none, moments against the enclosing
// circle (whole and partly hidden spheres), the epipolar gate against a distractor, no
// detection without the marker, invalid frames, options, and the estimator selector.
#include "stereodock/estimation/blob_estimator.h"

#include <cstdio>
#include <random>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "stereodock/estimation/estimator_select.h"
#include "stereodock/geometry/sphere_silhouette.h"
#include "stereodock/render/marker_renderer.h"
#include "stereodock/render/scene_renderer.h"
#include "stereodock/vision/hue_masks.h"
#include "tests/test_util.h"

namespace stereodock::estimation {
namespace {

using geometry::Isometry3;
using geometry::Vec2;
using geometry::Vec3;

struct Errors {
  std::vector<double> pos_mm, rot_deg;
  int detected = 0, n = 0;
  std::vector<std::string> missed;  ///< why each undetected pose was not detected
};

void Print(const char* label, const Errors& e) {
  using testing::Quantile;
  std::printf("%-34s detected %d/%d | position mm: median %.2f p95 %.2f max %.2f | rotation deg: "
              "median %.3f p95 %.3f max %.3f\n",
              label, e.detected, e.n, Quantile(e.pos_mm, 0.5), Quantile(e.pos_mm, 0.95),
              Quantile(e.pos_mm, 1.0), Quantile(e.rot_deg, 0.5), Quantile(e.rot_deg, 0.95),
              Quantile(e.rot_deg, 1.0));
  for (const auto& m : e.missed) std::printf("    not detected, %s\n", m.c_str());
}

std::vector<Isometry3> RandomPoses(int n, std::uint64_t seed) {
  const auto rig = geometry::StereoRig::Default();
  const auto marker = marker::MarkerModel::Default();
  std::mt19937_64 rng(seed);
  const testing::PoseRanges ranges;  // x 0.3-0.9 m, yaw ±15°, roll/pitch ±5°, all inside
  std::vector<Isometry3> truth;
  for (int k = 0; k < n; ++k) truth.push_back(testing::RandomVisiblePose(rig, marker, ranges, rng));
  return truth;
}

/// Renders each pose once (in parallel) and runs every option set on the same images.
enum class Scene { kMinimal, kPool };
std::vector<Errors> RunBlob(Scene scene, const std::vector<Isometry3>& truth,
                        const std::vector<BlobEstimatorOptions>& options) {
  const auto rig = geometry::StereoRig::Default();
  const auto marker = marker::MarkerModel::Default();
  const int n = static_cast<int>(truth.size());
  std::vector<Errors> e(options.size());
  for (auto& x : e) {
    x.pos_mm.assign(n, 0.0);
    x.rot_deg.assign(n, 0.0);
    x.n = n;
  }
  std::vector<std::vector<int>> detected(options.size(), std::vector<int>(n, 0));
  std::vector<std::vector<std::string>> messages(options.size(), std::vector<std::string>(n));
  const render::MarkerRenderer minimal(rig, render::RenderOptions{});
  std::unique_ptr<render::SceneRenderer> pool;
  if (scene == Scene::kPool)
    pool = std::make_unique<render::SceneRenderer>(rig, world::DefaultWorld(), render::SceneRenderOptions{});
#pragma omp parallel for schedule(dynamic)
  for (int k = 0; k < n; ++k) {
    render::StereoImages im;
    if (pool) {
      render::FrameEffects fx;
      fx.noise_seed = 100 + k;
      im = pool->Render(pool->VehiclePoseFor(truth[k]), fx);
    } else {
      im = minimal.Render(marker, truth[k]);
    }
    for (std::size_t o = 0; o < options.size(); ++o) {
      BlobEstimator est(rig, marker, options[o]);
      const FrameEstimate r = est.ProcessFrame(im.image[0], im.image[1]);
      detected[o][k] = r.detected;
      messages[o][k] = "pose " + std::to_string(k) + ": " + r.message;
      // An undetected frame has no pose: count it as a large error, not as a hidden one.
      e[o].pos_mm[k] = r.detected ? 1000.0 * testing::PositionError(r.H_T_M, truth[k]) : 1e3;
      e[o].rot_deg[k] = r.detected ? testing::RotationError(r.H_T_M, truth[k]) * 180.0 / M_PI : 180.0;
    }
  }
  for (std::size_t o = 0; o < options.size(); ++o)
    for (int k = 0; k < n; ++k) {
      e[o].detected += detected[o][k];
      if (!detected[o][k]) e[o].missed.push_back(messages[o][k]);
    }
  return e;
}

BlobEstimatorOptions Options(BlobCentre centre, int bias_iterations) {
  BlobEstimatorOptions o;
  o.centre = centre;
  o.bias_iterations = bias_iterations;
  return o;
}

TEST(BlobEstimatorTest, AccuracyOverHundredRandomPosesMinimalRenderer) {
  const auto truth = RandomPoses(testing::Scaled(100, 20), 11);
  const auto e = RunBlob(Scene::kMinimal, truth,
                     {Options(BlobCentre::kAuto, 3), Options(BlobCentre::kMoments, 3),
                      Options(BlobCentre::kMoments, 0), Options(BlobCentre::kEnclosingCircle, 3)});
  Print("blob (default: auto, corrected)", e[0]);
  Print("blob, moments, bias corrected", e[1]);
  Print("blob, moments, no bias correction", e[2]);
  Print("blob, enclosing circle, corrected", e[3]);
  // Measured (seed 11, 100 poses): median 0.28 mm, p95 0.90, max 1.21; 0.32°, p95 0.89°.
  EXPECT_EQ(e[0].detected, e[0].n);
  EXPECT_LE(testing::Quantile(e[0].pos_mm, 0.5), 0.5);
  EXPECT_LE(testing::Quantile(e[0].pos_mm, 0.95), 1.5);
  EXPECT_LE(testing::Quantile(e[0].pos_mm, 1.0), 3.0);
  EXPECT_LE(testing::Quantile(e[0].rot_deg, 0.5), 0.6);
  EXPECT_LE(testing::Quantile(e[0].rot_deg, 0.95), 1.5);
}

TEST(BlobEstimatorTest, BiasCorrectionReducesTheError) {
  const auto truth = RandomPoses(testing::Scaled(100, 20), 12);
  const auto e = RunBlob(Scene::kMinimal, truth,
                     {Options(BlobCentre::kAuto, 3), Options(BlobCentre::kAuto, 0)});
  const double with_mm = testing::Quantile(e[0].pos_mm, 0.5);
  const double without_mm = testing::Quantile(e[1].pos_mm, 0.5);
  std::printf("median position error: with bias correction %.2f mm, without %.2f mm\n", with_mm,
              without_mm);
  EXPECT_LT(with_mm, without_mm);
  EXPECT_LT(testing::Quantile(e[0].pos_mm, 0.95), testing::Quantile(e[1].pos_mm, 0.95));
}

// Smallest fraction, over both cameras and all spheres, of a sphere's silhouette core
// (inside 0.85 of it) that carries the sphere's colour bit: below ~0.9 the sphere is partly
// hidden (in the pool: by the docking block or the vehicle's rod at some poses).
double MinVisibleFraction(const geometry::StereoRig& rig, const marker::MarkerModel& marker,
                          const render::StereoImages& im, const Isometry3& H_T_M) {
  vision::HueMasker masker(marker);
  double worst = 1.0;
  for (int c = 0; c < 2; ++c) {
    cv::Mat code;
    masker.Compute(im.image[c], &code);
    const auto& cam = rig.camera(geometry::kSides[c]);
    for (int i = 0; i < marker.size(); ++i) {
      const auto e = geometry::SphereSilhouette(rig.C_T_H(geometry::kSides[c]) * (H_T_M * marker.spheres[i].center_M),
                                                marker.spheres[i].radius_m);
      if (!e) return 0.0;
      const Vec2 ctr = cam.NormalizedToPixel(e->center);
      const double r_px = e->semi_major * cam.intrinsics().fx;
      int inside = 0, hit = 0;
      for (int y = static_cast<int>(ctr.y() - r_px) - 1; y <= ctr.y() + r_px + 1; ++y)
        for (int x = static_cast<int>(ctr.x() - r_px) - 1; x <= ctr.x() + r_px + 1; ++x) {
          if (x < 0 || y < 0 || x >= code.cols || y >= code.rows) continue;
          const Vec2 q = cam.PixelToNormalized(Vec2(x, y)) - e->center;
          const Vec2 v(-e->major_dir.y(), e->major_dir.x());
          const double a = q.dot(e->major_dir) / e->semi_major, b = q.dot(v) / e->semi_minor;
          if (a * a + b * b >= 0.85 * 0.85) continue;
          ++inside;
          hit += (code.at<std::uint8_t>(y, x) >> i) & 1;
        }
      worst = std::min(worst, inside ? static_cast<double>(hit) / inside : 0.0);
    }
  }
  return worst;
}

TEST(BlobEstimatorTest, AccuracyOverHundredRandomPosesInThePool) {
  // The realistic scene: water colour, noise, vignetting, LEDs, the station's block and the
  // vehicle's rod, which hide part of the blue sphere at some poses. Poses are split by what
  // the images show (MinVisibleFraction >= 0.9: every sphere whole in both images).
  const auto rig = geometry::StereoRig::Default();
  const auto marker = marker::MarkerModel::Default();
  const auto all = RandomPoses(testing::Scaled(100, 20), 13);
  const render::SceneRenderer pool(rig, world::DefaultWorld(), render::SceneRenderOptions{});
  std::vector<Isometry3> whole, hidden;
  for (std::size_t k = 0; k < all.size(); ++k) {
    render::FrameEffects fx;
    fx.noise_seed = 100 + k;
    const auto im = pool.Render(pool.VehiclePoseFor(all[k]), fx);
    (MinVisibleFraction(rig, marker, im, all[k]) >= 0.9 ? whole : hidden).push_back(all[k]);
  }
  const std::vector<BlobEstimatorOptions> options = {
      Options(BlobCentre::kAuto, 3), Options(BlobCentre::kMoments, 3), Options(BlobCentre::kMoments, 0),
      Options(BlobCentre::kEnclosingCircle, 3)};
  const auto e = RunBlob(Scene::kPool, whole, options);
  Print("pool, whole: auto, corrected", e[0]);
  Print("pool, whole: moments, corrected", e[1]);
  Print("pool, whole: moments, uncorrected", e[2]);
  Print("pool, whole: enclosing circle, corr.", e[3]);
  if (!hidden.empty()) {
    const auto h = RunBlob(Scene::kPool, hidden, options);
    Print("pool, partly hidden: auto, corrected", h[0]);
    Print("pool, partly hidden: moments", h[1]);
    Print("pool, partly hidden: enclosing circle", h[3]);
  }
  ASSERT_GE(whole.size(), all.size() / 2);
  EXPECT_GE(e[0].detected, e[0].n * 98 / 100);
  EXPECT_LE(testing::Quantile(e[0].pos_mm, 0.5), 1.0);
  EXPECT_LE(testing::Quantile(e[0].rot_deg, 0.5), 1.0);
}

// Paints the outer `fraction` of sphere `index`'s silhouette width (on the side away
// from the image centre, in the left image) with the water colour: a partly hidden sphere.
void HidePartOfSphere(const geometry::StereoRig& rig, const marker::MarkerModel& marker,
                      const Isometry3& H_T_M, int index, double fraction, cv::Mat* left) {
  const auto& cam = rig.camera(geometry::Side::kLeft);
  const Vec3 c_C = rig.C_T_H(geometry::Side::kLeft) * (H_T_M * marker.spheres[index].center_M);
  const auto e = geometry::SphereSilhouette(c_C, marker.spheres[index].radius_m);
  ASSERT_TRUE(e.has_value());
  const auto poly = geometry::SilhouettePolyline(cam, *e, 1.0, 96);
  double lo = 1e9, hi = -1e9, top = 1e9, bottom = -1e9;
  for (const Vec2& p : poly) {
    lo = std::min(lo, p.x()), hi = std::max(hi, p.x());
    top = std::min(top, p.y()), bottom = std::max(bottom, p.y());
  }
  const double w = hi - lo;
  const bool cut_left = 0.5 * (lo + hi) < cam.intrinsics().cx;
  const double x0 = cut_left ? lo - 2 : hi - fraction * w, x1 = cut_left ? lo + fraction * w : hi + 2;
  cv::rectangle(*left, cv::Point2d(x0, top - 2), cv::Point2d(x1, bottom + 2), cv::Scalar(110, 95, 40),
                cv::FILLED);
}

TEST(BlobEstimatorTest, EnclosingCircleResistsAPartlyHiddenSphere) {
  // A quarter of the red sphere's width hidden in the left image: the rest of its rim
  // spans more than half the outline, so the enclosing circle is unmoved while the
  // centroid moves towards the visible part (the depth error follows the disparity error).
  const auto rig = geometry::StereoRig::Default();
  const auto marker = marker::MarkerModel::Default();
  const auto truth = RandomPoses(testing::Scaled(40, 10), 14);
  const render::MarkerRenderer renderer(rig, render::RenderOptions{});
  Errors moments, circle, automatic;
  for (const Isometry3& T : truth) {
    auto im = renderer.Render(marker, T);
    HidePartOfSphere(rig, marker, T, 0, 0.25, &im.image[0]);
    for (auto* e : {&moments, &circle, &automatic}) {
      BlobEstimatorOptions o;
      o.centre = e == &moments ? BlobCentre::kMoments
                 : e == &circle ? BlobCentre::kEnclosingCircle
                                : BlobCentre::kAuto;
      BlobEstimator est(rig, marker, o);
      const FrameEstimate r = est.ProcessFrame(im.image[0], im.image[1]);
      ++e->n;
      e->detected += r.detected;
      e->pos_mm.push_back(r.detected ? 1000.0 * testing::PositionError(r.H_T_M, T) : 1e3);
      e->rot_deg.push_back(r.detected ? testing::RotationError(r.H_T_M, T) * 180.0 / M_PI : 180.0);
    }
  }
  Print("1/4 of red hidden: moments", moments);
  Print("1/4 of red hidden: enclosing circle", circle);
  Print("1/4 of red hidden: auto", automatic);
  EXPECT_LT(testing::Quantile(circle.pos_mm, 0.5), testing::Quantile(moments.pos_mm, 0.5));
  EXPECT_LT(testing::Quantile(automatic.pos_mm, 0.5), testing::Quantile(moments.pos_mm, 0.5));
}

TEST(BlobEstimatorTest, EpipolarBandRejectsADistractorOffTheLine) {
  // A red disc larger than the red sphere, 120 px above or below it in the right image only.
  const auto rig = geometry::StereoRig::Default();
  const auto marker = marker::MarkerModel::Default();
  const Isometry3 T = geometry::MakeIsometry(geometry::RotationFromRollPitchYaw(0.02, -0.03, 0.1),
                                             Vec3(0.6, 0.03, -0.05));
  auto im = render::MarkerRenderer(rig, {}).Render(marker, T);
  const Vec2 red = *rig.Project(geometry::Side::kRight, T * marker.spheres[0].center_M);
  const double dy = red.y() > 240 ? -120 : 120;
  cv::circle(im.image[1], cv::Point2d(red.x(), red.y() + dy), 25, cv::Scalar(20, 20, 230), cv::FILLED);
  BlobEstimatorOptions gated, ungated;
  ungated.epipolar_band_px = 0.0;
  const FrameEstimate a = BlobEstimator(rig, marker, gated).ProcessFrame(im.image[0], im.image[1]);
  const FrameEstimate b = BlobEstimator(rig, marker, ungated).ProcessFrame(im.image[0], im.image[1]);
  std::printf("distractor: gated detected %d (%.2f mm), ungated detected %d (%s)\n", a.detected,
              1000.0 * testing::PositionError(a.H_T_M, T), b.detected, b.message.c_str());
  EXPECT_TRUE(a.detected);
  EXPECT_LT(testing::PositionError(a.H_T_M, T), 0.003);
  EXPECT_FALSE(b.detected);
}

// Distractors of the marker's colours larger than its spheres, in both images (so on the
// epipolar lines: a real ball off the marker), over seeded poses: the largest blob of a
// colour is then not the marker's. Trying the few largest per colour and keeping the
// combination that fits the marker's geometry finds the marker; the largest blob alone
// does not.
TEST(BlobEstimatorTest, CandidatesThatFitTheMarkersGeometryBeatLargerDistractors) {
  const auto rig = geometry::StereoRig::Default();
  const auto marker = marker::MarkerModel::Default();
  std::mt19937_64 rng(20261224);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const render::MarkerRenderer renderer(rig, {});
  int found = 0, found_largest_only = 0;
  const int n = 20;
  for (int k = 0; k < n; ++k) {
    const Isometry3 T = geometry::MakeIsometry(geometry::RotationFromRollPitchYaw(0.03 * u(rng), 0.03 * u(rng), 0.15 * u(rng)),
                                               Vec3(0.55 + 0.15 * u(rng), 0.05 * u(rng), 0.04 * u(rng)));
    auto im = renderer.Render(marker, T);
    // A ball of sphere i's colour, 1.6x its radius, 0.12-0.2 m beside the marker at its depth.
    const int i = k % 3;
    const Vec3 ball_H = T.translation() + Vec3(0.0, (u(rng) > 0 ? 1 : -1) * (0.12 + 0.04 * (1 + u(rng))), 0.03 * u(rng));
    const cv::Scalar colour = i == 0 ? cv::Scalar(20, 20, 230) : i == 1 ? cv::Scalar(20, 200, 20) : cv::Scalar(230, 30, 20);
    bool in_view = true;
    for (int c = 0; c < 2; ++c) {
      const auto side = geometry::kSides[c];
      const auto q = rig.Project(side, ball_H);
      const double r_px = 1.6 * rig.camera(side).intrinsics().fx * marker.spheres[static_cast<std::size_t>(i)].radius_m /
                          (rig.C_T_H(side) * ball_H).z();
      in_view &= q && q->x() > r_px && q->x() < rig.width() - r_px && q->y() > r_px && q->y() < rig.height() - r_px;
      if (q) cv::circle(im.image[c], cv::Point2d(q->x(), q->y()), static_cast<int>(r_px), colour, cv::FILLED);
    }
    ASSERT_TRUE(in_view) << k;
    BlobEstimatorOptions largest_only;
    largest_only.candidates_per_colour = 1;
    const FrameEstimate a = BlobEstimator(rig, marker, BlobEstimatorOptions{}).ProcessFrame(im.image[0], im.image[1]);
    const FrameEstimate b = BlobEstimator(rig, marker, largest_only).ProcessFrame(im.image[0], im.image[1]);
    if (a.detected) {
      ++found;
      EXPECT_LT(testing::PositionError(a.H_T_M, T), 0.003) << "pose " << k;
    }
    found_largest_only += b.detected;
  }
  std::printf("larger distractors: %d/%d found with 3 candidates per colour, %d with the largest blob only\n", found,
              n, found_largest_only);
  EXPECT_EQ(found, n);
  EXPECT_EQ(found_largest_only, 0);
}

TEST(BlobEstimatorTest, PlainWaterIsNotDetected) {
  const auto rig = geometry::StereoRig::Default();
  const auto marker = marker::MarkerModel::Default();
  const auto im = render::MarkerRenderer(rig, {}).Render(
      marker, geometry::MakeIsometry(geometry::Mat3::Identity(), Vec3(-1, 0, 0)));
  BlobEstimator est(rig, marker, BlobEstimatorOptions{});
  const FrameEstimate r = est.ProcessFrame(im.image[0], im.image[1]);
  EXPECT_EQ(r.status, FrameStatus::kOk);
  EXPECT_FALSE(r.detected);
  EXPECT_FALSE(r.message.empty());
}

TEST(BlobEstimatorTest, PoolWithTheMarkerBehindTheVehicleIsNotDetected) {
  // The vehicle 0.6 m in front of the station, facing away from it: tiles, walls, the
  // surface, no sphere.
  const auto rig = geometry::StereoRig::Default();
  const render::SceneRenderer pool(rig, world::DefaultWorld(), render::SceneRenderOptions{});
  const Isometry3 behind = geometry::MakeIsometry(geometry::RotationFromRollPitchYaw(0, 0, M_PI),
                                                  Vec3(-0.6, 0.0, -0.067));
  const auto im = pool.Render(pool.VehiclePoseFor(behind), render::FrameEffects{});
  BlobEstimator est(rig, pool.world().marker, BlobEstimatorOptions{});
  const FrameEstimate r = est.ProcessFrame(im.image[0], im.image[1]);
  EXPECT_EQ(r.status, FrameStatus::kOk);
  EXPECT_FALSE(r.detected);
}

TEST(BlobEstimatorTest, BlackImagesAreNotDetected) {
  const auto rig = geometry::StereoRig::Default();
  BlobEstimator est(rig, marker::MarkerModel::Default(), BlobEstimatorOptions{});
  const cv::Mat black = cv::Mat::zeros(480, 640, CV_8UC3);
  const FrameEstimate r = est.ProcessFrame(black, black);
  EXPECT_EQ(r.status, FrameStatus::kOk);
  EXPECT_FALSE(r.detected);
  EXPECT_EQ(r.fitness, 0.0);
}

TEST(BlobEstimatorTest, InvalidFramesReturnAStatusAndNoPose) {
  const auto rig = geometry::StereoRig::Default();
  BlobEstimator est(rig, marker::MarkerModel::Default(), BlobEstimatorOptions{});
  const cv::Mat good(480, 640, CV_8UC3, cv::Scalar(110, 95, 40));
  const cv::Mat small(240, 320, CV_8UC3, cv::Scalar(110, 95, 40));
  const cv::Mat grey(480, 640, CV_8UC1, cv::Scalar(0));
  for (const auto& [l, r] : std::vector<std::pair<cv::Mat, cv::Mat>>{
           {cv::Mat(), good}, {good, cv::Mat()}, {good, small}, {small, small}, {grey, good}}) {
    const FrameEstimate e = est.ProcessFrame(l, r);
    EXPECT_EQ(e.status, FrameStatus::kInvalidFrame);
    EXPECT_FALSE(e.detected);
    EXPECT_FALSE(e.message.empty());
  }
}

TEST(BlobEstimatorTest, InvalidOptionsAreRejected) {
  std::string why;
  EXPECT_TRUE(BlobEstimatorOptions{}.IsValid(&why)) << why;
  auto bad = [](auto edit) {
    BlobEstimatorOptions o;
    edit(o);
    std::string w;
    EXPECT_FALSE(o.IsValid(&w));
    EXPECT_FALSE(w.empty());
    EXPECT_THROW(BlobEstimator(geometry::StereoRig::Default(), marker::MarkerModel::Default(), o),
                 std::invalid_argument);
  };
  bad([](BlobEstimatorOptions& o) { o.min_area_px = 0; });
  bad([](BlobEstimatorOptions& o) { o.epipolar_band_px = -1.0; });
  bad([](BlobEstimatorOptions& o) { o.bias_iterations = -1; });
  bad([](BlobEstimatorOptions& o) { o.distance_tolerance_m = 0.0; });
  bad([](BlobEstimatorOptions& o) { o.max_reprojection_px = NAN; });
  bad([](BlobEstimatorOptions& o) { o.min_depth_m = 0.0; });
  bad([](BlobEstimatorOptions& o) { o.max_fit_rms_m = -1.0; });
  bad([](BlobEstimatorOptions& o) { o.detection_threshold = 2.0; });
  bad([](BlobEstimatorOptions& o) { o.fitness.inner_points = 0; });
  auto two = marker::MarkerModel::Default();
  two.spheres.pop_back();
  EXPECT_THROW(BlobEstimator(geometry::StereoRig::Default(), two, BlobEstimatorOptions{}),
               std::invalid_argument);
}

TEST(EstimatorSelectTest, ParsesTheTwoNamesOnly) {
  EXPECT_EQ(ParseEstimatorKind("rmga"), EstimatorKind::kRmga);
  EXPECT_EQ(ParseEstimatorKind("blob"), EstimatorKind::kBlob);
  EXPECT_STREQ(EstimatorKindName(EstimatorKind::kBlob), "blob");
  EXPECT_THROW(ParseEstimatorKind("Blob"), std::invalid_argument);
  EXPECT_THROW(ParseEstimatorKind(""), std::invalid_argument);
  EstimatorKind k = EstimatorKind::kBlob;
  EXPECT_FALSE(TryParseEstimatorKind("ga", &k));
  EXPECT_EQ(k, EstimatorKind::kBlob);
}

TEST(EstimatorSelectTest, EitherKindEstimatesThePose) {
  const auto rig = geometry::StereoRig::Default();
  const auto marker = marker::MarkerModel::Default();
  const Isometry3 T = geometry::MakeIsometry(geometry::RotationFromRollPitchYaw(0, 0, 0.05),
                                             Vec3(0.6, 0.02, -0.067));
  const auto im = render::MarkerRenderer(rig, {}).Render(marker, T);
  for (EstimatorKind kind : {EstimatorKind::kRmga, EstimatorKind::kBlob}) {
    AnyEstimator est = AnyEstimator::Make(kind, rig, marker, EstimatorOptions{}, BlobEstimatorOptions{}, 3);
    EXPECT_EQ(est.kind(), kind);
    EXPECT_EQ(est.rmga() != nullptr, kind == EstimatorKind::kRmga);
    EXPECT_EQ(est.blob() != nullptr, kind == EstimatorKind::kBlob);
    EXPECT_EQ(est.detection_threshold(), 0.5);
    FrameEstimate r;
    for (int f = 0; f < 20; ++f) r = est.ProcessFrame(im.image[0], im.image[1], FrameBudget::Generations(60));
    EXPECT_EQ(r.status, FrameStatus::kOk) << EstimatorKindName(kind);
    EXPECT_TRUE(r.detected) << EstimatorKindName(kind);
    EXPECT_LT(testing::PositionError(r.H_T_M, T), 0.003) << EstimatorKindName(kind);
    EXPECT_NEAR(r.fitness, est.fitness().Evaluate(est.codes(), r.H_T_M), 1e-12);
    EXPECT_EQ(est.ProcessFrame(im.image[0], im.image[1], FrameBudget{0, -1.0}).status,
              FrameStatus::kInvalidFrame);
    est.Reset();
  }
}

}  // namespace
}  // namespace stereodock::estimation
