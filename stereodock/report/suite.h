// An experiment suite (`stereodock report --suite FILE`, docs/suites.md): scenarios ×
// variants × seeds of closed-loop runs, and the columns of the table that compares them.
// A variant is a name and `--set`-style overrides (dotted scenario paths, io/yaml_overrides.h),
// applied to the scenario's YAML before the strict scenario reader, so that they are checked
// like the file. The suite file is read as strictly as a scenario file: an unknown key, a
// wrong type or a value out of range is an InputError naming the suite file and the field.
// Its runs, CSV and Markdown are in suite_run.h; the columns' metrics in suite_metrics.h.
#pragma once

#include <string>
#include <vector>

#include "stereodock/io/yaml_overrides.h"
#include "stereodock/report/suite_metrics.h"

namespace stereodock::report {

/// One scenario of a suite: a shipped scenario (`dock-front`: SCENARIOS_DIR/dock-front.yaml;
/// `stress/bubbles-640`) or a file (a name ending in `.yaml`, relative to the suite file),
/// with optional overrides of its own.
struct SuiteScenario {
  std::string name;                        ///< label in the tables and the run directories
  std::string file;                        ///< the scenario as written in the suite
  std::string path;                        ///< the resolved scenario file
  std::vector<io::YamlOverride> overrides; ///< applied first (option "scenarios[i].set")
  int seeds = 0;                           ///< > 0: at most this many seeds in its cells
};

/// One variant: overrides applied to every scenario it runs on, after the scenario's own.
struct SuiteVariant {
  std::string name;
  std::vector<io::YamlOverride> overrides;  ///< option "variants[i].set"
  std::vector<std::string> scenarios;       ///< the scenario names it runs on (empty: all)
  int seeds = 0;                            ///< > 0: at most this many seeds in its cells
};

struct SuiteConfig {
  std::string name;         ///< the suite's name (default: the file's stem)
  std::string title;        ///< the Markdown heading (default: the name)
  std::string description;  ///< a paragraph under the heading
  int seeds = 1;            ///< seeds 1..seeds per cell, unless a scenario or variant caps it
  std::vector<SuiteScenario> scenarios;
  std::vector<SuiteVariant> variants;  ///< never empty: one variant "default" when none is given
  std::vector<MetricSpec> columns;
  bool plots = false;       ///< the plots of each cell's first seed (scripts/plot_run.py)
  /// The pages of docs/ whose figures this suite makes (`stereodock report --all --list`).
  std::vector<std::string> docs;
};

/// Reads a suite from `text`; `path` names it in errors and is the base of relative scenario
/// files; a shipped scenario name is looked up in `scenarios_dir`. Throws InputError(path,
/// field, reason); the scenario files themselves are checked when the suite is planned
/// (PlanSuite, suite_run.h).
SuiteConfig ParseSuite(const std::string& text, const std::string& path, const std::string& scenarios_dir);
/// Reads the suite file `path` (ParseSuite). Throws InputError.
SuiteConfig LoadSuite(const std::string& path, const std::string& scenarios_dir);

}  // namespace stereodock::report
