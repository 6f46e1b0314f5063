// A sweep's cells, their run on threads, and the text of the files `stereodock sweep` writes.
#include "stereodock/report/sweep_output.h"

#include <cmath>
#include <filesystem>

#include "stereodock/io/file_util.h"
#include "stereodock/report/parallel_runs.h"

namespace stereodock::report {

std::vector<SweepCell> SweepCells(const SweepConfig& config) {
  std::vector<SweepCell> cells;
  for (std::size_t d = 0; d < config.disturbances.size(); ++d)
    for (std::size_t s = 0; s < config.disturbances[d].severities.size(); ++s) cells.push_back({d, s});
  return cells;
}

std::vector<std::vector<CellResult>> RunSweepCells(
    const SweepEvaluator& evaluator, const SweepConfig& config, const std::vector<SweepCell>& cells,
    int threads, const std::function<void(std::size_t, const std::vector<CellResult>&)>& progress) {
  std::vector<std::vector<CellResult>> results(cells.size());
  RunOnThreads(
      cells.size(), threads,
      [&](std::size_t i) {
        const DisturbanceSpec& spec = config.disturbances[cells[i].disturbance];
        results[i] = evaluator.Evaluate(spec, spec.severities[cells[i].severity]);
      },
      [&](std::size_t i) {
        if (progress) progress(i, results[i]);
      });
  return results;
}

namespace {

// "# Robustness sweep" and the line that names the sweep file, the rig and the run.
std::string MarkdownHeader(const SweepRunInfo& info, const SweepConfig& config) {
  std::string h = "# Robustness sweep\n\nConfig: `" + info.config_path + "`" +
                  (config.calibration.empty() ? std::string(" (default rig)") : ", rig `" + config.calibration + "`");
  if (info.shard_n > 0)
    h += ", shard " + std::to_string(info.shard_k) + "/" + std::to_string(info.shard_n) + ": " +
         std::to_string(info.cells_here) + " of " + std::to_string(info.cells_total) + " cells";
  else
    h += ", " + std::to_string(info.cells_total) + " cells";
  if (info.timing && info.merged_shards > 0)
    h += ", " + std::to_string(static_cast<int>(info.wall_s)) + " s wall summed over " +
         std::to_string(info.merged_shards) + " shards";
  else if (info.timing)
    h += ", " + std::to_string(static_cast<int>(info.wall_s)) + " s wall on " + std::to_string(info.threads) +
         " thread(s)";
  return h + ".\n\n";
}

}  // namespace

SweepFiles FormatSweepFiles(const SweepRunInfo& info, const SweepConfig& config,
                            const std::vector<CellResult>& results) {
  std::vector<CellResult> shown = results;
  if (!info.timing)
    for (auto& r : shown) r.time_ms = NAN;  // written as "" and "–"
  SweepFiles f;
  f.csv = SweepCsvHeader() + "\n";
  for (const auto& r : shown) f.csv += SweepCsvRow(r) + "\n";
  f.poses_csv = SweepPosesCsvHeader() + "\n";
  for (const auto& r : shown) f.poses_csv += SweepPosesCsvRows(r);
  f.markdown = MarkdownHeader(info, config) + SweepMarkdown(config, shown);
  return f;
}

void WriteSweepFiles(const std::string& dir, const SweepFiles& files, const std::string& field) {
  const std::filesystem::path out(dir);
  io::WriteFileBytes((out / "sweep.csv").string(), files.csv, field);
  io::WriteFileBytes((out / "sweep_poses.csv").string(), files.poses_csv, field);
  io::WriteFileBytes((out / "sweep.md").string(), files.markdown, field);
}

}  // namespace stereodock::report
