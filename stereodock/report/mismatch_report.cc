// The mismatch report (mismatch_report.h).
#include "stereodock/report/mismatch_report.h"

#include <algorithm>
#include <chrono>
#include <sstream>
#include <stdexcept>

#include "stereodock/geometry/pose.h"
#include "stereodock/report/order_statistics.h"
#include "stereodock/report/report_jobs.h"

namespace stereodock::report {

MismatchRunStats MismatchStats(const std::vector<sim::TelemetryRow>& rows) {
  MismatchRunStats st;
  std::vector<double> d[3], yaw;
  for (const auto& r : rows) {
    if (!r.pose_used) continue;
    const geometry::Vec3 e = r.est_H_T_M.translation() - r.true_H_T_M.translation();
    for (int k = 0; k < 3; ++k) d[k].push_back(1000 * e[k]);
    double dy = geometry::RollPitchYaw(r.est_H_T_M.rotation()).z() - geometry::RollPitchYaw(r.true_H_T_M.rotation()).z();
    yaw.push_back(std::remainder(dy, 2 * M_PI) * 180 / M_PI);
  }
  for (int k = 0; k < 3; ++k) st.bias_mm[k] = Median(d[k]);
  st.bias_yaw_deg = Median(yaw);
  std::vector<double> radial;
  for (const auto& r : rows)
    if (r.state == docking::DockingState::kDocked) radial.push_back(1000 * r.rod.radial_m);
  st.docked_radial_median_mm = Median(radial);
  st.docked_radial_max_mm = Max(radial);
  return st;
}

std::vector<std::string> MismatchScenarios() {
  return {"dock-front", "dock-front-mismatch", "dock-front-mismatch-pd", "dock-front-blob", "dock-front-blob-mismatch"};
}

bool MismatchReportOptions::IsValid(std::string* why) const {
  return CheckReportOptions(scenarios_dir, out_dir, seeds, threads, why);
}

namespace {

std::string F(double v, int digits = 1) { return FixedOrDash(v, digits); }

// "median (min…max)" of the runs' figures; "–" without any.
std::string MedianAndRange(const std::vector<double>& v) {
  if (v.empty()) return std::string("–");
  return F(Median(v)) + " (" + F(*std::min_element(v.begin(), v.end())) + "…" + F(Max(v)) + ")";
}

// The first table's row of one scenario.
std::string MismatchTableRow(const MismatchRows& scenario) {
  std::ostringstream md;
  std::vector<double> t, radial, radial_max, ry, rz, em, ep, bias[3], byaw;
  int ok = 0, collisions = 0;
  for (const MismatchRun& run : scenario.runs) {
    const RunSummary& r = run.summary;
    ok += r.outcome == "docked";
    if (r.outcome == "docked") t.push_back(r.time_to_dock_s);
    collisions += r.collisions;
    em.push_back(1000 * r.est_position_error_median_m);
    ep.push_back(1000 * r.est_position_error_p95_m);
    const MismatchRunStats& st = run.stats;
    if (std::isfinite(st.docked_radial_median_mm)) {
      radial.push_back(st.docked_radial_median_mm);
      radial_max.push_back(st.docked_radial_max_mm);
    }
    const auto [y, z] = DockingRmsMm(r);
    if (std::isfinite(y)) {
      ry.push_back(y);
      rz.push_back(z);
    }
    for (int k = 0; k < 3; ++k)
      if (std::isfinite(st.bias_mm[k])) bias[k].push_back(st.bias_mm[k]);
    if (std::isfinite(st.bias_yaw_deg)) byaw.push_back(st.bias_yaw_deg);
  }
  md << "| " << scenario.scenario << " | " << ok << "/" << scenario.runs.size() << " | " << F(Median(t)) << " / "
     << F(Max(t)) << " | " << F(Median(radial)) << " / " << F(Max(radial_max)) << " | " << F(Median(ry)) << " / " << F(Median(rz)) << " | "
     << F(Median(em), 2) << " / " << F(Max(ep)) << " | " << MedianAndRange(bias[0]) << " / " << MedianAndRange(bias[1])
     << " / " << MedianAndRange(bias[2]) << " | " << F(Median(byaw), 2) << " | " << collisions << " |\n";
  return md.str();
}

// The second table's rows of one scenario: its runs with a yaw bias under 0.2°, then the
// others (a NaN bias counts as small).
std::string YawBiasRows(const MismatchRows& scenario) {
  std::ostringstream md;
  for (const bool large : {false, true}) {
    std::vector<double> ry, att, t;
    for (const MismatchRun& run : scenario.runs) {
      const MismatchRunStats& st = run.stats;
      if ((std::abs(st.bias_yaw_deg) >= 0.2) != large) continue;
      const auto [y, z] = DockingRmsMm(run.summary);
      if (std::isfinite(y)) ry.push_back(y);
      att.push_back(run.summary.docking_attempts);
      if (run.summary.outcome == "docked") t.push_back(run.summary.time_to_dock_s);
    }
    if (att.empty()) continue;
    md << "| " << scenario.scenario << " | " << (large ? "≥ 0.2°" : "< 0.2°") << " | " << att.size() << " | "
       << F(Median(ry)) << " / " << F(Max(ry)) << " | " << F(Max(att), 0) << " | " << F(Max(t)) << " |\n";
  }
  return md.str();
}

}  // namespace

std::string FormatMismatchMarkdown(const std::vector<MismatchRows>& scenarios, const MismatchReportOptions& o,
                                   const ReportStamp& stamp, double total_s) {
  std::ostringstream md;
  md << "Written by `stereodock report --suite mismatch` (`build/release/bin/stereodock report --suite mismatch --seeds "
     << o.seeds << " --out " << o.out_dir << " --doc " << o.doc_path << "`), " << StampText(stamp, o.threads) << "; "
     << F(total_s / 60.0) << " min in all. Seeds 1–" << o.seeds << " replace the files' seeds; the directions of the marker's "
     << "sphere-centre errors follow the run's seed (no `mismatch.marker.seed`), so each run has another built marker. Errors are against the simulator's truth in the true H; "
     << "bias = median over the periods whose pose drove the thrusters of (estimate − truth), per run, then the median "
     << "(and the range) over runs. Rod offset: the rod tip's distance from the hole's axis in "
     << "the periods after docking (the 5 s hold; the hole leaves 27 mm; the paper's on/off sway law keeps cycling "
     << "there), per run median and max, then the median of the medians and the largest max over runs. RMS e_y / e_z: of the true error while docking, median over runs.\n\n"
     << "| scenario | docked | time to dock median / max [s] | rod offset from the hole axis, docked, median / max [mm] | "
        "RMS e_y / e_z docking [mm] | estimation error median / p95 (worst run) [mm] | "
        "bias x / y / z median (min…max) [mm] | bias yaw median [°] | collisions |\n"
     << "|---|---|---|---|---|---|---|---|---|\n";
  for (const MismatchRows& s : scenarios) md << MismatchTableRow(s);
  // The sway loop against the yaw bias: a yaw bias turns part of the surge into a push across
  // the marker's axis, which the on/off sway law answers with its limit cycle.
  md << "\nRuns by the size of their yaw bias (the median over the periods whose pose drove the thrusters):\n\n"
     << "| scenario | \\|bias yaw\\| | runs | RMS e_y docking median / max [mm] | docking attempts max | time to dock max [s] |\n"
     << "|---|---|---|---|---|---|\n";
  for (const MismatchRows& s : scenarios) md << YawBiasRows(s);
  md << "\nRaw runs: `" << o.out_dir << "/<scenario>/seed_<n>/` (telemetry.csv, events.log, summary.json; plots for seed 1).\n";
  return md.str();
}

MismatchReport RunMismatchReport(const MismatchReportOptions& o, const ReportStamp& stamp) {
  std::string why;
  if (!o.IsValid(&why)) throw std::invalid_argument("MismatchReportOptions: " + why);
  const auto t_start = std::chrono::steady_clock::now();
  const std::vector<std::string> names = MismatchScenarios();
  std::vector<ReportJob> jobs;
  for (const auto& s : names)
    for (int k = 1; k <= o.seeds; ++k) jobs.push_back(MakeReportJob(s, k));
  std::vector<MismatchRunStats> stats(jobs.size());
  ReportRunOptions ro = RunOptionsOf(o);
  ro.keep = [&](std::size_t i, const ScenarioRun& run) { stats[i] = MismatchStats(run.rows); };
  const std::vector<RunSummary> summaries = RunReportJobs(jobs, ro);
  MismatchReport report;
  report.total_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  std::vector<MismatchRows> scenarios;
  for (const auto& name : names) {
    MismatchRows rows;
    rows.scenario = name;
    for (std::size_t i : JobsWithKey(jobs, name)) rows.runs.push_back({summaries[i], stats[i]});
    scenarios.push_back(std::move(rows));
  }
  report.markdown = FormatMismatchMarkdown(scenarios, o, stamp, report.total_s);
  return report;
}

}  // namespace stereodock::report
