// Short closed-loop runs (a few simulated seconds each, from the servoing pose) that run in
// every build, the sanitizer build included: each goes through the code of ClosedLoop that
// only a whole-docking test skipped under the sanitizers would otherwise reach (camera
// outages, NaN estimates, a dead thruster and the abort, the blob estimator in the loop, the
// damped sway law under a current, a distorted rig). The table of
// what covers what under the sanitizers is in docs/architecture.md ("Tests under the
// sanitizers").
#include <cmath>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "tests/geometry/lens_samples.h"
#include "tests/sim/closed_loop_util.h"

namespace stereodock::sim {
namespace {

using docking::DockingState;
using testing_util::Load;
using testing_util::RunResult;
using testing_util::RunScenario;

bool UsesPose(DockingState s) {
  return s == DockingState::kServoing || s == DockingState::kDocking || s == DockingState::kDocked;
}

// `name` started where scenarios/regulate.yaml starts (0.6 m in front of the marker, so
// the approach ends within a few frames), for `duration_s`.
Scenario FromTheServoingPose(const std::string& name, double duration_s) {
  Scenario s = Load(name);
  s.start_W_T_H = Load("regulate").start_W_T_H;
  s.duration_s = duration_s;
  return s;
}

// The invariant of closed_loop_faults_test.cc, on a short run: every used pose was a fresh
// detection with a finite pose; every other period in a pose-using, safe or aborted state
// is neutral.
void ExpectNoThrustWithoutAFreshPose(const RunResult& r) {
  for (const auto& row : r.rows) {
    if (row.pose_used) {
      EXPECT_EQ(row.frame, estimation::FrameCheck::kFresh) << row.t_s;
      EXPECT_TRUE(row.estimated && row.detected) << row.t_s;
      EXPECT_TRUE(std::isfinite(row.est_H_T_M.translation().norm())) << row.t_s;
    } else if (UsesPose(row.state) || row.state == DockingState::kSafe || row.state == DockingState::kAborted) {
      EXPECT_TRUE(row.axis_v.IsNeutral()) << "t = " << row.t_s << " s, state " << docking::DockingStateName(row.state);
    }
  }
  EXPECT_EQ(r.summary.thrust_on_stale_pose, 0);
}

// Rows with t in [t0, t1).
template <typename Check>
int ForRows(const RunResult& r, double t0, double t1, Check check) {
  int n = 0;
  for (const auto& row : r.rows) {
    if (row.t_s < t0 - 1e-9 || row.t_s >= t1 - 1e-9) continue;
    check(row);
    ++n;
  }
  return n;
}

// Of DisconnectedCameraGoesSafeAndResumes, BlackCameraGoesSafeAndResumes and
// NanEstimatesAreNeverUsed (closed_loop_faults_test.cc): the right camera disconnected, then
// the left one black, then NaN estimates, each for 0.5 s while servoing. Each is recorded in
// the telemetry, never drives thrust, and servoing resumes on fresh poses after it.
TEST(ClosedLoopShortTest, CameraOutagesAndNanEstimatesNeverDriveThrust) {
  Scenario s = FromTheServoingPose("regulate", 4.0);
  s.camera.disconnects = {{{1.0, 0.5}, CameraSel::kRight}};
  s.camera.black = {{{2.0, 0.5}, CameraSel::kLeft}};
  s.nan_pose = {{3.0, 0.5}};
  const RunResult r = RunScenario(s);
  EXPECT_EQ(r.outcome, Outcome::kCompleted);
  ASSERT_TRUE(r.Has("transition", "approach -> servoing"));
  EXPECT_LT(r.When("transition", "approach -> servoing"), 1.0);
  EXPECT_EQ(ForRows(r, 1.0, 1.5, [](const TelemetryRow& row) {
              EXPECT_EQ(row.frame, estimation::FrameCheck::kDropped) << row.t_s;
              EXPECT_NE(row.fault.find("disconnected_right"), std::string::npos) << row.t_s;
              EXPECT_FALSE(row.pose_used) << row.t_s;
            }),
            15);
  EXPECT_EQ(ForRows(r, 2.0, 2.5, [](const TelemetryRow& row) {
              EXPECT_EQ(row.frame, estimation::FrameCheck::kBlack) << row.t_s;
              EXPECT_NE(row.fault.find("black_left"), std::string::npos) << row.t_s;
              EXPECT_FALSE(row.pose_used) << row.t_s;
            }),
            15);
  EXPECT_EQ(ForRows(r, 3.0, 3.5, [](const TelemetryRow& row) {
              EXPECT_NE(row.fault.find("nan_pose"), std::string::npos) << row.t_s;
              EXPECT_FALSE(row.pose_used) << row.t_s;
              EXPECT_TRUE(row.axis_v.IsNeutral()) << row.t_s;
            }),
            15);
  EXPECT_TRUE(r.Has("disturbance", "camera disconnected (right) begins"));
  EXPECT_TRUE(r.Has("disturbance", "camera black (left) begins"));
  EXPECT_TRUE(r.Has("disturbance", "estimator output NaN begins"));
  // Servoing on fresh poses between and after the faults.
  for (const auto& [t0, t1] : {std::pair{1.6, 2.0}, {2.6, 3.0}, {3.6, 4.0}}) {
    int used = 0;
    ForRows(r, t0, t1, [&](const TelemetryRow& row) { used += row.pose_used; });
    EXPECT_GT(used, 8) << "between " << t0 << " and " << t1 << " s";
  }
  ExpectNoThrustWithoutAFreshPose(r);
}

// Of DeadThrusterEndsInAWatchdogAbortWithZeroThrust: the port horizontal thruster dies while
// servoing and the run goes on to docking; with one docking attempt allowed, its suspension
// aborts the run (the whole test waits 45 s for a watchdog instead). From then on every
// period is neutral and the outcome is `aborted`: approach, servoing, docking, aborted in 3.6 s.
TEST(ClosedLoopShortTest, DeadThrusterAndTheAbortAfterItGiveZeroThrustForGood) {
  Scenario s = FromTheServoingPose("dock-front-thruster", 6.0);
  ASSERT_EQ(s.thruster_failures.size(), 1u);
  s.thruster_failures[0].time_s = 0.5;
  s.docking.max_docking_attempts = 1;
  s.stop_after_docked_s = 0.5;
  const RunResult r = RunScenario(s);
  EXPECT_TRUE(r.Has("transition", "approach -> servoing"));
  EXPECT_TRUE(r.Has("transition", "servoing -> docking"));
  const double failed_at = r.When("fault", "horizontal_left stops responding");
  const double aborted_at = r.When("transition", "-> aborted");
  ASSERT_NEAR(failed_at, 0.5, 0.05);
  ASSERT_GT(aborted_at, failed_at);
  EXPECT_EQ(r.outcome, Outcome::kAborted);
  EXPECT_EQ(r.summary.outcome, "aborted");
  EXPECT_NEAR(r.rows.back().t_s, aborted_at + s.stop_after_docked_s, 0.05);
  for (const auto& row : r.rows) {
    if (row.t_s >= failed_at + 0.05) {
      EXPECT_NE(row.fault.find("thruster_failed_horizontal_left"), std::string::npos) << row.t_s;
    }
    if (row.t_s >= aborted_at) {
      EXPECT_EQ(row.state, DockingState::kAborted) << row.t_s;
      EXPECT_TRUE(row.axis_v.IsNeutral()) << row.t_s;
    }
  }
  ExpectNoThrustWithoutAFreshPose(r);
}

// Of TheBlobBaselineEstimatorAlsoDocksFromTheFront: the classical estimator in the loop
// (estimator.kind: blob) detects the marker, and its poses drive servoing; no GA runs.
TEST(ClosedLoopShortTest, TheBlobEstimatorServoesInTheLoop) {
  const Scenario s = FromTheServoingPose("dock-front-blob", 2.0);
  ASSERT_EQ(s.estimator.kind, estimation::EstimatorKind::kBlob);
  const RunResult r = RunScenario(s);
  EXPECT_TRUE(r.Has("transition", "approach -> servoing"));
  int used = 0;
  for (const auto& row : r.rows) {
    EXPECT_EQ(row.generations, 0);
    used += row.pose_used;
  }
  EXPECT_GT(used, 40);  // of 60 periods
  ExpectNoThrustWithoutAFreshPose(r);
}

// Of SwayPdHoldsRegulationWithinTenMillimetres and the current tests: the damped sway law
// (continuous sway voltages, where the paper's on/off law has three levels) regulating
// against a side current.
TEST(ClosedLoopShortTest, TheDampedSwayLawRegulatesAgainstACurrent) {
  Scenario s = FromTheServoingPose("regulate", 3.0);
  s.controller.sway_law = control::SwayLaw::kPd;
  s.disturbances.current.mean_W_m_per_s.y() = 0.03;
  const RunResult r = RunScenario(s);
  EXPECT_EQ(r.outcome, Outcome::kCompleted);
  std::set<double> sway_levels;
  int used = 0;
  for (const auto& row : r.rows) {
    if (!row.pose_used) continue;
    ++used;
    sway_levels.insert(row.axis_v.sway_v);
  }
  EXPECT_GT(used, 60);
  EXPECT_GT(sway_levels.size(), 10u);
  ExpectNoThrustWithoutAFreshPose(r);
}

// Of ReplayApproach.EveryFrameAfterTheFirstSecondIsDetectedWithinAMillimetre (tests/apps,
// which needs the validation set too): the loop through a distorted rig, the scene rendered
// through its lenses and the estimator scoring ideal pinhole views of its codes
// (docs/fitness.md §2a), detects the marker and servoes on its poses.
TEST(ClosedLoopShortTest, ThroughADistortedRigTheLoopServoesOnItsPoses) {
  const Scenario s = FromTheServoingPose("regulate", 1.5);
  ClosedLoop loop(s, testing::DistortedRig(geometry::DistortionModel::kPlumbBob));
  ASSERT_TRUE(loop.estimator_rig().camera(geometry::Side::kLeft).has_distortion());
  int used = 0, periods = 0;
  while (!loop.Finished()) {
    const TelemetryRow& row = loop.Step();
    ++periods;
    used += row.pose_used;
    if (row.pose_used) {
      EXPECT_LT((row.est_H_T_M.translation() - row.true_H_T_M.translation()).norm(), 0.005) << row.t_s;
    }
  }
  EXPECT_EQ(periods, 45);
  EXPECT_GT(used, 35);
}

}  // namespace
}  // namespace stereodock::sim
