// A sweep run as shards and merged (issue 17 part 6, docs/campaigns.md). `--shard K/N` runs
// the cells whose number i (report/sweep_output.h, SweepCells) has i mod N = K - 1; a shard
// writes its part of the files plus a manifest (the sweep file's text and hash, the rig's
// hash, K, N, its cells, the binary's revision, timing on or off) and its cells' results
// without loss (JSON, doubles that read back exactly). The merge checks that the shards
// belong together (same sweep and rig, same N, every K once, same revision and timing) and
// writes the files of the whole sweep with the one writer, so they are byte-identical to a
// one-process run when timing is off. Results depend on the cell alone (seeded per cell and
// pose, a fixed generation budget), not on the process that ran it.
#pragma once

#include <string>
#include <vector>

#include "stereodock/report/sweep.h"
#include "stereodock/report/sweep_output.h"

namespace stereodock::report {

/// Shard K of N (1 <= K <= N).
struct ShardSpec {
  int k = 1, n = 1;
};

/// Reads "K/N" (whole numbers, 1 <= K <= N <= 100000). Anything else is
/// InputError(text, "--shard", reason).
ShardSpec ParseShardSpec(const std::string& text);

/// The cell numbers (indices into SweepCells) of shard K of N among `cells_total` cells,
/// ascending: i with i mod N = K - 1. Empty when N > cells_total and K > cells_total.
std::vector<std::size_t> ShardCellIndices(const ShardSpec& shard, std::size_t cells_total);

/// File names in a shard directory.
inline constexpr const char* kShardManifestFile = "shard_manifest.json";
inline constexpr const char* kShardCellsFile = "shard_cells.json";

/// What a shard writes besides the results, and what the merge checks.
struct SweepShardManifest {
  std::string sweep_path;         ///< the sweep file as named on the command line
  std::string sweep_text;         ///< its whole content
  std::string sweep_hash;         ///< FNV-1a 64 of the text, 16 hex digits
  std::string calibration_hash;   ///< FNV-1a 64 of the rig's calibration file; "" for the default rig
  ShardSpec shard;
  std::size_t cells_total = 0;
  std::vector<std::size_t> cells;  ///< this shard's cell numbers
  std::string revision;            ///< the binary's source revision
  /// The widest SIMD kernels this CPU ran ("sse2", "avx2", "avx512"): for the reader, not
  /// checked (the run-time dispatched kernels give the same bytes on every path).
  std::string cpu_simd;
  bool timing = true;
  double wall_s = 0.0;
  int threads = 1;
};

/// FNV-1a 64-bit hash of `bytes`, as 16 lowercase hex digits (a check that shards belong
/// together, not a cryptographic digest).
std::string Fnv1a64Hex(const std::string& bytes);

/// The manifest of shard `shard` of the sweep file `sweep_path` whose content is
/// `sweep_text` and parsed `config` (its rig's calibration file is read for the hash); the
/// run's figures (timing, wall_s, threads) are the caller's to fill.
SweepShardManifest MakeSweepShardManifest(const std::string& sweep_path, const std::string& sweep_text,
                                          const SweepConfig& config, const ShardSpec& shard,
                                          const std::string& revision);

/// Writes DIR/shard_manifest.json and DIR/shard_cells.json (`results[j]`: cell
/// manifest.cells[j]'s results).
void WriteSweepShard(const std::string& dir, const SweepShardManifest& manifest,
                     const std::vector<std::vector<CellResult>>& results);

/// A merge of shards: the sweep's config (from the manifests' text), what sweep.md says of
/// the run, and every cell's results in cell order.
struct MergedSweep {
  SweepConfig config;
  SweepRunInfo info;
  std::vector<CellResult> results;
};

/// Reads the shard directories `dirs` (any order) and checks that they belong together:
/// each has a readable manifest and cells file of this format; the same sweep text, rig,
/// N, revision and timing as the first; every K of 1..N exactly once; each shard's cells the
/// ones K/N selects, each with one result per estimator of the sweep. Any failure is an
/// InputError naming the directory's file and the field.
MergedSweep MergeSweepShards(const std::vector<std::string>& dirs);

}  // namespace stereodock::report
