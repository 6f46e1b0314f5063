// A suite run as shards and merged (docs/suites.md "Shards", like a sweep's: docs/campaigns.md).
// `report --suite FILE --shard K/N` runs the runs whose number i in the plan's order (each
// cell in turn, its seeds in turn) has i mod N = K - 1, and writes their results without
// loss with a manifest (the suite file's text and hash, K, N, its runs, the seeds and --set
// options, the command the Markdown names, the binary's revision). The merge checks that
// the shards belong together and writes the suite's files with the one writer, so they are
// byte-identical to a one-process run: a run's results depend on its cell and seed alone.
#pragma once

#include <string>
#include <vector>

#include "stereodock/report/suite.h"
#include "stereodock/report/suite_run.h"
#include "stereodock/report/sweep_shard.h"

namespace stereodock::report {

/// The file a suite shard writes into its directory (its runs go to runs/ beside it).
inline constexpr const char* kSuiteShardFile = "suite_shard.json";

/// What a suite shard records besides its results, and what the merge checks.
struct SuiteShardManifest {
  std::string suite_path;  ///< the suite file as named on the command line
  std::string suite_text;  ///< its whole content
  std::string suite_hash;  ///< Fnv1a64Hex of the text
  /// ResolvedScenariosHash of the shard's plan: its scenario files and overrides as they were
  /// read, which the suite text alone does not fix.
  std::string scenarios_hash;
  ShardSpec shard;
  std::size_t runs_total = 0;     ///< the plan's runs
  std::vector<std::size_t> runs;  ///< this shard's run numbers (ShardCellIndices of runs_total)
  int seeds = 0;                  ///< SuiteOptions::seeds (0: the suite's own)
  std::vector<std::string> sets;  ///< the --set assignments, as given
  std::string command;            ///< SuiteDocInfo::command
  std::string revision;           ///< the binary's source revision
  double wall_s = 0.0;
  int threads = 1;
};

/// Fnv1a64Hex of every cell's resolved scenario (sim::FormatScenario), in the plan's order:
/// changes when a scenario file the suite names, or what a --set makes of it, changes.
std::string ResolvedScenariosHash(const SuitePlan& plan);

/// Writes DIR/suite_shard.json: the manifest and `results` (the shard's runs, in order).
/// Throws InputError naming the file when it cannot be written.
void WriteSuiteShard(const std::string& dir, const SuiteShardManifest& manifest,
                     const std::vector<SuiteRunResult>& results);

/// True when DIR holds a suite shard (suite_shard.json).
bool IsSuiteShardDir(const std::string& dir);

/// The merged shards: the suite (parsed from the manifests' text), its plan, every run's
/// results in the plan's order, and the first shard's manifest (for the Markdown's info).
struct MergedSuite {
  SuiteShardManifest manifest;
  SuiteConfig config;
  SuitePlan plan;
  std::vector<SuiteRunResult> runs;
};

/// Reads the shard directories `dirs` (any order) and checks that they belong together: the
/// same suite text, N, seeds, --set options, command and revision; every K of 1..N once; each
/// shard's runs the ones K/N selects; each result the plan's cell and seed of its number,
/// with one value per column. The suite is planned again (its scenarios read from
/// `scenarios_dir` and the suite file's folder, as they are now), which must give the
/// shards' number of runs and their scenarios (ResolvedScenariosHash: a scenario file edited
/// between the shards and the merge is an error). Any failure is an InputError naming the
/// shard's file and the field.
MergedSuite MergeSuiteShards(const std::vector<std::string>& dirs, const std::string& scenarios_dir);

}  // namespace stereodock::report
