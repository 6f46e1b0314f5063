// The estimator end to end on rendered stereo pairs with known truth (the estimator never
// sees it): accuracy over 100 seeded random poses with and without refinement, agreement
// with the full search (paper Fig. 31), tracking a moving marker, 4-DoF and 6-DoF search,
// invalid frames, determinism.
#include "stereodock/estimation/pose_estimator.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "stereodock/optim/full_search.h"
#include "stereodock/render/marker_renderer.h"
#include "tests/geometry/lens_samples.h"
#include "tests/test_util.h"

namespace stereodock::estimation {
namespace {

using geometry::Isometry3;
using geometry::Vec3;

constexpr int kFrames = 30;          // one second of video of a still scene
constexpr int kGenerations = 100;    // fixed per frame for reproducibility (< real time)

struct Errors {
  std::vector<double> pos_mm, rot_deg;
};

// Runs `n` random poses, each as `frames` still frames, in parallel over poses; `ideal_view`
// counts the frames scored on ideal views (docs/fitness.md §2a).
Errors RunRandomPoses(int n, bool refine, SearchDof dof, std::uint64_t seed,
                      const geometry::StereoRig& rig = geometry::StereoRig::Default(), int frames = kFrames,
                      int* ideal_view = nullptr) {
  const auto marker = marker::MarkerModel::Default();
  std::mt19937_64 rng(seed);
  testing::PoseRanges ranges;
  if (dof == SearchDof::kFour) ranges.roll_abs_deg = ranges.pitch_abs_deg = 0.0;
  std::vector<Isometry3> truth;
  for (int k = 0; k < n; ++k) truth.push_back(testing::RandomVisiblePose(rig, marker, ranges, rng));
  Errors e;
  e.pos_mm.resize(n);
  e.rot_deg.resize(n);
  const render::MarkerRenderer renderer(rig, render::RenderOptions{});
#pragma omp parallel for schedule(dynamic)
  for (int k = 0; k < n; ++k) {
    const auto im = renderer.Render(marker, truth[k]);
    EstimatorOptions o;
    o.refine_enabled = refine;
    o.space.dof = dof;
    PoseEstimator est(rig, marker, o, seed * 1000 + k);
    FrameEstimate r;
    int ideal = 0;
    for (int f = 0; f < frames; ++f) {
      r = est.ProcessFrame(im.image[0], im.image[1], FrameBudget::Generations(kGenerations));
      ideal += r.ideal_view;
    }
    if (ideal_view) {
#pragma omp atomic
      *ideal_view += ideal;
    }
    e.pos_mm[k] = 1000.0 * testing::PositionError(r.H_T_M, truth[k]);
    e.rot_deg[k] = testing::RotationError(r.H_T_M, truth[k]) * 180.0 / M_PI;
  }
  return e;
}

void Print(const char* label, const Errors& e) {
  using testing::Quantile;
  std::printf("%-28s position mm: median %.2f p95 %.2f max %.2f | rotation deg: median %.2f p95 %.2f\n",
              label, Quantile(e.pos_mm, 0.5), Quantile(e.pos_mm, 0.95), Quantile(e.pos_mm, 1.0),
              Quantile(e.rot_deg, 0.5), Quantile(e.rot_deg, 0.95));
}

TEST(PoseEstimatorTest, AccuracyOverHundredRandomPoses) {
  const int n = testing::Scaled(100, 20);
  const Errors refined = RunRandomPoses(n, true, SearchDof::kSix, 1);
  const Errors ga = RunRandomPoses(n, false, SearchDof::kSix, 1);
  Print("RM-GA + refinement (6-DoF)", refined);
  Print("RM-GA alone (6-DoF)", ga);
  EXPECT_LE(testing::Quantile(refined.pos_mm, 0.5), 1.0);
  EXPECT_LE(testing::Quantile(refined.pos_mm, 0.95), 2.0);
  EXPECT_LE(testing::Quantile(refined.rot_deg, 0.5), 0.75);
  // The paper's method alone is reported, not held to the refined bars; it must still
  // find the marker (the spec's prototype: ~7 mm median).
  EXPECT_LE(testing::Quantile(ga.pos_mm, 0.5), 20.0);
}

// Distorted rigs (tests/geometry/lens_samples.h: radial-tangential 5 with k1 -0.15, rational 8,
// fisheye with 65° in the corners), frames rendered through their lenses: the GA scores on the
// ideal views (every frame says so, and the fitness it scores with is a pinhole's, so no
// candidate goes through the per-point lens model) and the estimate is as accurate as on the
// pinhole rig (AccuracyOverHundredRandomPoses: the same bars). 12 poses, 10 frames of 100 generations.
TEST(PoseEstimatorTest, DistortedRigsAreAsAccurateAsThePinholeRig) {
  const int n = testing::Scaled(12, 3);
  for (const auto model : {geometry::DistortionModel::kPlumbBob, geometry::DistortionModel::kRational,
                           geometry::DistortionModel::kFisheye}) {
    const geometry::StereoRig rig = testing::DistortedRig(model);
    {
      const PoseEstimator est(rig, marker::MarkerModel::Default(), EstimatorOptions{}, 1);
      for (const geometry::Side s : geometry::kSides) EXPECT_FALSE(est.fitness().rig().camera(s).has_distortion());
    }
    int ideal = 0;
    const Errors e = RunRandomPoses(n, true, SearchDof::kSix, 7, rig, 10, &ideal);
    EXPECT_EQ(ideal, n * 10) << geometry::DistortionModelName(model);
    Print((std::string("distorted: ") + geometry::DistortionModelName(model)).c_str(), e);
    EXPECT_LE(testing::Quantile(e.pos_mm, 0.5), 1.0) << geometry::DistortionModelName(model);
    EXPECT_LE(testing::Quantile(e.pos_mm, 0.95), 2.0) << geometry::DistortionModelName(model);
    EXPECT_LE(testing::Quantile(e.rot_deg, 0.5), 0.75) << geometry::DistortionModelName(model);
  }
  int ideal = 0;
  const Errors pinhole = RunRandomPoses(n, true, SearchDof::kSix, 7, geometry::StereoRig::Default(), 10, &ideal);
  EXPECT_EQ(ideal, 0);  // an undistorted rig's codes are scored as they are
  Print("pinhole, the same runs", pinhole);
}

TEST(PoseEstimatorTest, FourDofSearchIsAccurateOnLevelPoses) {
  const Errors refined = RunRandomPoses(testing::Scaled(30, 10), true, SearchDof::kFour, 2);
  Print("RM-GA + refinement (4-DoF)", refined);
  EXPECT_LE(testing::Quantile(refined.pos_mm, 0.5), 1.0);
  EXPECT_LE(testing::Quantile(refined.pos_mm, 0.95), 2.0);
}

TEST(PoseEstimatorTest, AgreesWithFullSearch) {
  // Paper Fig. 31: the RM-GA's best against the full search's best on the same images.
  const auto rig = geometry::StereoRig::Default();
  const auto marker = marker::MarkerModel::Default();
  const render::MarkerRenderer renderer(rig, render::RenderOptions{});
  std::mt19937_64 rng(3);
  testing::PoseRanges ranges;
  ranges.roll_abs_deg = ranges.pitch_abs_deg = 0.0;
  double worst_yz_mm = 0.0, worst_refined_mm = 0.0;
  for (int k = 0; k < testing::Scaled(5, 2); ++k) {
    const Isometry3 T = testing::RandomVisiblePose(rig, marker, ranges, rng);
    const auto im = renderer.Render(marker, T);
    EstimatorOptions o;
    o.space.dof = SearchDof::kFour;
    o.threads = 2;
    PoseEstimator est(rig, marker, o, 50 + k);
    FrameEstimate r;
    for (int f = 0; f < kFrames; ++f)
      r = est.ProcessFrame(im.image[0], im.image[1], FrameBudget::Generations(kGenerations));
    optim::FullSearchOptions fs;
    fs.counts = {41, 41, 21, 11};  // 20 mm and 0.03 steps, then finer grids around the best
    fs.refine_levels = 4;
    fs.refine_span_cells = 2.0;
    const auto full = optim::FullSearch(o.space.Box(), fs, [&](const double* p, int n, double* f) {
      est.EvaluateCandidates(p, n, f);
    });
    const Isometry3 F = o.space.ToPose(full.best.data());
    const Vec3 d_ga = 1000.0 * (r.ga_H_T_M.translation() - F.translation());
    const double d_refined = 1000.0 * (r.H_T_M.translation() - F.translation()).norm();
    std::printf("pose %d: full search F=%.3f, GA F=%.3f; GA-full (x,y,z) mm = (%.1f, %.1f, %.1f); "
                "refined-full %.1f mm; full-truth %.1f mm\n",
                k, full.best_fitness, r.ga_fitness, d_ga.x(), d_ga.y(), d_ga.z(), d_refined,
                1000.0 * testing::PositionError(F, T));
    EXPECT_GE(r.ga_fitness, full.best_fitness - 0.05);
    worst_yz_mm = std::max(worst_yz_mm, std::hypot(d_ga.y(), d_ga.z()));
    worst_refined_mm = std::max(worst_refined_mm, d_refined);
  }
  EXPECT_LE(worst_yz_mm, 5.0);
  EXPECT_LE(worst_refined_mm, 5.0);
}

TEST(PoseEstimatorTest, TracksAMovingMarker) {
  // 30 mm/s in x, y and z and 5°/s in yaw, 30 fps, 4 s; error < 10 mm after the first second.
  const auto rig = geometry::StereoRig::Default();
  const auto marker = marker::MarkerModel::Default();
  const render::MarkerRenderer renderer(rig, render::RenderOptions{});
  for (bool refine : {true, false}) {
    EstimatorOptions o;
    o.refine_enabled = refine;
    PoseEstimator est(rig, marker, o, 4);
    double worst_mm = 0.0;
    const int frames = 30 + testing::Scaled(90, 30);
    for (int f = 0; f < frames; ++f) {
      const double t = f / 30.0;
      const Isometry3 T = geometry::MakeIsometry(
          geometry::RotationFromRollPitchYaw(0.02, -0.03, (-10.0 + 5.0 * t) * M_PI / 180),
          Vec3(0.5 + 0.03 * t, -0.06 + 0.03 * t, -0.06 + 0.03 * t));
      const auto im = renderer.Render(marker, T);
      const FrameEstimate r = est.ProcessFrame(im.image[0], im.image[1], FrameBudget::Generations(kGenerations));
      ASSERT_EQ(r.status, FrameStatus::kOk);
      if (t >= 1.0) {
        EXPECT_TRUE(r.detected) << "frame " << f;
        worst_mm = std::max(worst_mm, 1000.0 * testing::PositionError(r.H_T_M, T));
      }
    }
    std::printf("tracking (%s): worst position error after 1 s: %.2f mm\n",
                refine ? "refined" : "GA alone", worst_mm);
    if (refine) {
      EXPECT_LT(worst_mm, 10.0);
    }
  }
}

TEST(PoseEstimatorTest, ExtrapolatePoseIsExactForAConstantTwistOverRandomMotions) {
  // A marker pose P(t) = D^t · P0 seen at two times is predicted exactly at a third, for
  // unequal intervals too.
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 500; ++k) {
    const Vec3 axis = Vec3(u(rng), u(rng), u(rng)).normalized();
    const Isometry3 D = geometry::MakeIsometry(Eigen::AngleAxisd(0.5 * u(rng), axis).toRotationMatrix(),
                                               Vec3(0.2 * u(rng), 0.2 * u(rng), 0.2 * u(rng)));  // per second
    const Isometry3 P0 = geometry::MakeIsometry(geometry::RotationFromRollPitchYaw(u(rng), u(rng), u(rng)),
                                                Vec3(0.6 + 0.2 * u(rng), 0.1 * u(rng), 0.1 * u(rng)));
    auto P = [&](double t) { return geometry::PowerOfMotion(D, t) * P0; };
    const double ta = 0.1 * u(rng), tb = ta + 0.02 + 0.05 * (1 + u(rng)), t = tb + 0.1 * (1 + u(rng));
    const Isometry3 got = ExtrapolatePose(P(ta), ta, P(tb), tb, t);
    EXPECT_LT((got.matrix() - P(t).matrix()).norm(), 1e-9);
  }
}

// Frames of a vehicle turning by 20° at `rate_deg_s` about its centre 0.2 m behind the
// cameras (1 s still before), the marker 0.6 m ahead passing from one side of the view to the
// other (y_H +0.14 to −0.14 m, its yaw in H +10° to −10°): the image motion of a yaw push.
// Returns the frames of the turn without a detection and the worst position error of the
// others.
std::pair<int, double> RunYawTurn(bool predict, double rate_deg_s, bool give_times, std::uint64_t seed = 12) {
  const auto rig = geometry::StereoRig::Default();
  const auto marker = marker::MarkerModel::Default();
  const render::MarkerRenderer renderer(rig, render::RenderOptions{});
  EstimatorOptions o;
  o.prediction.enabled = predict;
  PoseEstimator est(rig, marker, o, seed);
  const Vec3 c(-0.2, 0.0, 0.0);
  auto turn = [&](double psi) {  // the marker turns by -psi about c in H
    Isometry3 T = Isometry3::Identity();
    T.linear() = geometry::RotationFromRollPitchYaw(0, 0, -psi);
    T.translation() = c - T.linear() * c;
    return T;
  };
  // Smooth like a push: ψ = total (1 − cos πτ) / 2 over the duration, the rate peaking at rate_deg_s.
  const double total = 20.0 * M_PI / 180, duration = 20.0 * M_PI / (2.0 * rate_deg_s);
  const Isometry3 P0 = turn(-total / 2) * geometry::MakeIsometry(geometry::Mat3::Identity(), Vec3(0.6, 0.0, -0.06));
  int missed = 0;
  double worst_mm = 0.0;
  for (int f = 0; f < 30 + static_cast<int>(std::ceil(30 * duration)); ++f) {
    const double t = f / 30.0;
    const Isometry3 T = turn(total * (1.0 - std::cos(M_PI * std::clamp((t - 1.0) / duration, 0.0, 1.0))) / 2.0) * P0;
    const auto im = renderer.Render(marker, T);
    const FrameEstimate r = give_times ? est.ProcessFrame(im.image[0], im.image[1], FrameBudget::Generations(9), 5.0 + t)
                                       : est.ProcessFrame(im.image[0], im.image[1], FrameBudget::Generations(9));
    if (t < 1.0) continue;
    if (!r.detected) ++missed;
    else worst_mm = std::max(worst_mm, 1000.0 * testing::PositionError(r.H_T_M, T));
  }
  return {missed, worst_mm};
}

TEST(PoseEstimatorTest, MotionPredictionKeepsAFastTurnTracked) {
  // A turn peaking at 30°/s (twice the paper's yaw push) moves the marker up to ~14 mm
  // (~12 px) per frame. With the prediction every frame of it is detected, with frame times
  // or without; the carried population alone falls behind and loses it for frames on end.
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    const auto [missed_off, worst_off] = RunYawTurn(false, 30.0, true, seed);
    const auto [missed_on, worst_on] = RunYawTurn(true, 30.0, true, seed);
    std::printf("turn peaking at 30 deg/s, seed %d: %d frames missed without prediction, %d with (worst %.1f mm)\n",
                static_cast<int>(seed), missed_off, missed_on, worst_on);
    EXPECT_EQ(missed_on, 0) << "seed " << seed;
    EXPECT_LT(worst_on, 5.0) << "seed " << seed;
    EXPECT_GE(missed_off, 3) << "seed " << seed;
  }
  EXPECT_EQ(RunYawTurn(true, 30.0, false, 1).first, 0) << "without frame times";
}

TEST(PoseEstimatorTest, PredictsOnlyAfterTwoRecentDetections) {
  const auto rig = geometry::StereoRig::Default();
  const auto marker = marker::MarkerModel::Default();
  const auto im = render::MarkerRenderer(rig, {}).Render(
      marker, geometry::MakeIsometry(geometry::Mat3::Identity(), Vec3(0.6, 0.0, -0.06)));
  PoseEstimator est(rig, marker, EstimatorOptions{}, 13);
  auto frame = [&](double t) { return est.ProcessFrame(im.image[0], im.image[1], FrameBudget::Generations(30), t); };
  // Acquire with frames 1 s apart: detections too far apart to predict from.
  for (int k = 0; k < 10; ++k) EXPECT_FALSE(frame(k).predicted) << k;
  ASSERT_TRUE(frame(10.0).detected);
  EXPECT_FALSE(frame(10.033).predicted);  // the detection before is 1 s older
  EXPECT_TRUE(frame(10.067).predicted);
  EXPECT_TRUE(frame(10.1).predicted);
  EXPECT_FALSE(frame(10.5).predicted);    // 0.4 s after the last detection: too old (max_gap_s 0.1)
  EXPECT_FALSE(frame(10.533).predicted);  // the detection before is too old
  EXPECT_TRUE(frame(10.567).predicted);
  est.Reset();  // forgets the motion (and the population)
  int f = 0;
  while (!frame(11.0 + f / 30.0).detected && f < 30) ++f;
  ASSERT_LT(f, 30) << "not found again after Reset";
  EXPECT_FALSE(frame(11.0 + (f + 1) / 30.0).predicted) << "predicted from one detection";
  EXPECT_TRUE(frame(11.0 + (f + 2) / 30.0).predicted);
  EstimatorOptions off;
  off.prediction.enabled = false;
  PoseEstimator est_off(rig, marker, off, 13);
  for (int k = 0; k < 4; ++k)
    EXPECT_FALSE(est_off.ProcessFrame(im.image[0], im.image[1], FrameBudget::Generations(30), k / 30.0).predicted);
  off.prediction.max_gap_s = 0.0;
  std::string why;
  EXPECT_FALSE(off.IsValid(&why));
  EXPECT_NE(why.find("prediction.max_gap_s"), std::string::npos) << why;
}

TEST(PoseEstimatorTest, InvalidFramesReturnAStatusAndNoPose) {
  const auto rig = geometry::StereoRig::Default();
  PoseEstimator est(rig, marker::MarkerModel::Default(), EstimatorOptions{}, 5);
  const cv::Mat good(480, 640, CV_8UC3, cv::Scalar(110, 95, 40));
  const cv::Mat small(240, 320, CV_8UC3, cv::Scalar(110, 95, 40));
  const cv::Mat grey(480, 640, CV_8UC1, cv::Scalar(0));
  for (const auto& [l, r] : std::vector<std::pair<cv::Mat, cv::Mat>>{
           {cv::Mat(), good}, {good, small}, {grey, good}}) {
    const FrameEstimate e = est.ProcessFrame(l, r, FrameBudget::Generations(2));
    EXPECT_EQ(e.status, FrameStatus::kInvalidFrame);
    EXPECT_FALSE(e.detected);
    EXPECT_FALSE(e.message.empty());
    EXPECT_EQ(e.weakest_sphere_cover, 0.0);  // nothing seen: the approach hold cannot steer on it
  }
  EXPECT_EQ(est.ProcessFrame(good, good, FrameBudget{0, -1.0}).status, FrameStatus::kInvalidFrame);
}

TEST(PoseEstimatorTest, WaterWithoutMarkerIsNotDetected) {
  const auto rig = geometry::StereoRig::Default();
  const auto marker = marker::MarkerModel::Default();
  const auto im = render::MarkerRenderer(rig, {}).Render(
      marker, geometry::MakeIsometry(geometry::Mat3::Identity(), Vec3(-1, 0, 0)));
  PoseEstimator est(rig, marker, EstimatorOptions{}, 6);
  FrameEstimate r;
  for (int f = 0; f < 10; ++f) r = est.ProcessFrame(im.image[0], im.image[1], FrameBudget::Generations(50));
  EXPECT_EQ(r.status, FrameStatus::kOk);
  EXPECT_FALSE(r.detected);
  EXPECT_LT(r.fitness, 0.5);
  EXPECT_EQ(r.weakest_sphere_cover, 0.0);
}

TEST(PoseEstimatorTest, MarkerBeyondTheSearchRangeIsNotDetected) {
  // At x = 1.1 m the marker is outside the box (x <= 1.0 m): the GA's best is pinned to the
  // box's edge and must not be reported as a measurement.
  const auto rig = geometry::StereoRig::Default();
  const auto marker = marker::MarkerModel::Default();
  const auto im = render::MarkerRenderer(rig, {}).Render(
      marker, geometry::MakeIsometry(geometry::Mat3::Identity(), Vec3(1.1, 0.0, -0.05)));
  PoseEstimator est(rig, marker, EstimatorOptions{}, 9);
  FrameEstimate r;
  for (int f = 0; f < 30; ++f) r = est.ProcessFrame(im.image[0], im.image[1], FrameBudget::Generations(50));
  EXPECT_TRUE(r.on_boundary);
  EXPECT_FALSE(r.detected);
  EXPECT_GT(r.H_T_M.translation().x(), 0.98);
  // Through the clamped pose every sphere is still partly on its colour in both cameras
  // (the approach hold's second test, docs/control.md).
  EXPECT_GE(r.weakest_sphere_cover, 0.03);
  std::printf("marker beyond the search box: F %.3f, weakest sphere cover %.3f\n", r.fitness, r.weakest_sphere_cover);
}

TEST(PoseEstimatorTest, SameSeedSameEstimateAnyThreadCount) {
  const auto rig = geometry::StereoRig::Default();
  const auto marker = marker::MarkerModel::Default();
  const Isometry3 T = geometry::MakeIsometry(geometry::RotationFromRollPitchYaw(0, 0, 0.05), Vec3(0.6, 0.05, -0.067));
  const auto im = render::MarkerRenderer(rig, {}).Render(marker, T);
  auto run = [&](int threads) {
    EstimatorOptions o;
    o.threads = threads;
    PoseEstimator est(rig, marker, o, 7);
    FrameEstimate r;
    for (int f = 0; f < 5; ++f) r = est.ProcessFrame(im.image[0], im.image[1], FrameBudget::Generations(30));
    return r;
  };
  const FrameEstimate a = run(1), b = run(1), c = run(2);
  EXPECT_EQ(a.H_T_M.matrix(), b.H_T_M.matrix());
  EXPECT_EQ(a.H_T_M.matrix(), c.H_T_M.matrix());
  EXPECT_EQ(a.generations, 30);
}

// A time budget on a fake clock that moves a fixed step at every reading (time passes only
// between the estimator's steps, one step each; a generation of the GA is one step, as its
// clock is read once per generation): the frame's GA stops at the last generation boundary
// before the budget, less the refinement's reserve, would be passed, and the estimator's
// reading after the GA is one step later. Exact on any machine: no timed test.
TEST(PoseEstimatorTest, TimeBudgetStopsTheGa) {
  const auto rig = geometry::StereoRig::Default();
  const auto marker = marker::MarkerModel::Default();
  const Isometry3 T = geometry::MakeIsometry(geometry::Mat3::Identity(), Vec3(0.6, 0.0, -0.067));
  const auto im = render::MarkerRenderer(rig, {}).Render(marker, T);
  // 100.5 steps: half a step off the readings, so that no generation ends on the deadline.
  constexpr double kStep_s = 1e-4, kBudget_s = 0.01005, kTol_s = 1e-9;
  std::chrono::steady_clock::time_point now{};
  const optim::TimeSource clock = [&now] {
    const auto t = now;
    now += std::chrono::microseconds(100);
    return t;
  };
  PoseEstimator est(rig, marker, EstimatorOptions{}, 8, clock);
  const FrameEstimate a = est.ProcessFrame(im.image[0], im.image[1], FrameBudget::Seconds(kBudget_s));
  EXPECT_EQ(a.status, FrameStatus::kOk);
  // First frame, no reserve yet: masks + GA end within one step past the budget.
  EXPECT_GT(a.mask_s + a.ga_s, kBudget_s + kTol_s);
  EXPECT_LE(a.mask_s + a.ga_s, kBudget_s + kStep_s + kTol_s);
  EXPECT_GT(a.generations, 90);  // of the budget's 100 steps, the masks and the rescoring take a few
  EXPECT_EQ(a.evaluations, 60 + 59L * a.generations);
  ASSERT_GT(a.refine_s, 0.0) << "the refinement did not run: no reserve to check";
  // Second frame: the refinement's duration on the first is held back from the GA's time.
  const FrameEstimate b = est.ProcessFrame(im.image[0], im.image[1], FrameBudget::Seconds(kBudget_s));
  const double reserve_s = a.refine_s;
  EXPECT_GT(b.mask_s + b.ga_s, kBudget_s - reserve_s + kTol_s);
  EXPECT_LE(b.mask_s + b.ga_s, kBudget_s - reserve_s + kStep_s + kTol_s);
  EXPECT_EQ(b.generations, a.generations - std::lround(reserve_s / kStep_s));
  EXPECT_EQ(b.evaluations, 60 + 59L * b.generations);
  // A fixed generation count ignores the clock.
  EXPECT_EQ(est.ProcessFrame(im.image[0], im.image[1], FrameBudget::Generations(7)).generations, 7);
}

}  // namespace
}  // namespace stereodock::estimation
