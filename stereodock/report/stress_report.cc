// The stress report (stress_report.h).
#include "stereodock/report/stress_report.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "stereodock/common/errors.h"
#include "stereodock/report/order_statistics.h"
#include "stereodock/report/report_jobs.h"
#include "stereodock/sim/scenario_io.h"

namespace stereodock::report {

namespace fs = std::filesystem;

bool StressReportOptions::IsValid(std::string* why) const {
  return CheckReportOptions(scenarios_dir, out_dir, seeds, threads, why);
}

std::vector<std::string> StressScenarios(const std::string& scenarios_dir) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(fs::path(scenarios_dir) / "stress", ec))
    if (e.path().extension() == ".yaml") names.push_back("stress/" + e.path().stem().string());
  std::sort(names.begin(), names.end());
  if (names.empty()) throw InputError(scenarios_dir + "/stress", "--scenarios", "no stress scenarios (*.yaml) found");
  return names;
}

namespace {

// The table's row of one scenario.
std::string StressTableRow(const StressRow& row) {
  const auto F = [](double v, int digits = 1) { return FixedOrDash(v, digits); };
  std::vector<double> t, att, lost, em, ep, ry, rz;
  int ok = 0, stale = 0;
  for (const RunSummary& r : row.runs) {
    ok += r.outcome == "docked";
    if (r.outcome == "docked") t.push_back(r.time_to_dock_s);
    att.push_back(r.docking_attempts);
    lost.push_back(r.lost_marker_s);
    em.push_back(1000 * r.est_position_error_median_m);
    ep.push_back(1000 * r.est_position_error_p95_m);
    const auto [y, z] = DockingRmsMm(r);
    if (std::isfinite(y)) {
      ry.push_back(y);
      rz.push_back(z);
    }
    stale += r.thrust_on_stale_pose;
  }
  std::ostringstream md;
  md << "| " << row.scenario.substr(std::string("stress/").size()) << " | " << row.description << " | " << ok << "/"
     << row.runs.size() << " | " << F(Median(t)) << " / " << F(Max(t)) << " | " << F(Median(att), 0) << " / "
     << F(Max(att), 0) << " | " << F(Median(lost)) << " / " << F(Max(lost)) << " | " << F(Median(em), 2) << " / "
     << F(Max(ep)) << " | " << F(Median(ry)) << " / " << F(Median(rz)) << " | " << stale << " |\n";
  return md.str();
}

}  // namespace

std::string FormatStressMarkdown(const std::vector<StressRow>& rows, const StressReportOptions& o, const ReportStamp& stamp,
                                 double total_s) {
  std::ostringstream md;
  md << "# Docking at the worst severities that still dock\n\n"
     << "Written by `stereodock report --suite stress` (`build/release/bin/stereodock report --suite stress --stress-seeds "
     << o.seeds << " --doc " << o.doc_path << "`), " << StampText(stamp, o.threads) << "; " << FixedOrDash(total_s / 60.0)
     << " min in all. Raw runs: `" << o.out_dir << "/stress/<scenario>/seed_<n>/`. "
     << "Each scenario is `dock-front` with one disturbance at the worst severity at which it still docked in "
     << "exploratory runs; how the severities were chosen, and what happens one step further, is in docs/robustness.md "
     << "(\"Closed loop\").\n\n"
     << "| scenario | disturbance | docked | time to dock median / max [s] | docking attempts median / max | "
        "lost-marker time median / max [s] | estimation error median / p95 (worst run) [mm] | RMS e_y / e_z docking [mm] | thrust on a stale pose |\n"
     << "|---|---|---|---|---|---|---|---|---|\n";
  for (const StressRow& row : rows) md << StressTableRow(row);
  md << "\nOutcomes other than `docked` per run are in each run's summary.json; the plots of seed 1 are in its "
        "directory.\n";
  return md.str();
}

StressReport RunStressReport(const StressReportOptions& o, const ReportStamp& stamp) {
  std::string why;
  if (!o.IsValid(&why)) throw std::invalid_argument("StressReportOptions: " + why);
  const auto t_start = std::chrono::steady_clock::now();
  const std::vector<std::string> names = StressScenarios(o.scenarios_dir);
  std::vector<ReportJob> jobs;
  for (const auto& s : names)
    for (int k = 1; k <= o.seeds; ++k) jobs.push_back(MakeReportJob(s, k));
  ReportRunOptions ro = RunOptionsOf(o);
  const std::vector<RunSummary> summaries = RunReportJobs(jobs, ro);
  StressReport report;
  report.total_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  std::vector<StressRow> rows;
  for (const auto& name : names) {
    StressRow row;
    row.scenario = name;
    row.description = sim::LoadScenario(o.scenarios_dir + "/" + name + ".yaml").description;
    for (const RunSummary* s : SummariesWithKey(jobs, summaries, name)) row.runs.push_back(*s);
    rows.push_back(std::move(row));
  }
  report.markdown = FormatStressMarkdown(rows, o, stamp, report.total_s);
  return report;
}

}  // namespace stereodock::report
