// The columns of a suite's table (report/suite.h, docs/suites.md): what each run gives
// (a metric: from its summary, its events, or a signal of its telemetry rows reduced over a
// time window and a set of states) and how a cell of the table sums up its runs (stats:
// median, max, ...). A figure that does not exist (no run docked, no row in the window) is
// NaN: "nan" in the CSV, "–" in the Markdown, never 0.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "stereodock/docking/docking_state_machine.h"
#include "stereodock/report/scenario_run.h"

namespace stereodock::report {

/// How a cell sums up the values of its runs (the NaN ones left out).
enum class SuiteStat {
  kMedian,
  kMean,
  kMin,
  kMax,
  kSum,
  kFraction,  ///< "k/n": the sum of the values (0 or 1 each) of the n runs
};

/// How a signal metric reduces the rows of one run (the NaN ones left out).
enum class RowReduce { kNone, kRms, kMaxAbs, kMax, kMin, kMean, kSum, kP99 };

/// What a metric needs besides its name.
enum class MetricKind {
  kRun,     ///< one number per run, from its summary or events
  kSignal,  ///< one number per row, reduced per run (`reduce`, window, states)
  kText,    ///< a text per run (cells list the runs' texts)
};

/// A metric of the table Metrics().
struct MetricInfo {
  const char* name;
  MetricKind kind;
  const char* label;      ///< column heading without stats and unit
  const char* unit;       ///< "" when none
  const char* doc;        ///< one line for docs/suites.md
  std::vector<SuiteStat> default_stats;
  int default_digits;
  bool needs_text;        ///< `text` is required (events, first_event_s, outcome_is)
  bool takes_window;      ///< `from_s`, `to_s` (and for signals `states`) are allowed
  /// A docking figure: its cells are "–" for a scenario in regulate mode.
  bool docking_only;
};

/// Every metric a suite column may name, in the order docs/suites.md lists them.
const std::vector<MetricInfo>& Metrics();
/// The metric `name`, or nullptr.
const MetricInfo* FindMetric(const std::string& name);

/// One column of a suite's table.
struct MetricSpec {
  std::string metric;  ///< a name of Metrics()
  std::string name;    ///< its CSV column (unique in the suite)
  std::string title;   ///< its Markdown heading
  std::vector<SuiteStat> stats;
  bool docked_runs_only = false;  ///< the stats over the docked runs only
  int digits = 1;
  RowReduce reduce = RowReduce::kNone;  ///< signals only
  double from_s = -INFINITY, to_s = INFINITY;  ///< rows (events) with from_s <= t <= to_s
  std::vector<docking::DockingState> states;  ///< signals: rows in these states (empty: any)
  std::string text;  ///< events, first_event_s: the text to find in "kind: text"; outcome_is: the outcome
};

const char* SuiteStatName(SuiteStat s);
const char* RowReduceName(RowReduce r);
/// The default CSV name and Markdown title of `spec` (whose other fields are set).
std::string DefaultMetricName(const MetricSpec& spec);
std::string DefaultMetricTitle(const MetricSpec& spec);

/// One run's value of the number metric `spec` (kRun, kSignal); NaN when it does not exist.
double RunValue(const MetricSpec& spec, const ScenarioRun& run);
/// One run's text of the text metric `spec` (kText).
std::string RunText(const MetricSpec& spec, const ScenarioRun& run);

/// The Markdown cell of `spec` over the runs of one cell: `values` one per run (seed order),
/// `docked` whether each docked. `regulation`: the cell's scenario regulates (docking
/// figures are "–").
std::string NumberCell(const MetricSpec& spec, const std::vector<double>& values, const std::vector<bool>& docked,
                       bool regulation);
/// The Markdown cell of a text metric: the runs' texts (" / " between runs), "–" when all are empty.
std::string TextCell(const std::vector<std::string>& texts);

}  // namespace stereodock::report
