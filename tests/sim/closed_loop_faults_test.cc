// Closed-loop fault handling (issue 4): for each fault a scenario in scenarios/ is run
// headless and the safe behaviour asserted — what the system detects, how fast, what the
// vehicle does, that no thrust ever comes from a stale or invalid pose, and that the
// telemetry records the fault.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "tests/sim/closed_loop_util.h"
#include "tests/test_util.h"

namespace stereodock::sim {
namespace {

using docking::DockingState;
using testing_util::Load;
using testing_util::RunResult;
using testing_util::RunScenario;

bool UsesPose(DockingState s) {
  return s == DockingState::kServoing || s == DockingState::kDocking || s == DockingState::kDocked;
}

// The invariant of every run: a period whose voltages did not come from this period's
// fresh pose thrusts only with the fixed open-loop levels of approach, back-off and search;
// in the pose-using, safe and aborted states it is neutral. Every used pose was fresh, and a
// detection, except the approach hold's (`hold_fitness` >= 0: the run has it on), which
// needs F >= hold_fitness only.
void ExpectNoThrustWithoutAFreshPose(const RunResult& r, double hold_fitness = -1.0) {
  int checked = 0;
  for (const auto& row : r.rows) {
    if (row.pose_used) {
      EXPECT_EQ(row.frame, estimation::FrameCheck::kFresh) << row.t_s;
      if (row.state == DockingState::kApproach && hold_fitness >= 0.0) {
        EXPECT_TRUE(row.estimated && row.fitness >= hold_fitness) << row.t_s;
      } else {
        EXPECT_TRUE(row.estimated && row.detected) << row.t_s;
      }
      EXPECT_TRUE(std::isfinite(row.est_H_T_M.translation().norm())) << row.t_s;
      continue;
    }
    if (UsesPose(row.state) || row.state == DockingState::kSafe || row.state == DockingState::kAborted) {
      ++checked;
      EXPECT_TRUE(row.axis_v.IsNeutral()) << "t = " << row.t_s << " s, state " << docking::DockingStateName(row.state);
    }
  }
  EXPECT_EQ(r.summary.thrust_on_stale_pose, 0);
  EXPECT_GT(checked, 0);
}

int Count(const RunResult& r, double t0, double t1, const std::string& fault) {
  int n = 0;
  for (const auto& row : r.rows)
    if (row.t_s >= t0 && row.t_s < t1 && row.fault.find(fault) != std::string::npos) ++n;
  return n;
}

TEST(ClosedLoopFaultTest, HalfTheFramesDroppedStillDocks) {
  if (testing::Sanitized()) GTEST_SKIP() << "a full docking: Release only";
  const RunResult r = RunScenario(Load("dock-front-drops-50"));
  int dropped = 0;
  for (const auto& row : r.rows) dropped += row.frame == estimation::FrameCheck::kDropped;
  const double fraction = static_cast<double>(dropped) / r.rows.size();
  EXPECT_NEAR(fraction, 0.5, 0.05);
  EXPECT_EQ(Count(r, 0, 1e9, "frame_dropped"), dropped);  // recorded in the telemetry
  ExpectNoThrustWithoutAFreshPose(r);
  EXPECT_EQ(r.outcome, Outcome::kDocked);
}

// One camera gone (empty image, or black) for 3 s while docking: no pose without both
// images, the vehicle coasts, goes safe after lost_timeout_s, and resumes and docks.
void ExpectOneCameraOutageHandled(const std::string& scenario, estimation::FrameCheck check,
                                  const std::string& fault) {
  const Scenario s = Load(scenario);
  const RunResult r = RunScenario(s);
  const double t0 = 8.0, t1 = 11.0;
  for (const auto& row : r.rows) {
    if (row.t_s < t0 || row.t_s >= t1) continue;
    EXPECT_EQ(row.frame, check) << row.t_s;
    EXPECT_NE(row.fault.find(fault), std::string::npos) << row.t_s;
    EXPECT_FALSE(row.pose_used) << row.t_s;
  }
  const double safe_at = r.When("transition", "-> safe");
  ASSERT_GT(safe_at, 0.0);
  EXPECT_NEAR(safe_at, t0 + s.docking.lost_timeout_s, 0.1);  // detected within a period
  EXPECT_TRUE(r.Has("disturbance", "begins"));
  ExpectNoThrustWithoutAFreshPose(r);
  EXPECT_EQ(r.outcome, Outcome::kDocked);
}

TEST(ClosedLoopFaultTest, DisconnectedCameraGoesSafeAndResumes) {
  if (testing::Sanitized()) GTEST_SKIP() << "a full docking: Release only";
  ExpectOneCameraOutageHandled("dock-front-disconnect", estimation::FrameCheck::kDropped, "disconnected_right");
}

TEST(ClosedLoopFaultTest, BlackCameraGoesSafeAndResumes) {
  if (testing::Sanitized()) GTEST_SKIP() << "a full docking: Release only";
  ExpectOneCameraOutageHandled("dock-front-black", estimation::FrameCheck::kBlack, "black_left");
}

TEST(ClosedLoopFaultTest, NanEstimatesAreNeverUsed) {
  if (testing::Sanitized()) GTEST_SKIP() << "a full docking: Release only";
  const RunResult r = RunScenario(Load("dock-front-nan"));
  int nan_rows = 0;
  for (const auto& row : r.rows) {
    if (row.fault.find("nan_pose") == std::string::npos) continue;
    ++nan_rows;
    EXPECT_FALSE(row.pose_used) << row.t_s;
    EXPECT_TRUE(row.axis_v.IsNeutral()) << row.t_s;
    EXPECT_GE(row.t_s, 8.0);
    EXPECT_LT(row.t_s, 10.0);
  }
  EXPECT_EQ(nan_rows, 60);  // 2 s of frames, each recorded
  EXPECT_NEAR(r.When("transition", "-> safe"), 9.0, 0.1);
  ExpectNoThrustWithoutAFreshPose(r);
  EXPECT_EQ(r.outcome, Outcome::kDocked);
}

TEST(ClosedLoopFaultTest, MarkerTurnedOutOfViewIsFoundBySearchingTowardsIt) {
  if (testing::Sanitized()) GTEST_SKIP() << "a full docking: Release only";
  const RunResult r = RunScenario(Load("dock-front-fov"));
  const double safe_at = r.When("transition", "-> safe");
  const double search_at = r.When("transition", "-> search");
  const double found_at = r.When("transition", "search -> servoing");
  ASSERT_GT(safe_at, 7.0);
  ASSERT_GT(search_at, safe_at);
  ASSERT_GT(found_at, search_at);
  // While the marker was out of view no pose was used; the search turned the vehicle back:
  // its true yaw error shrank from the push's 60 degrees.
  double yaw_at_search = 0.0, yaw_at_found = 0.0;
  for (const auto& row : r.rows) {
    if (std::abs(row.t_s - search_at) < 1e-6) yaw_at_search = std::abs(row.true_error.yaw_rad);
    if (std::abs(row.t_s - found_at) < 1e-6) yaw_at_found = std::abs(row.true_error.yaw_rad);
    if (row.t_s > safe_at && row.t_s < found_at) {
      EXPECT_FALSE(row.pose_used) << row.t_s;
    }
  }
  EXPECT_GT(yaw_at_search, 0.6);  // rad: far out of the ±17 deg the estimator searches
  EXPECT_LT(yaw_at_found, yaw_at_search - 0.3);
  ExpectNoThrustWithoutAFreshPose(r);
  EXPECT_EQ(r.outcome, Outcome::kDocked);
}

// A side current of 0.04 m/s carries the vehicle out of the marker's view in servoing with
// the paper's approach and sway law (seed 1, as stress/current-0.03 with 0.04 m/s): the
// marker faced the cameras when last seen, so the search sways towards it (heading kept),
// finds it and goes on to docking. The yaw search finds it too (since the refinement turns a
// pose by a sphere's visible outline, docs/occlusion.md), but seen from ~0.3 m to the side
// it is turned near the estimator's ±17° edge: lost again within 2 s, the next search finds
// nothing and the vehicle backs off. (Before that refinement the yaw search did not find it
// at all.) 28 s of each.
TEST(ClosedLoopFaultTest, MarkerCarriedOutOfViewByACurrentIsFoundBySwayingTowardsIt) {
  if (testing::Sanitized()) GTEST_SKIP() << "two 28 s closed-loop runs: Release only";
  Scenario s = Load("stress/current-0.03");
  s.disturbances.current.mean_W_m_per_s.y() = 0.04;
  s.duration_s = 28.0;
  const RunResult r = RunScenario(s);
  const double search_at = r.When("transition", "swaying towards it");
  const double found_at = r.When("transition", "search -> servoing");
  ASSERT_GT(search_at, 5.0);
  ASSERT_GT(found_at, search_at);
  EXPECT_GT(r.When("transition", "servoing -> docking"), found_at);
  int swaying = 0;
  for (const auto& row : r.rows) {
    if (row.t_s > found_at) {
      EXPECT_NE(row.state, DockingState::kSafe) << row.t_s;  // kept once found
    }
    if (row.state != DockingState::kSearch) continue;
    EXPECT_FALSE(row.pose_used) << row.t_s;
    EXPECT_DOUBLE_EQ(row.axis_v.yaw_v, 2.5) << row.t_s;  // heading kept
    swaying += row.axis_v.sway_v != 2.5;
  }
  EXPECT_GT(swaying, 30);
  ExpectNoThrustWithoutAFreshPose(r);

  s.docking.search_sway_offset_v = 0.0;  // the search yaws, as before
  const RunResult yawed = RunScenario(s);
  EXPECT_TRUE(yawed.Has("transition", "searching towards"));
  EXPECT_TRUE(yawed.Has("transition", "search -> back_off"));
  EXPECT_FALSE(yawed.Has("transition", "-> docking"));
  ExpectNoThrustWithoutAFreshPose(yawed);
}

// A yaw push of 40° in 1 s (2.7 times the paper's rate) while regulating, the estimator
// without its motion prediction: its tracking falls behind the image motion and the marker is
// lost at a bearing of ~2°, mid-view. Lost while the vehicle turned, it is searched by yawing
// back and found within 2 s of the search; with the turn not searched (search_turning_deg_s:
// 0) it goes to back-off and is not seen again. With the prediction (the default) the marker
// is followed until it leaves the estimator's yaw range near the edge of the view (-24°), and
// the bearing alone finds it again. 14 s of each. (Before the renderer shaded every pixel of
// the small objects, docs/rendering.md, a 30° push did this; in the new images the 30° push
// is followed to -18° without the prediction, and the bearing rule finds it.)
TEST(ClosedLoopFaultTest, MarkerLostMidViewByAYawPushIsFoundByYawingBack) {
  if (testing::Sanitized()) GTEST_SKIP() << "three 14 s closed-loop runs: Release only";
  Scenario s = Load("regulate-push-yaw");
  s.disturbances.pushes = {PushParams::Yaw(5.0, 40.0 * M_PI / 180.0, 1.0)};
  s.duration_s = 14.0;
  s.docking.search_turning_rad_s = 0.0;
  const RunResult predicted = RunScenario(s);
  EXPECT_TRUE(predicted.Has("transition", "servoing -> safe"));
  EXPECT_TRUE(predicted.Has("transition", "search -> servoing"));
  EXPECT_EQ(predicted.rows.back().state, DockingState::kServoing);
  ExpectNoThrustWithoutAFreshPose(predicted);

  s.docking.search_turning_rad_s = docking::DockingOptions{}.search_turning_rad_s;
  s.estimator.options.prediction.enabled = false;
  const RunResult r = RunScenario(s);
  const double lost_at = r.When("transition", "servoing -> safe");
  const double search_at = r.When("transition", "lost while turning");
  const double found_at = r.When("transition", "search -> servoing");
  ASSERT_GT(lost_at, 5.0);
  ASSERT_GT(search_at, lost_at);
  ASSERT_GT(found_at, search_at);
  EXPECT_LT(found_at - search_at, 2.5);
  for (const auto& row : r.rows) {
    if (row.state == DockingState::kSearch) {
      EXPECT_FALSE(row.pose_used) << row.t_s;
      EXPECT_DOUBLE_EQ(row.axis_v.sway_v, 2.5) << row.t_s;  // a yaw search
    }
  }
  // Regulating again at the end, facing the marker.
  EXPECT_EQ(r.rows.back().state, DockingState::kServoing);
  EXPECT_LT(std::abs(geometry::RollPitchYaw(r.rows.back().true_H_T_M.rotation()).z()), 0.1);
  ExpectNoThrustWithoutAFreshPose(r);

  s.docking.search_turning_rad_s = 0.0;
  const RunResult off = RunScenario(s);
  EXPECT_TRUE(off.Has("transition", "safe -> back_off"));
  EXPECT_FALSE(off.Has("transition", "-> servoing: marker found"));
  EXPECT_NE(off.rows.back().state, DockingState::kServoing);
}

// A marker turned one way and off to the other side: under a 0.05 m/s side current with the
// approach hold and the pd sway law (seed 24; seeds 20 and 24 of 1-30 do this since the
// refinement turns a pose by a sphere's visible outline; seeds 15, 17, 20, 24, 27 and 30 did
// before it, seed 14 before the renderer shaded every pixel of the small objects), the marker
// drifts out of view at -30° while turned -9°. Facing it while swaying finds it turned by
// little, and the run goes on to dock. Yawing towards its bearing instead finds it at the
// estimator's ±17° edge, loses it again and does not reach docking in the 22 s (before, the
// next yaw search spun the vehicle away and the run aborted). 22 s of each.
TEST(ClosedLoopFaultTest, MarkerTurnedAndOffToTheOtherSideIsFoundFacingIt) {
  if (testing::Sanitized()) GTEST_SKIP() << "two 22 s closed-loop runs: Release only";
  Scenario s = Load("stress/current-0.03");
  s.disturbances.current.mean_W_m_per_s.y() = 0.05;
  s.controller.sway_law = control::SwayLaw::kPd;
  s.docking.approach_hold = true;
  s.docking.approach_hold_fitness = 0.2;
  s.seed = 24;
  s.duration_s = 22.0;
  const RunResult r = RunScenario(s);
  const double search_at = r.When("transition", "to face it");
  const double found_at = r.When("transition", "search -> servoing");
  ASSERT_GT(search_at, 5.0);
  ASSERT_GT(found_at, search_at);
  EXPECT_GT(r.When("transition", "servoing -> docking"), found_at);
  // Found turned by little (within half the estimator's range) and kept for the rest.
  for (const auto& row : r.rows) {
    if (row.state == DockingState::kSearch) {
      EXPECT_FALSE(row.pose_used) << row.t_s;
    }
    if (row.t_s > found_at && row.t_s < found_at + 0.1) {
      EXPECT_LT(std::abs(geometry::RollPitchYaw(row.true_H_T_M.rotation()).z()), 0.15) << row.t_s;
    }
    if (row.t_s > found_at) {
      EXPECT_NE(row.state, DockingState::kSearch) << row.t_s;
    }
  }
  ExpectNoThrustWithoutAFreshPose(r, s.docking.approach_hold_fitness);

  s.docking.search_yaw_band_rad = M_PI;  // a turned marker is always searched by yawing
  const RunResult yawed = RunScenario(s);
  EXPECT_FALSE(yawed.Has("transition", "to face it"));
  EXPECT_TRUE(yawed.Has("transition", "searching towards"));
  EXPECT_FALSE(yawed.Has("transition", "-> docking"));
}

// The port horizontal thruster dies 0.4 s into servoing (dock-front-thruster, seed 1). No
// thruster feedback exists, so one of the state machine's watchdogs must end the run: the
// no-progress watchdog while the marker stays in view (it did until the refinement became
// more exact, docs/faults.md), or, as now, the one-sided thrust turns the marker beyond the
// estimator's ±17° within 2 s, the search and back-off find nothing, and the re-approach's
// timeout aborts. Either way: aborted with zero thrust for good, and within the longest
// chain of the two (lost 1 s, safe hold, search, back-off, approach timeout).
TEST(ClosedLoopFaultTest, DeadThrusterEndsInAWatchdogAbortWithZeroThrust) {
  if (testing::Sanitized()) GTEST_SKIP() << "a long run: Release only";
  const Scenario s = Load("dock-front-thruster");
  const RunResult r = RunScenario(s);
  const double failed_at = r.When("fault", "horizontal_left stops responding");
  const double aborted_at = r.When("transition", "-> aborted");
  ASSERT_NEAR(failed_at, 6.0, 0.05);
  const bool by_progress = r.Has("transition", "no progress");
  const bool by_approach = r.Has("transition", "no detection in");
  EXPECT_NE(by_progress, by_approach);  // exactly one watchdog fired
  if (by_progress) {
    EXPECT_GT(aborted_at, failed_at + s.docking.no_progress_s - 1.0);
    EXPECT_LT(aborted_at, failed_at + s.docking.no_progress_s + 20.0);
  } else {
    ASSERT_TRUE(r.Has("transition", "servoing -> safe"));
    EXPECT_LT(r.When("transition", "servoing -> safe"), failed_at + 5.0);
    const auto& d = s.docking;
    const double chain_s = 1.0 + d.safe_hold_s + d.search_s + d.back_off_s + d.approach_timeout_s;
    EXPECT_GT(aborted_at, failed_at + d.approach_timeout_s);
    EXPECT_LT(aborted_at, failed_at + chain_s + 5.0);
  }
  for (const auto& row : r.rows) {
    if (row.t_s >= failed_at + 0.05) {
      EXPECT_NE(row.fault.find("thruster_failed_horizontal_left"), std::string::npos);
    }
    if (row.t_s >= aborted_at) {
      EXPECT_EQ(row.state, DockingState::kAborted);
      EXPECT_TRUE(row.axis_v.IsNeutral()) << row.t_s;
    }
  }
  ExpectNoThrustWithoutAFreshPose(r);
  EXPECT_EQ(r.outcome, Outcome::kAborted);
  EXPECT_EQ(r.summary.outcome, "aborted");
}

}  // namespace
}  // namespace stereodock::sim
