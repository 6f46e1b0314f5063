// report::Summarize on synthetic telemetry: lost-marker time, stale-pose thrust, docking
// attempts and collisions are counted as documented (docs/scenarios.md, summary.json); time
// to dock, RMS and max error per axis and phase, frame counts and means, estimation error
// and summary.json's units, each against a value worked out by hand.
#include "stereodock/report/run_summary.h"

#include <cmath>

#include <gtest/gtest.h>

namespace stereodock::report {
namespace {

using docking::DockingState;

std::vector<sim::TelemetryRow> Rows(int n) {
  std::vector<sim::TelemetryRow> rows(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    rows[i].t_s = i / 30.0;
    rows[i].state = DockingState::kServoing;
    rows[i].detected = rows[i].estimated = rows[i].pose_used = true;
  }
  return rows;
}

RunSummary SummaryOf(const std::vector<sim::TelemetryRow>& rows) {
  return Summarize(sim::Scenario{}, rows, {}, sim::Outcome::kCompleted, 0.0, 1.0);
}

TEST(RunSummaryTest, LostTimeCountsUndetectedPeriodsButNotBusyOnes) {
  auto rows = Rows(90);
  for (int i = 30; i < 60; ++i) rows[i].detected = rows[i].pose_used = false;  // 1 s lost
  for (int i = 60; i < 75; ++i) {  // 0.5 s skipped by a busy estimator: not lost
    rows[i].detected = rows[i].pose_used = false;
    rows[i].fault = "estimator_busy";
  }
  EXPECT_NEAR(SummaryOf(rows).lost_marker_s, 1.0, 1e-9);
}

TEST(RunSummaryTest, ThrustWithoutAPoseIsCountedAsStale) {
  auto rows = Rows(30);
  EXPECT_EQ(SummaryOf(rows).thrust_on_stale_pose, 0);
  rows[10].pose_used = false;
  rows[10].axis_v.surge_v = 2.0;  // thrust although no pose was used
  rows[11].pose_used = false;     // neutral: fine
  EXPECT_EQ(SummaryOf(rows).thrust_on_stale_pose, 1);
}

TEST(RunSummaryTest, DockingAttemptsAndCollisionsCountEntriesAndEpisodes) {
  auto rows = Rows(40);
  for (int i : {5, 6, 7, 20, 21}) rows[i].state = DockingState::kDocking;
  for (int i : {8, 9, 30}) rows[i].collision = true;
  const RunSummary s = SummaryOf(rows);
  EXPECT_EQ(s.docking_attempts, 2);
  EXPECT_EQ(s.collisions, 2);
}

TEST(RunSummaryTest, TheAbortCauseIsTheTransitionIntoAborted) {
  const std::vector<sim::Event> events = {
      {10.0, "transition", "servoing -> docking: |e_y|, |e_z| <= tolerance (and |e_x| <= 30 mm) for 5 periods"},
      {83.8, "transition", "docking -> aborted: docking suspended 20 times: aborted"},
      {88.8, "outcome", "aborted"}};
  const RunSummary s = Summarize(sim::Scenario{}, Rows(10), events, sim::Outcome::kAborted, 0.0, 1.0);
  EXPECT_EQ(s.abort_cause, "docking suspended 20 times: aborted");
  EXPECT_TRUE(SummaryOf(Rows(10)).abort_cause.empty());
}

// Time to dock: from the first detection to the first "docked" event, for a docked outcome only.
TEST(RunSummaryTest, TimeToDockRunsFromTheFirstDetectionToTheFirstDockedEvent) {
  const std::vector<sim::Event> events = {{9.0, "transition", "docking -> docked"},
                                          {12.0, "docked", "rod in the hole at insertion depth"},
                                          {12.5, "docked", "again"}};
  const RunSummary s = Summarize(sim::Scenario{}, Rows(10), events, sim::Outcome::kDocked, 4.5, 1.0);
  EXPECT_DOUBLE_EQ(s.docked_at_s, 12.0);
  EXPECT_DOUBLE_EQ(s.time_to_dock_s, 7.5);
  EXPECT_DOUBLE_EQ(s.first_detection_s, 4.5);
  EXPECT_DOUBLE_EQ(ToJson(s)["time_to_dock_s"].get<double>(), 7.5);
  // Docked by the state machine, rod not in the hole: a docked event, no time to dock.
  const RunSummary f = Summarize(sim::Scenario{}, Rows(10), events, sim::Outcome::kFalseDock, 4.5, 1.0);
  EXPECT_DOUBLE_EQ(f.docked_at_s, 12.0);
  EXPECT_LT(f.time_to_dock_s, 0.0);
  EXPECT_TRUE(ToJson(f)["time_to_dock_s"].is_null());
  // Never detected: none either.
  EXPECT_LT(Summarize(sim::Scenario{}, Rows(10), events, sim::Outcome::kDocked, -1.0, 1.0).time_to_dock_s, 0.0);
  const auto none = ToJson(SummaryOf(Rows(10)));
  EXPECT_TRUE(none["time_to_dock_s"].is_null());
  EXPECT_TRUE(none["docked_at_s"].is_null());
}

// Phases: the pose-using states in order of first appearance, each with its periods, duration,
// and RMS and max |true error| per axis; approach and safe periods belong to none.
TEST(RunSummaryTest, PhasesHoldTheRmsAndMaxOfTheTrueErrorPerAxis) {
  auto rows = Rows(12);
  auto set = [&](int i, DockingState st, double x, double y, double z, double yaw) {
    rows[i].state = st;
    rows[i].true_error = {x, y, z, yaw};
  };
  set(0, DockingState::kApproach, 1.0, 1.0, 1.0, 1.0);  // not a phase
  set(1, DockingState::kApproach, 1.0, 1.0, 1.0, 1.0);
  set(2, DockingState::kServoing, 0.01, 0.03, 0.0, 0.0);
  set(3, DockingState::kServoing, -0.02, 0.0, 0.0, 0.0);
  set(4, DockingState::kServoing, 0.02, 0.0, 0.0, 0.0);
  set(5, DockingState::kDocking, 0.0, 0.0, 0.004, 0.1);
  set(6, DockingState::kDocking, 0.0, 0.0, -0.004, -0.3);
  set(7, DockingState::kServoing, 0.03, 0.0, 0.0, 0.0);  // the retry: servoing again
  set(8, DockingState::kSafe, 1.0, 1.0, 1.0, 1.0);        // not a phase
  set(9, DockingState::kDocked, 0.0, 0.0, 0.0, 0.0);
  set(10, DockingState::kDocked, 0.0, -0.002, 0.0, 0.0);
  set(11, DockingState::kDocked, 0.0, 0.0, 0.0, 0.0);
  const RunSummary s = SummaryOf(rows);
  ASSERT_EQ(s.phases.size(), 3u);
  const PhaseStats& servo = s.phases[0];
  const PhaseStats& dock = s.phases[1];
  const PhaseStats& docked = s.phases[2];
  EXPECT_EQ(servo.phase, "servoing");
  EXPECT_EQ(dock.phase, "docking");
  EXPECT_EQ(docked.phase, "docked");
  EXPECT_EQ(servo.periods, 4);
  EXPECT_NEAR(servo.duration_s, 4.0 / 30.0, 1e-12);
  // x: 10, -20, 20, 30 mm -> RMS sqrt((100 + 400 + 400 + 900) / 4) mm = sqrt(450) mm.
  EXPECT_NEAR(servo.rms[0], 1e-3 * std::sqrt(450.0), 1e-12);
  EXPECT_NEAR(servo.max_abs[0], 0.030, 1e-12);
  // y: 30, 0, 0, 0 mm -> 15 mm.
  EXPECT_NEAR(servo.rms[1], 0.015, 1e-12);
  EXPECT_NEAR(servo.max_abs[1], 0.030, 1e-12);
  EXPECT_EQ(servo.rms[2], 0.0);
  EXPECT_EQ(dock.periods, 2);
  EXPECT_NEAR(dock.rms[2], 0.004, 1e-12);
  EXPECT_NEAR(dock.max_abs[2], 0.004, 1e-12);
  // yaw: 0.1, -0.3 rad -> sqrt((0.01 + 0.09) / 2) = sqrt(0.05) rad.
  EXPECT_NEAR(dock.rms[3], std::sqrt(0.05), 1e-12);
  EXPECT_NEAR(dock.max_abs[3], 0.3, 1e-12);
  EXPECT_EQ(docked.periods, 3);
  EXPECT_NEAR(docked.rms[1], 0.002 / std::sqrt(3.0), 1e-12);
  // summary.json: mm and degrees.
  const auto j = ToJson(s);
  EXPECT_EQ(j["phases"][0]["phase"], "servoing");
  EXPECT_NEAR(j["phases"][0]["rms_x_mm"].get<double>(), std::sqrt(450.0), 1e-9);
  EXPECT_NEAR(j["phases"][0]["max_y_mm"].get<double>(), 30.0, 1e-9);
  EXPECT_NEAR(j["phases"][1]["rms_yaw_deg"].get<double>(), std::sqrt(0.05) * 180.0 / M_PI, 1e-9);
  EXPECT_NEAR(j["phases"][1]["max_yaw_deg"].get<double>(), 0.3 * 180.0 / M_PI, 1e-9);
  EXPECT_NEAR(j["phases"][2]["duration_s"].get<double>(), 0.1, 1e-12);
}

// Frame counts; generations and estimator time averaged over the estimated frames only; the
// simulated time is the last row's capture time plus one period.
TEST(RunSummaryTest, FrameCountsAndMeansOverTheEstimatedFrames) {
  auto rows = Rows(6);
  const int generations[4] = {9, 9, 10, 12};
  const double ms[4] = {2.0, 4.0, 6.0, 8.0};
  for (int i = 0; i < 4; ++i) {
    rows[i].generations = generations[i];
    rows[i].estimator_ms = ms[i];
  }
  rows[4].frame = estimation::FrameCheck::kDropped;
  rows[5].frame = estimation::FrameCheck::kFrozen;
  for (int i : {4, 5}) {
    rows[i].estimated = rows[i].detected = rows[i].pose_used = false;
    rows[i].generations = 99;  // not estimated: must not count
    rows[i].estimator_ms = 99.0;
  }
  const RunSummary s = Summarize(sim::Scenario{}, rows, {}, sim::Outcome::kCompleted, 0.0, 0.1);
  EXPECT_EQ(s.frames, 6);
  EXPECT_EQ(s.frames_estimated, 4);
  EXPECT_EQ(s.frames_dropped, 1);
  EXPECT_EQ(s.frames_frozen, 1);
  EXPECT_DOUBLE_EQ(s.mean_generations, 10.0);
  EXPECT_DOUBLE_EQ(s.mean_estimator_ms, 5.0);
  EXPECT_NEAR(s.sim_time_s, 6.0 / 30.0, 1e-12);
  const auto j = ToJson(s);
  EXPECT_NEAR(j["realtime_factor"].get<double>(), 2.0, 1e-9);  // 0.2 s simulated in 0.1 s
  EXPECT_EQ(j["frames_dropped"], 1);
  EXPECT_DOUBLE_EQ(j["mean_generations_per_frame"].get<double>(), 10.0);
}

// Estimation error against the truth, pooled over the periods whose pose was used in a
// pose-using state: nearest-rank median and p95, and the max; yaw through ±180°.
TEST(RunSummaryTest, EstimationErrorIsPooledOverThePosesUsed) {
  auto rows = Rows(24);
  const geometry::Vec3 dir(0.0, 0.6, 0.8);  // unit
  constexpr double kDeg = M_PI / 180.0;
  for (int k = 1; k <= 20; ++k) {
    auto& r = rows[k - 1];
    const double yaw_true = 179.5 * kDeg, yaw_est = (179.5 + 0.1 * k) * kDeg;  // past 180: wraps
    r.true_H_T_M = geometry::MakeIsometry(geometry::RotationFromRollPitchYaw(0, 0, yaw_true), geometry::Vec3(0.6, 0, 0));
    r.est_H_T_M = geometry::MakeIsometry(geometry::RotationFromRollPitchYaw(0, 0, yaw_est),
                                         geometry::Vec3(0.6, 0, 0) + 1e-3 * k * dir);
  }
  // Errors of 1 m that must not count: a pose not used, a pose used in the approach (the hold).
  rows[20].pose_used = false;
  rows[21].state = DockingState::kApproach;
  for (int i : {20, 21}) rows[i].est_H_T_M = geometry::MakeIsometry(geometry::Mat3::Identity(), geometry::Vec3(1.6, 0, 0));
  rows[22].state = rows[23].state = DockingState::kDocked;  // exact poses, used: 22 errors in all
  const RunSummary s = SummaryOf(rows);
  // 22 errors: 0, 0, 1, ..., 20 mm; median = the 11th smallest (9 mm), p95 = the 21st (19 mm).
  EXPECT_NEAR(s.est_position_error_median_m, 0.009, 1e-9);
  EXPECT_NEAR(s.est_position_error_p95_m, 0.019, 1e-9);
  EXPECT_NEAR(s.est_position_error_max_m, 0.020, 1e-9);
  // Yaw: 0, 0, 0.1, ..., 2.0 deg -> median 0.9 deg.
  EXPECT_NEAR(s.est_yaw_error_median_rad, 0.9 * kDeg, 1e-9);
  const auto j = ToJson(s);
  EXPECT_NEAR(j["estimation_error"]["position_p95_mm"].get<double>(), 19.0, 1e-6);
  EXPECT_NEAR(j["estimation_error"]["yaw_median_deg"].get<double>(), 0.9, 1e-6);
}

// Lost-marker time counts only from the first detection on; without one, nothing is lost.
TEST(RunSummaryTest, LostTimeStartsAtTheFirstDetection) {
  auto rows = Rows(60);
  for (int i = 0; i < 30; ++i) rows[i].detected = rows[i].pose_used = false;   // before: not lost
  for (int i = 45; i < 50; ++i) rows[i].detected = rows[i].pose_used = false;  // 5 periods lost
  const auto at = [&](double first_detection_s) {
    return Summarize(sim::Scenario{}, rows, {}, sim::Outcome::kCompleted, first_detection_s, 1.0).lost_marker_s;
  };
  EXPECT_NEAR(at(1.0), 5.0 / 30.0, 1e-9);
  EXPECT_NEAR(at(0.5), 20.0 / 30.0, 1e-9);  // from 0.5 s: 15 + 5 periods
  EXPECT_EQ(at(-1.0), 0.0);
}

// In the approach a period without a pose may surge (the open-loop 2.1 V) but not steer
// sway or yaw; a period the busy estimator skipped keeps the last command and is not counted.
TEST(RunSummaryTest, StaleThrustInTheApproachIsSteeringNotTheSurge) {
  auto rows = Rows(8);
  for (auto& r : rows) {
    r.state = DockingState::kApproach;
    r.pose_used = false;
    r.axis_v.surge_v = 2.1;
  }
  EXPECT_EQ(SummaryOf(rows).thrust_on_stale_pose, 0);
  rows[1].axis_v.sway_v = 2.9;  // counted
  rows[2].axis_v.yaw_v = 2.0;   // counted
  rows[3].axis_v.sway_v = 2.9;  // the approach hold steered on this period's pose: fine
  rows[3].pose_used = true;
  rows[4].axis_v.heave_v = 2.9;  // depth is not steering in the approach: fine
  rows[5].state = DockingState::kDocked;  // thrust without a pose once docked: counted
  rows[6].state = DockingState::kServoing;  // skipped by the busy estimator: not counted
  rows[6].fault = "estimator_busy";
  EXPECT_EQ(SummaryOf(rows).thrust_on_stale_pose, 3);
  EXPECT_EQ(ToJson(SummaryOf(rows))["thrust_on_stale_pose"], 3);
}

}  // namespace
}  // namespace stereodock::report

// Push recovery on every axis (docs/results.md "Regulation"): hand-made errors after a y push.
namespace stereodock::report {
namespace {

// 30 Hz rows from 0 to `until_s`, all errors 0, in servoing.
std::vector<sim::TelemetryRow> Quiet(double until_s) {
  std::vector<sim::TelemetryRow> rows;
  for (int i = 0; i / 30.0 < until_s; ++i) {
    sim::TelemetryRow r;
    r.t_s = i / 30.0;
    r.state = DockingState::kServoing;
    rows.push_back(r);
  }
  return rows;
}

// Sets `field` of the true error to `value` for t in [from_s, to_s).
template <typename Field>
void Set(std::vector<sim::TelemetryRow>* rows, Field field, double from_s, double to_s, double value) {
  for (auto& r : *rows)
    if (r.t_s >= from_s - 1e-9 && r.t_s < to_s - 1e-9) r.true_error.*field = value;
}

constexpr double kDeg = M_PI / 180.0;
constexpr double kPeriod = 1.0 / 30.0;

sim::Scenario WithPushes(std::vector<double> starts_s) {
  sim::Scenario s;
  for (double t : starts_s)
    s.disturbances.pushes.push_back(sim::PushParams::Linear(sim::PushAxis::kY, sim::PushFrame::kWorld, t, 0.175, 1.0));
  return s;
}

TEST(PushRecoveryTest, ASecondaryAxisThatSettlesLaterHoldsUpTheRecoveryOfEveryAxis) {
  auto rows = Quiet(60.0);
  Set(&rows, &control::PoseError::y_m, 20.0, 21.0, 0.150);  // the push
  Set(&rows, &control::PoseError::y_m, 21.0, 23.0, 0.030);  // y back inside ±20 mm at 23 s
  Set(&rows, &control::PoseError::yaw_rad, 20.5, 28.0, 5.0 * kDeg);  // yaw back inside ±2° at 28 s
  const RunSummary s = Summarize(WithPushes({20.0}), rows, {}, sim::Outcome::kCompleted, 0.0, 1.0);
  ASSERT_EQ(s.pushes.size(), 1u);
  const PushRecovery& p = s.pushes[0];
  EXPECT_EQ(p.axis, "y");
  EXPECT_NEAR(p.peak_error, 0.150, 1e-12);
  EXPECT_NEAR(p.peak_errors[3], 5.0 * kDeg, 1e-12);
  EXPECT_TRUE(p.recovered);
  EXPECT_NEAR(p.recovery_s, 3.0, kPeriod);          // the pushed axis alone: 23 s - 20 s
  EXPECT_TRUE(p.all_recovered);
  EXPECT_NEAR(p.all_recovery_s, 8.0, kPeriod);      // every axis: 28 s - 20 s
  EXPECT_NEAR(p.axis_recovery_s[3], 8.0, kPeriod);
  EXPECT_NEAR(p.axis_recovery_s[0], 1.0, kPeriod);  // x never left: from the push's end
  EXPECT_EQ(p.last_axis, "yaw");
}

TEST(PushRecoveryTest, EveryAxisMustBeInsideAtOnceNotEachInTurn) {
  auto rows = Quiet(60.0);
  Set(&rows, &control::PoseError::y_m, 20.0, 28.0, 0.050);  // y settles at 28 s
  Set(&rows, &control::PoseError::x_m, 30.0, 30.5, 0.025);  // x, inside since the push's end, leaves briefly
  const PushRecovery p = Summarize(WithPushes({20.0}), rows, {}, sim::Outcome::kCompleted, 0.0, 1.0).pushes[0];
  EXPECT_NEAR(p.recovery_s, 8.0, kPeriod);
  EXPECT_NEAR(p.axis_recovery_s[0], 1.0, kPeriod);  // x alone: 21 s .. 30 s was 2 s and more inside
  EXPECT_NEAR(p.all_recovery_s, 10.5, kPeriod);     // all at once only from 30.5 s
  EXPECT_EQ(p.last_axis, "y");                      // x settled first on its own
}

TEST(PushRecoveryTest, RecoveryIsSearchedOnlyUpToTheNextPush) {
  auto rows = Quiet(90.0);
  Set(&rows, &control::PoseError::y_m, 20.0, 22.0, 0.100);
  Set(&rows, &control::PoseError::z_m, 20.0, 61.0, 0.030);  // z still outside when the next push starts at 60 s
  Set(&rows, &control::PoseError::y_m, 60.0, 62.0, 0.100);
  const RunSummary s = Summarize(WithPushes({60.0, 20.0}), rows, {}, sim::Outcome::kCompleted, 0.0, 1.0);
  ASSERT_EQ(s.pushes.size(), 2u);
  const PushRecovery& first = s.pushes[1];  // the push at 20 s (listed second)
  EXPECT_NEAR(first.start_s, 20.0, 1e-12);
  EXPECT_TRUE(first.recovered);
  EXPECT_NEAR(first.recovery_s, 2.0, kPeriod);
  EXPECT_FALSE(first.all_recovered);
  EXPECT_FALSE(first.axis_recovered[2]);
  EXPECT_EQ(first.last_axis, "z");  // never settled: last
  const PushRecovery& second = s.pushes[0];
  EXPECT_TRUE(second.all_recovered);
  EXPECT_NEAR(second.all_recovery_s, 2.0, kPeriod);  // z back at 61 s, y at 62 s
  EXPECT_EQ(second.last_axis, "y");
}

TEST(PushRecoveryTest, SummaryJsonHasEveryAxis) {
  auto rows = Quiet(40.0);
  Set(&rows, &control::PoseError::y_m, 20.0, 22.0, 0.100);
  const auto j = ToJson(Summarize(WithPushes({20.0}), rows, {}, sim::Outcome::kCompleted, 0.0, 1.0));
  const auto& p = j["pushes"][0];
  EXPECT_TRUE(p["recovered_all_axes"].get<bool>());
  EXPECT_NEAR(p["recovery_all_axes_s"].get<double>(), 2.0, kPeriod);
  EXPECT_EQ(p["last_axis"].get<std::string>(), "y");
  EXPECT_NEAR(p["peak_errors"]["y_mm"].get<double>(), 100.0, 1e-9);
  EXPECT_TRUE(p["axis_recovery_s"].contains("yaw"));
}

// A camera run (`stereodock run`) is summarised by the same code from its frames alone: the
// same keys in the same order as a simulated run's, the truth ones null, its own added at the
// end; and the truth-free figures are the simulated run's on the same rows.
TEST(RunSummaryTest, ACameraRunHasTheSimulatorsKeysWithTheTruthOnesNull) {
  auto rows = Rows(60);
  for (int i = 20; i < 35; ++i) rows[i].detected = rows[i].pose_used = false;  // 0.5 s lost
  rows[40].frame = estimation::FrameCheck::kDropped;
  rows[40].estimated = rows[40].detected = rows[40].pose_used = false;
  rows[41].age_s = 0.2;  // a pose far older than docking.max_pose_age_s drove thrust
  for (auto& r : rows) r.generations = 9;
  const RunSummary sim = SummaryOf(rows);
  FrameTally tally(sim::Scenario{}.docking.max_pose_age_s);
  for (const auto& r : rows) tally.Add(r, 1.0 / 30.0, 0.0);
  CameraRunInfo info;
  info.outcome = "ended";
  info.source = "left: a.mp4, right: b.mp4";
  info.first_detection_s = 0.0;
  info.first_t_s = rows.front().t_s;
  info.last_t_s = rows.back().t_s;
  info.wall_time_s = 1.0;
  info.final_state = DockingState::kServoing;
  const RunSummary cam = Summarize(info, tally);
  EXPECT_FALSE(cam.simulated);
  EXPECT_EQ(cam.frames, 60);
  EXPECT_EQ(cam.frames_dropped, 1);
  EXPECT_EQ(cam.frames_estimated, sim.frames_estimated);
  EXPECT_DOUBLE_EQ(cam.lost_marker_s, sim.lost_marker_s);
  EXPECT_NEAR(cam.lost_marker_s, 16 / 30.0, 1e-9) << "15 undetected frames and the dropped one";
  EXPECT_EQ(cam.thrust_on_stale_pose, 1) << "the old pose";
  EXPECT_EQ(sim.thrust_on_stale_pose, 1);
  EXPECT_DOUBLE_EQ(cam.mean_generations, 9.0);
  EXPECT_EQ(cam.frames_pose_used, 60 - 16);
  EXPECT_EQ(cam.frame_checks.at("fresh"), 59);
  EXPECT_NEAR(cam.time_in_state_s.at("servoing"), 2.0, 1e-9);
  EXPECT_NEAR(cam.duration_s, 59 / 30.0, 1e-12);
  const auto js = ToJson(sim), jc = ToJson(cam);
  std::vector<std::string> sim_keys, cam_keys;
  for (const auto& [k, v] : js.items()) sim_keys.push_back(k);
  for (const auto& [k, v] : jc.items()) cam_keys.push_back(k);
  ASSERT_GE(cam_keys.size(), sim_keys.size());
  EXPECT_EQ(std::vector<std::string>(cam_keys.begin(), cam_keys.begin() + sim_keys.size()), sim_keys);
  for (const char* k : {"sim_time_s", "realtime_factor", "phases", "pushes", "collisions", "estimation_error"})
    EXPECT_TRUE(jc[k].is_null()) << k;
  for (const char* k : {"source", "live", "duration_s", "final_state", "frame_checks", "time_in_state_s"}) {
    EXPECT_TRUE(jc.contains(k)) << k;
    EXPECT_FALSE(js.contains(k)) << k << ": a simulated run's summary.json is unchanged";
  }
  EXPECT_EQ(jc["thrust_on_stale_pose"], 1);
}

}  // namespace
}  // namespace stereodock::report
