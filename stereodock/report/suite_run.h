// A suite's runs and its files (`stereodock report --suite FILE`, docs/suites.md): every
// cell (scenario × variant) planned and its scenario checked before anything runs, the runs
// (cells × seeds) spread over threads, then one CSV row per run and one Markdown row per
// cell. The files depend on the suite, the options and the code only: the same suite and
// seeds give the same bytes, whatever the threads (no time is written in them).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "stereodock/io/yaml_overrides.h"
#include "stereodock/report/suite.h"
#include "stereodock/report/sweep_shard.h"
#include "stereodock/sim/scenario.h"

namespace stereodock::report {

struct SuiteOptions {
  /// > 0: replaces the suite's `seeds` (a scenario's or variant's `seeds` still caps its cells).
  int seeds = 0;
  /// `--set KEY=VALUE`: applied to every run, after the scenario's and the variant's own.
  std::vector<io::YamlOverride> overrides;
  int threads = 1;
  /// Shard K of N (suite_shard.h): only the runs numbered i in the plan's order (0-based) with
  /// i mod N = K - 1 run; 1/1 runs them all.
  ShardSpec shard;
  /// Not empty: each run's files (scenario.yaml, telemetry.csv, events.log, summary.json) in
  /// runs_dir/<scenario>/<variant>/seed_<k>/.
  std::string runs_dir;
  /// With runs_dir and the suite's `plots`: called for each cell's first seed with its run
  /// directory and a title (the app runs scripts/plot_run.py).
  std::function<void(const std::string& run_dir, const std::string& title)> plot;
  /// Called (under a lock) as each run ends, with a line such as "[3/8] dock-front pd seed 2: docked".
  std::function<void(const std::string& line)> progress;
};

/// One cell: a scenario under a variant, its scenario resolved (the overrides applied).
struct SuiteCell {
  std::size_t scenario = 0, variant = 0;  ///< indices into SuiteConfig's lists
  int seeds = 0;                          ///< seeds 1..seeds
  sim::Scenario resolved;
};

/// The cells in table order: each scenario in turn, each of its variants in turn (a variant
/// that lists scenarios runs on those only).
struct SuitePlan {
  std::vector<SuiteCell> cells;
  std::size_t runs = 0;  ///< the sum of the cells' seeds
};

/// Plans `config` (read from `suite_path`): loads every cell's scenario with its overrides.
/// Throws InputError: one naming the suite file and the field (`scenarios[1].file`,
/// `variants[0].set controller.kp_x`) when a suite entry is the cause, the scenario reader's
/// own for an error in a scenario file or a `--set` (field `--set KEY`).
SuitePlan PlanSuite(const SuiteConfig& config, const std::string& suite_path, const SuiteOptions& options);

/// One run's figures: per column of the suite, its value (NaN for a text column) and text
/// ("" for a number column).
struct SuiteRunResult {
  std::size_t cell = 0;
  std::uint64_t seed = 1;
  std::string outcome;
  std::vector<double> values;
  std::vector<std::string> texts;
};

/// The runs of `plan`, cell by cell, each cell's seeds in order (those of options.shard).
std::vector<SuiteRunResult> RunSuite(const SuiteConfig& config, const SuitePlan& plan, const SuiteOptions& options);

/// What the Markdown says about how it was made besides the results.
struct SuiteDocInfo {
  std::string suite_path;  ///< as named on the command line
  std::string command;     ///< the command that wrote it ("" : not written)
  std::string revision;    ///< the code's revision ("" : not written)
  std::vector<std::string> sets;  ///< the --set assignments, as given
};

/// The CSV: "scenario,variant,seed,outcome," then each column's name; one row per run.
std::string FormatSuiteCsv(const SuiteConfig& config, const SuitePlan& plan, const std::vector<SuiteRunResult>& runs);
/// The Markdown: the title, the description, how it was made, the table (one row per cell),
/// then the scenarios and variants with their overrides.
std::string FormatSuiteMarkdown(const SuiteConfig& config, const SuitePlan& plan, const std::vector<SuiteRunResult>& runs,
                                const SuiteDocInfo& info);

}  // namespace stereodock::report
