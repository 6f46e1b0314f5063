// The stress report (`stereodock report --suite stress`, docs/stress.md; issue 4):
// closed-loop docking at the worst severity of each disturbance that still docks
// (scenarios/stress/, listed in scenarios/stress/README.md), some seeds each, and its
// Markdown table: one row per scenario. Not a suite file (docs/suites.md says why).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "stereodock/report/report_text.h"
#include "stereodock/report/run_summary.h"

namespace stereodock::report {

struct StressReportOptions {
  std::string scenarios_dir;  ///< its stress/ folder holds the scenarios
  std::string out_dir;        ///< the runs in out_dir/stress/<scenario>/seed_<k>/
  std::string doc_path;       ///< where the app writes the document (named in its text)
  int seeds = 20;             ///< seeds 1..seeds per scenario
  int threads = 2;
  /// Called with seed 1's run directory and a title (the app runs scripts/plot_run.py).
  std::function<void(const std::string& run_dir, const std::string& title)> plot;
  /// Called as each run ends, with a progress line.
  std::function<void(const std::string& line)> progress;

  bool IsValid(std::string* why) const;
};

/// The stress scenarios, "stress/NAME" for each scenarios_dir/stress/NAME.yaml, sorted.
/// Throws InputError (field --scenarios) when there is none.
std::vector<std::string> StressScenarios(const std::string& scenarios_dir);

/// One row of the table: a scenario, its description (the disturbance) and its runs.
struct StressRow {
  std::string scenario;  ///< "stress/NAME"
  std::string description;
  std::vector<RunSummary> runs;
};

/// The document: how it was made (`total_s` the time the runs took), then the table.
std::string FormatStressMarkdown(const std::vector<StressRow>& rows, const StressReportOptions& options,
                                 const ReportStamp& stamp, double total_s);

struct StressReport {
  std::string markdown;
  double total_s = 0.0;  ///< wall time of the runs
};

/// Runs every stress scenario at seeds 1..options.seeds and formats the document. Throws
/// InputError for a missing or bad scenario (before anything runs), std::invalid_argument
/// for options that are not valid.
StressReport RunStressReport(const StressReportOptions& options, const ReportStamp& stamp);

}  // namespace stereodock::report
