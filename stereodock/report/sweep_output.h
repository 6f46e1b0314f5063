// A sweep's run and its files: the cells of a sweep file in their one order, the cells run
// on threads, and the files `stereodock sweep` writes (sweep.csv, sweep_poses.csv,
// sweep.md). One writer for a whole run, a shard's part of it and a merge of shards
// (report/sweep_shard.h), so that a merged campaign writes the same bytes as one process
// (docs/campaigns.md).
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "stereodock/report/sweep.h"

namespace stereodock::report {

/// One cell of a sweep: a disturbance at one severity (evaluated for every estimator).
struct SweepCell {
  std::size_t disturbance = 0;  ///< index into SweepConfig::disturbances
  std::size_t severity = 0;     ///< index into that disturbance's severities
};

/// Every cell of `config` in the order of the file: disturbances in turn, each severity in
/// turn. The cell's index in this list is its number in a campaign.
std::vector<SweepCell> SweepCells(const SweepConfig& config);

/// Evaluates `cells` on `threads` threads (each takes the next cell not started) and returns
/// their results in the order of `cells` (each cell's estimators in the config's order).
/// `progress`, when set, is called (under a lock) as each cell ends, with the cell's
/// position in `cells` and its results.
std::vector<std::vector<CellResult>> RunSweepCells(
    const SweepEvaluator& evaluator, const SweepConfig& config, const std::vector<SweepCell>& cells,
    int threads, const std::function<void(std::size_t, const std::vector<CellResult>&)>& progress = {});

/// What sweep.md's header says about the run besides the results.
struct SweepRunInfo {
  std::string config_path;       ///< the sweep file as named on the command line
  std::size_t cells_total = 0;   ///< cells of the sweep file
  std::size_t cells_here = 0;    ///< cells in these files (< cells_total for a shard)
  int shard_k = 0, shard_n = 0;  ///< this run's shard (0/0: not a shard)
  int merged_shards = 0;         ///< > 0: a merge of this many shards
  /// false: no measured time is written (time_ms empty, "–" in sweep.md, no wall time), so
  /// that the files depend on the sweep file and the code alone, byte for byte.
  bool timing = true;
  double wall_s = 0.0;  ///< the run's wall time (summed over the shards of a merge)
  int threads = 1;      ///< threads of the run (not written for a merge)
};

/// The files' text: sweep.csv, sweep_poses.csv, sweep.md. `results` in cell order.
struct SweepFiles {
  std::string csv, poses_csv, markdown;
};
SweepFiles FormatSweepFiles(const SweepRunInfo& info, const SweepConfig& config,
                            const std::vector<CellResult>& results);
/// Writes them into `dir` (which exists); errors name the file and `field`.
void WriteSweepFiles(const std::string& dir, const SweepFiles& files, const std::string& field = "--out");

}  // namespace stereodock::report
