// The one perception-to-decision step (pipeline::DockingStep): its row is the estimate of
// the frame and the command of the state machine, the pose's age is charged or measured as
// configured, the estimate hook acts before the measurement (the simulator's nan_pose
// fault), and bad frames or options never reach thrust. The step inside both loops is
// checked end to end by CameraLoopTest.ReplayOfTheSimulatorsImagesDecidesExactlyAsItDid.
#include "stereodock/pipeline/docking_step.h"

#include <chrono>
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "stereodock/render/marker_renderer.h"
#include "tests/test_util.h"

namespace stereodock::pipeline {
namespace {

using geometry::Isometry3;

// `n` frames of the marker drifting 1 mm per frame (so that no frame repeats the last one),
// 30 frames/s, from a seeded visible pose near the servoing distance.
std::vector<StepFrame> Frames(int n, std::uint64_t seed) {
  const auto rig = geometry::StereoRig::Default();
  const auto marker = marker::MarkerModel::Default();
  std::mt19937_64 rng(seed);
  testing::PoseRanges ranges;
  ranges.x_min_m = 0.55;
  ranges.x_max_m = 0.65;
  ranges.y_abs_m = 0.05;
  ranges.z_abs_m = 0.05;
  const Isometry3 start = testing::RandomVisiblePose(rig, marker, ranges, rng);
  const render::MarkerRenderer renderer(rig, render::RenderOptions{});
  std::vector<StepFrame> frames;
  for (int k = 0; k < n; ++k) {
    Isometry3 H_T_M = start;
    H_T_M.translation().y() += 0.001 * k;
    const render::StereoImages im = renderer.Render(marker, H_T_M);
    StepFrame f;
    f.index = k;
    f.t_s = k / 30.0;
    f.left = im.image[0];
    f.right = im.image[1];
    frames.push_back(f);
  }
  return frames;
}

PipelineOptions Regulation() {
  PipelineOptions o;
  o.docking.dock_enabled = false;
  return o;
}

// Property over every frame: the row carries the frame's estimate and the state machine's
// command unchanged, a pose drives thrust only when fresh, detected and young enough, and the
// thruster voltages are the controller's mixing of v1..v4.
TEST(DockingStepTest, TheRowIsTheFramesEstimateAndTheStateMachinesCommand) {
  const PipelineOptions o = Regulation();
  DockingStep step(geometry::StereoRig::Default(), marker::MarkerModel::Default(), o);
  const control::PController controller(o.controller);
  int used = 0;
  for (const StepFrame& f : Frames(30, 7)) {
    const FrameRow& r = step.Step(f, 1.0 / 30.0);
    const estimation::FrameEstimate& e = step.last_estimate();
    ASSERT_EQ(r.index, f.index);
    ASSERT_EQ(r.t_s, f.t_s);
    ASSERT_EQ(r.frame, estimation::FrameCheck::kFresh) << f.index;
    ASSERT_TRUE(r.estimated) << f.index;
    EXPECT_EQ(r.fitness, e.fitness);
    EXPECT_EQ(r.est_H_T_M.matrix(), e.H_T_M.matrix());
    EXPECT_EQ(r.detected, e.detected);
    EXPECT_EQ(r.generations, e.generations);
    EXPECT_EQ(r.age_s, o.estimator.latency_s) << "fixed generations: the configured latency";
    EXPECT_EQ(r.state, step.state_machine().state());
    if (r.pose_used) {
      EXPECT_TRUE(r.detected);
      EXPECT_LE(r.age_s, o.docking.max_pose_age_s);
      EXPECT_TRUE(std::isfinite(r.error.y_m));
    }
    const control::ThrusterVoltages v = controller.ToThrusters(r.axis_v);
    EXPECT_EQ(r.thruster_v.horizontal_left_v, v.horizontal_left_v);
    EXPECT_EQ(r.thruster_v.lateral_v, v.lateral_v);
    used += r.pose_used;
  }
  EXPECT_GT(used, 10) << "the marker in view must reach servoing";
}

// A hook that corrupts every estimate (the simulator's nan_pose) is applied to fresh frames
// only and before the measurement: the row shows the NaN, and no pose ever drives thrust.
// A dropped frame keeps the source's reason and is never estimated.
TEST(DockingStepTest, TheHookActsBeforeTheMeasurementAndOnlyOnFreshFrames) {
  DockingStep step(geometry::StereoRig::Default(), marker::MarkerModel::Default(), Regulation());
  int calls = 0;
  const DockingStep::EstimateHook nan = [&](estimation::FrameEstimate* e) {
    ++calls;
    e->H_T_M.translation().setConstant(std::nan(""));
    e->fitness = std::nan("");
  };
  int fresh = 0;
  std::vector<StepFrame> frames = Frames(20, 8);
  frames[10].left.release();
  frames[10].problem = "camera 0 delivered nothing";
  for (const StepFrame& f : frames) {
    const FrameRow& r = step.Step(f, 1.0 / 30.0, nan);
    fresh += r.frame == estimation::FrameCheck::kFresh;
    EXPECT_FALSE(r.pose_used) << f.index;
    EXPECT_EQ(r.state, docking::DockingState::kApproach) << "a NaN pose never confirms a detection";
    if (f.index == 10) {
      EXPECT_EQ(r.frame, estimation::FrameCheck::kDropped);
      EXPECT_FALSE(r.estimated);
      EXPECT_EQ(r.problem, "camera 0 delivered nothing");
    } else {
      EXPECT_TRUE(std::isnan(r.fitness));
      EXPECT_TRUE(std::isnan(r.est_H_T_M.translation().x()));
    }
  }
  EXPECT_EQ(calls, fresh);
  EXPECT_EQ(fresh, 19);
}

// With a time budget the age is the estimator's compute time; on the steady clock it is
// now minus the capture time (a capture 10 s ago: stale, never used).
TEST(DockingStepTest, AgesAreChargedComputeTimeOrMeasuredOnTheSteadyClock) {
  PipelineOptions o = Regulation();
  o.estimator.budget = estimation::FrameBudget::Seconds(0.005);
  DockingStep charged(geometry::StereoRig::Default(), marker::MarkerModel::Default(), o);
  DockingStep steady(geometry::StereoRig::Default(), marker::MarkerModel::Default(), Regulation(),
                     AgeClock::kSteady);
  const double now = std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
  for (StepFrame f : Frames(6, 9)) {
    const FrameRow& a = charged.Step(f, 1.0 / 30.0);
    EXPECT_DOUBLE_EQ(1e3 * a.age_s, a.estimator_ms);
    const double captured_s = now - 10.0 + f.t_s;  // 10 s before the first frame's time
    f.t_s = captured_s;
    const FrameRow& b = steady.Step(f, 1.0 / 30.0);
    EXPECT_GE(b.age_s, 10.0 - (captured_s - (now - 10.0)));
    EXPECT_LT(b.age_s, 60.0);
    EXPECT_FALSE(b.pose_used);
  }
}

TEST(DockingStepTest, InvalidOptionsThrowNamingThePart) {
  auto message = [](const PipelineOptions& o) {
    try {
      DockingStep(geometry::StereoRig::Default(), marker::MarkerModel::Default(), o);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no throw");
  };
  PipelineOptions o;
  o.estimator.latency_s = -1.0;
  EXPECT_NE(message(o).find("estimator.latency_ms"), std::string::npos) << message(o);
  o = PipelineOptions{};
  o.estimator.latency_s = 0.2;  // older than docking.max_pose_age_s: no pose would be used
  EXPECT_NE(message(o).find("max_pose_age_s"), std::string::npos) << message(o);
  o = PipelineOptions{};
  o.guard.frozen_after = 0;
  EXPECT_NE(message(o).find("guard"), std::string::npos) << message(o);
  std::string field, why;
  EXPECT_TRUE(PipelineOptions{}.IsValid(&field, &why)) << field << ": " << why;
}

}  // namespace
}  // namespace stereodock::pipeline
