// The mismatch report (`stereodock report --suite mismatch`, docs/mismatch.md; issue 16):
// dock-front and the blob baseline's dock-front, each without and with the typical
// calibration and marker mismatch (scenarios/dock-front[-blob]-mismatch.yaml), and the
// RM-GA's with the damped sway law (dock-front-mismatch-pd), some seeds each; two tables:
// per scenario, and per scenario by the size of the runs' yaw bias. Not a suite file
// (docs/suites.md says why).
#pragma once

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "stereodock/report/report_text.h"
#include "stereodock/report/run_summary.h"
#include "stereodock/sim/telemetry.h"

namespace stereodock::report {

/// Per run: the estimation error per axis against the truth (signed, in the true H) over
/// the periods whose pose drove the thrusters, and where the rod ended up.
struct MismatchRunStats {
  double bias_mm[3] = {NAN, NAN, NAN};  ///< median of est − true, x y z
  double bias_yaw_deg = NAN;            ///< median of est − true yaw, wrapped to ±180°
  /// Rod tip from the hole axis while docked (the hold after docking): median and max, mm.
  double docked_radial_median_mm = NAN, docked_radial_max_mm = NAN;
};

/// The figures of one run's telemetry (NaN where no period counts).
MismatchRunStats MismatchStats(const std::vector<sim::TelemetryRow>& rows);

/// One run of the report: its summary and its bias figures.
struct MismatchRun {
  RunSummary summary;
  MismatchRunStats stats;
};

/// The scenarios of the report, in the tables' order.
std::vector<std::string> MismatchScenarios();

struct MismatchReportOptions {
  std::string scenarios_dir;
  std::string out_dir;   ///< the runs in out_dir/<scenario>/seed_<k>/
  std::string doc_path;  ///< where the app writes the document (named in its text)
  int seeds = 20;        ///< seeds 1..seeds per scenario
  int threads = 2;
  /// Called with seed 1's run directory and a title (the app runs scripts/plot_run.py).
  std::function<void(const std::string& run_dir, const std::string& title)> plot;
  /// Called as each run ends, with a progress line.
  std::function<void(const std::string& line)> progress;

  bool IsValid(std::string* why) const;
};

/// The runs of one scenario, in seed order.
struct MismatchRows {
  std::string scenario;
  std::vector<MismatchRun> runs;
};

/// The document: how it was made (`total_s` the time the runs took), the table per scenario,
/// then the table by the size of the yaw bias (< 0.2°, ≥ 0.2°; a group without runs has no row).
std::string FormatMismatchMarkdown(const std::vector<MismatchRows>& scenarios, const MismatchReportOptions& options,
                                   const ReportStamp& stamp, double total_s);

struct MismatchReport {
  std::string markdown;
  double total_s = 0.0;  ///< wall time of the runs
};

/// Runs every scenario at seeds 1..options.seeds and formats the document. Throws InputError
/// for a missing or bad scenario (before anything runs), std::invalid_argument for options
/// that are not valid.
MismatchReport RunMismatchReport(const MismatchReportOptions& options, const ReportStamp& stamp);

}  // namespace stereodock::report
