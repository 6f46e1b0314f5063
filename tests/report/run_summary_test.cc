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

}  // namespace
}  // namespace stereodock::report
