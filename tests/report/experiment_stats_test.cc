// report::SummarizeDocking and SummarizeRegulation on hand-made summaries and telemetry:
// outcomes are counted, times only over docked runs, errors only over runs that reached the
// docking state, and a figure with no run behind it is NaN.
#include "stereodock/report/experiment_stats.h"

#include <cmath>

#include <gtest/gtest.h>

namespace stereodock::report {
namespace {

RunSummary Docked(double time_s, double rms_y_m) {
  RunSummary s;
  s.outcome = "docked";
  s.time_to_dock_s = time_s;
  s.docking_attempts = 2;
  PhaseStats docking;
  docking.phase = "docking";
  docking.rms = {0.0, rms_y_m, 0.001, 0.0};
  s.phases = {PhaseStats{}, docking};
  return s;
}

TEST(ExperimentStatsTest, DockingCountsOutcomesAndTakesTimesFromDockedRunsOnly) {
  RunSummary timeout;
  timeout.outcome = "timeout";
  timeout.time_to_dock_s = -1.0;
  timeout.docking_attempts = 6;
  timeout.collisions = 3;
  RunSummary aborted = timeout;
  aborted.outcome = "aborted";
  const RunSummary a = Docked(10.0, 0.004), b = Docked(14.0, 0.008), c = Docked(30.0, 0.006);
  const DockingStats d = SummarizeDocking({&a, &timeout, &b, &aborted, &c});
  EXPECT_EQ(d.runs, 5);
  EXPECT_EQ(d.docked, 3);
  EXPECT_EQ(d.outcomes.at("timeout"), 1);
  EXPECT_EQ(d.outcomes.at("aborted"), 1);
  EXPECT_DOUBLE_EQ(d.time_to_dock_median_s, 14.0);
  EXPECT_DOUBLE_EQ(d.time_to_dock_max_s, 30.0);
  EXPECT_EQ(d.runs_reaching_docking, 3);
  EXPECT_DOUBLE_EQ(d.rms_y_docking_median_m, 0.006);
  EXPECT_EQ(d.collisions, 6);
  EXPECT_DOUBLE_EQ(d.docking_attempts_mean, (2 + 6 + 2 + 6 + 2) / 5.0);
}

TEST(ExperimentStatsTest, AbortCausesAreCountedWithoutTheirFigures) {
  EXPECT_EQ(AbortCauseKind("docking suspended 20 times: aborted"), "docking suspended 20 times");
  EXPECT_EQ(AbortCauseKind("no progress towards docking for 30 s (alignment error 23.4 mm): aborted"),
            "no progress towards docking for 30 s");
  RunSummary a, b, c;
  a.outcome = b.outcome = c.outcome = "aborted";
  a.abort_cause = "no progress towards docking for 30 s (alignment error 23.4 mm): aborted";
  b.abort_cause = "no progress towards docking for 30 s (alignment error 31.0 mm): aborted";
  c.abort_cause = "docking suspended 20 times: aborted";
  const DockingStats d = SummarizeDocking({&a, &b, &c});
  EXPECT_EQ(d.abort_causes.at("no progress towards docking for 30 s"), 2);
  EXPECT_EQ(d.abort_causes.at("docking suspended 20 times"), 1);
}

TEST(ExperimentStatsTest, NoDockedRunGivesNoTime) {
  RunSummary timeout;
  timeout.outcome = "timeout";
  const DockingStats d = SummarizeDocking({&timeout});
  EXPECT_EQ(d.docked, 0);
  EXPECT_TRUE(std::isnan(d.time_to_dock_median_s));
  EXPECT_TRUE(std::isnan(d.rms_y_docking_median_m));
}

TEST(ExperimentStatsTest, RegulationIsOverThePeriodsAfterSettling) {
  std::vector<sim::TelemetryRow> rows(60);
  for (int i = 0; i < 60; ++i) {
    rows[i].t_s = i / 2.0;  // 0 .. 29.5 s
    rows[i].true_error.y_m = rows[i].t_s < 15.0 ? 0.5 : (i % 2 ? 0.003 : -0.004);
    rows[i].fitness = rows[i].t_s < 15.0 ? 0.1 : 0.9;
  }
  const RegulationStats r = SummarizeRegulation(rows, 15.0);
  EXPECT_EQ(r.periods, 30);
  EXPECT_DOUBLE_EQ(r.max_abs[1], 0.004);
  EXPECT_NEAR(r.rms[1], std::sqrt((0.003 * 0.003 + 0.004 * 0.004) / 2), 1e-12);
  EXPECT_DOUBLE_EQ(r.fitness_min, 0.9);
  EXPECT_TRUE(std::isnan(SummarizeRegulation(rows, 100.0).rms[0]));
}

}  // namespace
}  // namespace stereodock::report
