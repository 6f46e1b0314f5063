// report::Summarize on synthetic telemetry: lost-marker time, stale-pose thrust, docking
// attempts and collisions are counted as documented (docs/scenarios.md, summary.json).
#include "stereodock/report/run_summary.h"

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

}  // namespace
}  // namespace stereodock::report
