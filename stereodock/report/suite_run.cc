// A suite's plan, runs and files (suite_run.h).
#include "stereodock/report/suite_run.h"

#include <algorithm>
#include <filesystem>

#include "stereodock/common/errors.h"
#include "stereodock/geometry/stereo_rig.h"
#include "stereodock/io/file_util.h"
#include "stereodock/sim/scenario_io.h"
#include "stereodock/report/parallel_runs.h"
#include "stereodock/report/scenario_run.h"

namespace stereodock::report {

namespace {

namespace fs = std::filesystem;

bool StartsWith(const std::string& s, const std::string& prefix) { return s.compare(0, prefix.size(), prefix) == 0; }

// The cell's scenario, with an error caused by the suite's entries re-attributed to the suite file.
sim::Scenario LoadCellScenario(const SuiteConfig& config, std::size_t si, std::size_t vi, const std::string& suite_path,
                               const SuiteOptions& options) {
  const SuiteScenario& sc = config.scenarios[si];
  const SuiteVariant& v = config.variants[vi];
  std::vector<io::YamlOverride> overrides = sc.overrides;
  overrides.insert(overrides.end(), v.overrides.begin(), v.overrides.end());
  overrides.insert(overrides.end(), options.overrides.begin(), options.overrides.end());
  sim::Scenario s;
  try {
    s = sim::LoadScenario(sc.path, overrides);
  } catch (const InputError& e) {
    if (StartsWith(e.field(), "scenarios[") || StartsWith(e.field(), "variants["))
      throw InputError(suite_path, e.field(), "in scenario " + e.file() + ": " + e.reason());
    if (e.field().empty() && e.file() == sc.path)
      throw InputError(suite_path, "scenarios[" + std::to_string(si) + "]", "scenario " + sc.path + ": " + e.reason());
    throw;
  }
  if (std::string field, why; !s.mismatch.calibration.FitsRig(geometry::StereoRig::Default(), &field, &why))
    throw InputError(sc.path, "mismatch.calibration." + field, why + " (rig of the default calibration)");
  if (v.name != "default") s.name += "-" + v.name;
  return s;
}

bool Runs(const SuiteVariant& v, const std::string& scenario) {
  return v.scenarios.empty() || std::find(v.scenarios.begin(), v.scenarios.end(), scenario) != v.scenarios.end();
}

std::string RunDir(const SuiteOptions& o, const SuiteConfig& config, const SuiteCell& cell, std::uint64_t seed) {
  if (o.runs_dir.empty()) return "";
  return (fs::path(o.runs_dir) / config.scenarios[cell.scenario].name / config.variants[cell.variant].name /
          ("seed_" + std::to_string(seed)))
      .string();
}

// A CSV field: quoted when it holds a comma, a quote or a line break.
std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

// Markdown table text: a '|' would end the cell.
std::string MdCell(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '|') out += '\\';
    out += c == '\n' ? ' ' : c;
  }
  return out;
}

std::string OverridesText(const std::vector<io::YamlOverride>& overrides) {
  std::string out;
  for (const auto& o : overrides) out += (out.empty() ? "`" : ", `") + o.key + "=" + o.value_text + "`";
  return out.empty() ? "no overrides" : out;
}

}  // namespace

SuitePlan PlanSuite(const SuiteConfig& config, const std::string& suite_path, const SuiteOptions& options) {
  SuitePlan plan;
  const int seeds = options.seeds > 0 ? options.seeds : config.seeds;
  for (std::size_t si = 0; si < config.scenarios.size(); ++si) {
    for (std::size_t vi = 0; vi < config.variants.size(); ++vi) {
      if (!Runs(config.variants[vi], config.scenarios[si].name)) continue;
      SuiteCell cell;
      cell.scenario = si;
      cell.variant = vi;
      cell.seeds = seeds;
      if (config.scenarios[si].seeds > 0) cell.seeds = std::min(cell.seeds, config.scenarios[si].seeds);
      if (config.variants[vi].seeds > 0) cell.seeds = std::min(cell.seeds, config.variants[vi].seeds);
      cell.resolved = LoadCellScenario(config, si, vi, suite_path, options);
      plan.runs += static_cast<std::size_t>(cell.seeds);
      plan.cells.push_back(std::move(cell));
    }
  }
  if (plan.cells.empty()) throw InputError(suite_path, "variants", "no variant runs on any scenario");
  return plan;
}

std::vector<SuiteRunResult> RunSuite(const SuiteConfig& config, const SuitePlan& plan, const SuiteOptions& options) {
  std::vector<SuiteRunResult> runs;
  for (std::size_t c = 0; c < plan.cells.size(); ++c)
    for (int k = 1; k <= plan.cells[c].seeds; ++k) {
      SuiteRunResult r;
      r.cell = c;
      r.seed = static_cast<std::uint64_t>(k);
      runs.push_back(r);
    }
  if (options.shard.n > 1) {
    std::vector<SuiteRunResult> mine;
    for (std::size_t i : ShardCellIndices(options.shard, runs.size())) mine.push_back(runs[i]);
    runs = std::move(mine);
  }
  const geometry::StereoRig rig = geometry::StereoRig::Default();
  RunOnThreads(
      runs.size(), options.threads,
      [&](std::size_t i) {
        SuiteRunResult& r = runs[i];
        const SuiteCell& cell = plan.cells[r.cell];
        const sim::Scenario s = WithSeed(cell.resolved, r.seed);
        const std::string dir = RunDir(options, config, cell, r.seed);
        const ScenarioRun run = RunScenario(s, rig, dir);
        r.outcome = run.summary.outcome;
        for (const MetricSpec& m : config.columns) {
          const bool text = FindMetric(m.metric)->kind == MetricKind::kText;
          r.values.push_back(text ? NAN : RunValue(m, run));
          r.texts.push_back(text ? RunText(m, run) : std::string());
        }
        if (config.plots && options.plot && !dir.empty() && r.seed == 1) options.plot(dir, s.name);
      },
      [&](std::size_t i) {
        if (!options.progress) return;
        const SuiteRunResult& r = runs[i];
        const SuiteCell& cell = plan.cells[r.cell];
        std::string line = "[";
        line += std::to_string(i + 1) + "/" + std::to_string(runs.size()) + "] ";
        options.progress(line +
                         config.scenarios[cell.scenario].name + " " + config.variants[cell.variant].name + " seed " +
                         std::to_string(r.seed) + ": " + r.outcome);
      });
  return runs;
}

std::string FormatSuiteCsv(const SuiteConfig& config, const SuitePlan& plan, const std::vector<SuiteRunResult>& runs) {
  std::string csv = "scenario,variant,seed,outcome";
  for (const MetricSpec& m : config.columns) csv += "," + m.name;
  csv += "\n";
  for (const SuiteRunResult& r : runs) {
    const SuiteCell& cell = plan.cells[r.cell];
    csv += CsvField(config.scenarios[cell.scenario].name) + "," + CsvField(config.variants[cell.variant].name) + "," +
           std::to_string(r.seed) + "," + CsvField(r.outcome);
    for (std::size_t k = 0; k < config.columns.size(); ++k) {
      csv += ',';
      csv += FindMetric(config.columns[k].metric)->kind == MetricKind::kText ? CsvField(r.texts[k])
                                                                              : io::FormatDouble(r.values[k]);
    }
    csv += "\n";
  }
  return csv;
}

std::string FormatSuiteMarkdown(const SuiteConfig& config, const SuitePlan& plan, const std::vector<SuiteRunResult>& runs,
                                const SuiteDocInfo& info) {
  std::string md = "# " + config.title + "\n\n";
  if (!config.description.empty()) md += config.description + "\n\n";
  int min_seeds = plan.cells.front().seeds, max_seeds = min_seeds;
  for (const auto& c : plan.cells) {
    min_seeds = std::min(min_seeds, c.seeds);
    max_seeds = std::max(max_seeds, c.seeds);
  }
  md += "Suite `" + info.suite_path + "`: " + std::to_string(plan.cells.size()) + " cells (scenario × variant), seeds 1–" +
        (min_seeds == max_seeds ? std::to_string(max_seeds) : std::to_string(min_seeds) + "…" + std::to_string(max_seeds)) +
        " per cell, " + std::to_string(plan.runs) + " runs";
  if (!info.sets.empty()) {
    md += "; on every run";
    for (const auto& s : info.sets) md += " `--set " + s + "`";
  }
  if (!info.revision.empty()) md += "; code at `" + info.revision + "`";
  md += ".";
  if (!info.command.empty()) md += " Written by `" + info.command + "`.";
  md += "\n\n| scenario | variant |";
  std::string rule = "|---|---|";
  for (const MetricSpec& m : config.columns) {
    md += ' ';
    md += MdCell(m.title) + " |";
    rule += "---|";
  }
  md += "\n" + rule + "\n";
  std::size_t next = 0;
  for (std::size_t c = 0; c < plan.cells.size(); ++c) {
    const SuiteCell& cell = plan.cells[c];
    std::vector<const SuiteRunResult*> mine;
    for (; next < runs.size() && runs[next].cell == c; ++next) mine.push_back(&runs[next]);
    md += "| " + MdCell(config.scenarios[cell.scenario].name) + " | " + MdCell(config.variants[cell.variant].name) + " |";
    const bool regulation = cell.resolved.mode == sim::RunMode::kRegulate;
    for (std::size_t k = 0; k < config.columns.size(); ++k) {
      const MetricSpec& m = config.columns[k];
      std::vector<double> values;
      std::vector<bool> docked;
      std::vector<std::string> texts;
      for (const SuiteRunResult* r : mine) {
        values.push_back(r->values[k]);
        docked.push_back(r->outcome == "docked");
        texts.push_back(r->texts[k]);
      }
      const bool text = FindMetric(m.metric)->kind == MetricKind::kText;
      md += ' ';
      md += MdCell(text ? TextCell(texts) : NumberCell(m, values, docked, regulation)) + " |";
    }
    md += "\n";
  }
  md += "\nScenarios:\n\n";
  for (const auto& s : config.scenarios)
    md += "- " + s.name + ": `" + s.file + "`, " + OverridesText(s.overrides) + "\n";
  md += "\nVariants:\n\n";
  for (const auto& v : config.variants) md += "- " + v.name + ": " + OverridesText(v.overrides) + "\n";
  return md;
}

}  // namespace stereodock::report
