// The built-in reports' table writers (report/stress_report.h, mismatch_report.h,
// paper_report.h) on small hand-made sets of run summaries: each figure comes from the runs
// it should (docked runs only for the times, medians and maxima over the right runs, the
// yaw-bias groups), "–" stands for a figure that does not exist, and the paper report's
// jobs, plots and sections follow its experiments. No closed loop runs.
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "stereodock/geometry/pose.h"
#include "stereodock/report/mismatch_report.h"
#include "stereodock/report/paper_report.h"
#include "stereodock/report/report_jobs.h"
#include "stereodock/report/stress_report.h"

namespace stereodock::report {
namespace {

ReportStamp TestStamp() {
  ReportStamp s;
  s.date = "2026-01-02";
  s.revision = "abc1234";
  s.cpu = "Test CPU";
  s.cores = 4;
  return s;
}

// A run with `outcome`, time to dock `t_s` (docked runs), and, when rms_y_mm is finite, a
// docking phase with RMS e_y / e_z of rms_y_mm / rms_z_mm.
RunSummary Summary(const std::string& outcome, double t_s, double rms_y_mm = NAN, double rms_z_mm = NAN) {
  RunSummary s;
  s.outcome = outcome;
  s.time_to_dock_s = outcome == "docked" ? t_s : -1.0;
  if (std::isfinite(rms_y_mm)) {
    PhaseStats docking;
    docking.phase = "docking";
    docking.rms = {0.0, rms_y_mm / 1000, rms_z_mm / 1000, 0.0};
    s.phases = {PhaseStats{}, docking};
  }
  return s;
}

// The line of `md` that starts with `prefix`, "" when none does.
std::string LineStartingWith(const std::string& md, const std::string& prefix) {
  std::size_t pos = 0;
  while (pos < md.size()) {
    const std::size_t end = md.find('\n', pos);
    const std::string line = md.substr(pos, end == std::string::npos ? std::string::npos : end - pos);
    if (line.rfind(prefix, 0) == 0) return line;
    if (end == std::string::npos) break;
    pos = end + 1;
  }
  return "";
}

TEST(StressReportTest, RowsTakeTimesFromDockedRunsAndWorstP95OverRuns) {
  RunSummary docked = Summary("docked", 10.0, 3.0, 4.0);
  docked.docking_attempts = 1;
  docked.lost_marker_s = 0.5;
  docked.est_position_error_median_m = 0.001;
  docked.est_position_error_p95_m = 0.002;
  RunSummary timeout = Summary("timeout", 0.0);
  timeout.docking_attempts = 3;
  timeout.lost_marker_s = 2.5;
  timeout.est_position_error_median_m = 0.002;
  timeout.est_position_error_p95_m = 0.005;
  timeout.thrust_on_stale_pose = 1;
  const std::vector<StressRow> rows = {{"stress/bubbles", "many bubbles", {docked, timeout}},
                                       {"stress/dark", "no light", {Summary("aborted", 0.0)}}};
  StressReportOptions o;
  o.seeds = 2;
  o.threads = 3;
  o.out_dir = "out/x";
  o.doc_path = "d/stress.md";
  const std::string md = FormatStressMarkdown(rows, o, TestStamp(), 90.0);
  EXPECT_EQ(LineStartingWith(md, "| bubbles |"),
            "| bubbles | many bubbles | 1/2 | 10.0 / 10.0 | 2 / 3 | 1.5 / 2.5 | 1.50 / 5.0 | 3.0 / 4.0 | 1 |");
  EXPECT_EQ(LineStartingWith(md, "| dark |"), "| dark | no light | 0/1 | – / – | 0 / 0 | 0.0 / 0.0 | 0.00 / 0.0 | – / – | 0 |");
  EXPECT_NE(md.find("--stress-seeds 2 --doc d/stress.md`), 2026-01-02, code at `abc1234`, on Test CPU (4 cores), 3 runs "
                    "in parallel; 1.5 min in all. Raw runs: `out/x/stress/<scenario>/seed_<n>/`"),
            std::string::npos)
      << md;
}

MismatchRun WithYawBias(RunSummary s, double bias_yaw_deg) {
  MismatchRun r;
  r.summary = std::move(s);
  r.stats.bias_yaw_deg = bias_yaw_deg;
  r.stats.bias_mm[1] = bias_yaw_deg * 10;  // a y bias per run: 1, 3, 5 mm and one without
  return r;
}

TEST(MismatchReportTest, RunsSplitByTheSizeOfTheirYawBias) {
  RunSummary a = Summary("docked", 10.0, 2.0, 1.0), b = Summary("docked", 30.0, 8.0, 1.0),
             c = Summary("docked", 20.0, 4.0, 1.0);
  a.docking_attempts = 1;
  b.docking_attempts = 4;
  c.docking_attempts = 2;
  RunSummary d = Summary("timeout", 0.0);
  d.docking_attempts = 7;
  const std::vector<MismatchRows> scenarios = {
      {"dock-front-mismatch", {WithYawBias(a, 0.1), WithYawBias(b, 0.3), WithYawBias(c, 0.5), WithYawBias(d, NAN)}}};
  MismatchReportOptions o;
  o.seeds = 4;
  const std::string md = FormatMismatchMarkdown(scenarios, o, TestStamp(), 60.0);
  // < 0.2°: a and d (a NaN bias counts as small); ≥ 0.2°: b and c.
  EXPECT_EQ(LineStartingWith(md, "| dock-front-mismatch | < 0.2° |"),
            "| dock-front-mismatch | < 0.2° | 2 | 2.0 / 2.0 | 7 | 10.0 |");
  EXPECT_EQ(LineStartingWith(md, "| dock-front-mismatch | ≥ 0.2° |"),
            "| dock-front-mismatch | ≥ 0.2° | 2 | 6.0 / 8.0 | 4 | 30.0 |");
  // The first table: 3 of 4 docked, the y bias over the runs that have one, median (min…max).
  const std::string row = LineStartingWith(md, "| dock-front-mismatch | 3/4 |");
  EXPECT_NE(row.find("| 20.0 / 30.0 |"), std::string::npos) << row;
  EXPECT_NE(row.find("– / 3.0 (1.0…5.0) / –"), std::string::npos) << row;
  EXPECT_NE(row.find("| 0.30 |"), std::string::npos) << row;  // median yaw bias
}

TEST(MismatchReportTest, StatsAreTheMediansOverThePeriodsThatCount) {
  std::vector<sim::TelemetryRow> rows(5);
  const double offsets_mm[] = {1.0, 2.0, 9.0, 50.0, 50.0};
  for (int i = 0; i < 5; ++i) {
    rows[i].pose_used = i < 3;  // the last two rows' estimates never drove the thrusters
    rows[i].est_H_T_M = geometry::MakeIsometry(geometry::RotationFromRollPitchYaw(0, 0, 0.01),
                                               geometry::Vec3(0, offsets_mm[i] / 1000, 0));
    rows[i].state = i >= 2 ? docking::DockingState::kDocked : docking::DockingState::kDocking;
    rows[i].rod.radial_m = 0.001 * i;
  }
  const MismatchRunStats st = MismatchStats(rows);
  EXPECT_NEAR(st.bias_mm[0], 0.0, 1e-9);
  EXPECT_NEAR(st.bias_mm[1], 2.0, 1e-9);
  EXPECT_NEAR(st.bias_yaw_deg, 0.01 * 180 / M_PI, 1e-9);
  EXPECT_NEAR(st.docked_radial_median_mm, 3.0, 1e-9);  // rows 2, 3, 4 docked
  EXPECT_NEAR(st.docked_radial_max_mm, 4.0, 1e-9);
  EXPECT_TRUE(std::isnan(MismatchStats({}).bias_yaw_deg));
}

// Results with every run of the jobs: default summaries, dock-front docking.
PaperResults HandMadePaperResults(const PaperReportOptions& o) {
  PaperResults res;
  for (const ReportJob& j : PaperReportJobs(o)) {
    PaperRun run;
    run.summary = Summary("timeout", 0.0);
    if (j.scenario == "dock-front") run.summary = Summary("docked", j.seed == 1 ? 12.0 : 20.0, 5.0, 6.0);
    res.runs[ReportKey(j)].push_back(run);
  }
  res.runs["paper-method/dock-left"][1].summary.outcome = "aborted";
  res.runs["paper-method/dock-left"][1].summary.abort_cause = "docking suspended 20 times: aborted";
  res.full_search.poses = 10;
  res.full_search.max_yz_mm = 1.3;
  res.generations_refined = 40;
  res.generations_ga = 90;
  return res;
}

TEST(PaperReportTest, JobsCoverEveryExperimentAndPlotSeedOne) {
  PaperReportOptions o;
  o.seeds = 2;
  o.disturbed_seeds = 1;
  const std::vector<ReportJob> jobs = PaperReportJobs(o);
  EXPECT_EQ(jobs.size(), 2u * (3 * 2 + 5) + 8 * 1);
  EXPECT_EQ(JobsWithKey(jobs, "paper-method/dock-right").size(), 2u);
  EXPECT_EQ(JobsWithKey(jobs, "paper-method/dock-front-bubbles").size(), 0u);  // ours only
  for (const ReportJob& j : jobs) EXPECT_EQ(j.plots, j.seed == 1) << ReportKey(j);
}

TEST(PaperReportTest, TablesCountTheRunsOfEachExperiment) {
  PaperReportOptions o;
  o.seeds = 2;
  o.disturbed_seeds = 1;
  o.out_dir = "out/r";
  std::vector<PaperPlot> plots;
  const std::string md = FormatPaperMarkdown(HandMadePaperResults(o), o, TestStamp(), 120.0, &plots);
  EXPECT_FALSE(LineStartingWith(md, "| dock-front | ours | 2/2 | 16.0 / 20.0 | 5.0 / 6.0 | 0 |").empty()) << md;
  EXPECT_FALSE(LineStartingWith(md, "| dock-left | paper's alone | 0/2 | – / – | – / – | 0 |").empty()) << md;
  EXPECT_NE(md.find("- dock-left, the paper's method alone, 2 of 2: 1 aborted (1: docking suspended 20 times), 1 timeout"),
            std::string::npos);
  EXPECT_NE(md.find("| 2/6 docked (front 2/2, left 0/2, right 0/2); not docked: 4 timeout |"), std::string::npos);
  EXPECT_NE(md.find("GA's best within 1.3 mm of the full search's in y–z"), std::string::npos);
  EXPECT_NE(md.find("| 40 generations × 60 per 33 ms with the refinement"), std::string::npos);
  EXPECT_NE(md.find("`), 2026-01-02, code at `abc1234`, on Test CPU (4 cores), 2 runs in parallel, one core each; 2.0 min"),
            std::string::npos);
  // Every plot linked is one to copy, from the seed-1 run of its experiment.
  ASSERT_FALSE(plots.empty());
  for (const PaperPlot& p : plots) EXPECT_NE(md.find("(results/" + p.file + ")"), std::string::npos) << p.file;
  EXPECT_NE(md.find("(results/paper-method_dock-front_fitness.png)"), std::string::npos);
}

TEST(PaperReportTest, MissingRegulationRunIsAnErrorNotACrash) {
  PaperReportOptions o;
  o.seeds = 2;
  PaperResults res = HandMadePaperResults(o);
  res.runs.erase("regulate");
  std::vector<PaperPlot> plots;
  EXPECT_THROW(FormatPaperMarkdown(res, o, TestStamp(), 1.0, &plots), std::invalid_argument);
}

TEST(ReportJobsTest, OptionsAreChecked) {
  ReportRunOptions o;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  o.scenarios_dir = "s";
  o.out_dir = "o";
  EXPECT_TRUE(o.IsValid(&why)) << why;
  o.threads = 0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_THROW(RunReportJobs({}, o), std::invalid_argument);
}

}  // namespace
}  // namespace stereodock::report
