// `stereodock sweep SWEEP.yaml --out DIR [--shard K/N]`: the robustness sweep (issue 4). Both
// estimators on rendered frames with known truth, per disturbance and severity
// (report/sweep.h); writes DIR/sweep.csv, sweep_poses.csv, sweep.md (report/sweep_output.h)
// and one PNG per disturbance (scripts/plot_sweep.py). With --shard, only that shard's cells
// and its manifest for `stereodock report --merge` (report/sweep_shard.h, docs/campaigns.md).
#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>

#include "apps/cli_common.h"
#include "apps/commands.h"
#include "apps/plot_script.h"
#include "stereodock/common/errors.h"
#include "stereodock/io/calibration_io.h"
#include "stereodock/io/file_util.h"
#include "stereodock/io/yaml_overrides.h"
#include "stereodock/report/sweep.h"
#include "stereodock/report/sweep_output.h"
#include "stereodock/report/sweep_shard.h"

namespace stereodock::apps {

namespace fs = std::filesystem;

namespace {

struct SweepArgs {
  std::string config;
  std::string out;
  std::string shard;  ///< "K/N", "" for the whole sweep
  int threads = 1;
  bool no_plots = false;
  bool no_timing = false;
  std::vector<std::string> sets;  ///< --set KEY=VALUE, as given
};

int RunSweep(const SweepArgs& a) {
  const bool sharded = !a.shard.empty();
  const report::ShardSpec shard = sharded ? report::ParseShardSpec(a.shard) : report::ShardSpec{};
  const std::vector<io::YamlOverride> overrides = io::ParseYamlOverrides(a.sets);
  // With --set the run's sweep is the file with the overrides: that text is what a shard's
  // manifest records, so shards of different overrides do not merge.
  const std::string file_text = io::ReadFileBytes(a.config);
  const report::SweepConfig config =
      report::ParseSweepFile(file_text, a.config, marker::MarkerModel::Default(), overrides);
  const std::string text = report::SweepTextWithOverrides(file_text, a.config, overrides);
  std::error_code ec;
  fs::create_directories(a.out, ec);
  if (ec) throw InputError(a.out, "--out", "cannot create the directory: " + ec.message());
  // The rig of the sweep file's `calibration` (path relative to the sweep file), else the default rig.
  const geometry::StereoRig rig =
      config.calibration.empty()
          ? geometry::StereoRig::Default()
          : WithOption("calibration", [&] { return io::LoadStereoCalibration(config.calibration); });
  report::CheckSweepFitsRig(config, rig, a.config);
  const report::SweepEvaluator evaluator(config, rig, world::DefaultWorld());

  const std::vector<report::SweepCell> all_cells = report::SweepCells(config);
  report::SweepShardManifest manifest;
  if (sharded) manifest = report::MakeSweepShardManifest(a.config, text, config, shard, SourceRevision());
  std::vector<report::SweepCell> cells;  // this run's: the shard's, or (shard 1/1) every cell
  for (std::size_t i : sharded ? manifest.cells : report::ShardCellIndices({1, 1}, all_cells.size()))
    cells.push_back(all_cells[i]);
  const auto t0 = std::chrono::steady_clock::now();
  const auto per_cell = report::RunSweepCells(
      evaluator, config, cells, a.threads, [&](std::size_t i, const std::vector<report::CellResult>& results) {
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const auto& spec = config.disturbances[cells[i].disturbance];
        std::cerr << "[" << i + 1 << "/" << cells.size() << ", " << static_cast<int>(wall) << " s] " << spec.name
                  << " " << io::FormatDouble(spec.severities[cells[i].severity]) << ":";
        for (const auto& r : results)
          std::cerr << "  " << estimation::EstimatorKindName(r.estimator) << " " << r.detected << "/" << r.poses
                    << " p95 " << r.pos_p95_mm << " mm";
        std::cerr << "\n";
      });
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  std::vector<report::CellResult> all;
  for (const auto& r : per_cell) all.insert(all.end(), r.begin(), r.end());
  report::SweepRunInfo info;
  info.config_path = a.config;
  info.cells_total = all_cells.size();
  info.cells_here = cells.size();
  info.shard_k = sharded ? shard.k : 0;
  info.shard_n = sharded ? shard.n : 0;
  info.timing = !a.no_timing;
  info.wall_s = wall;
  info.threads = a.threads;
  const fs::path out(a.out);
  report::WriteSweepFiles(a.out, report::FormatSweepFiles(info, config, all));
  if (sharded) {
    manifest.timing = info.timing;
    manifest.wall_s = info.timing ? wall : 0.0;
    manifest.threads = a.threads;
    report::WriteSweepShard(a.out, manifest, per_cell);
  }
  std::cout << "sweep: " << (sharded ? "shard " + a.shard + ", " : std::string()) << cells.size() << " of "
            << all_cells.size() << " cells x " << config.estimators.size() << " estimators, " << config.poses
            << " poses each, " << static_cast<int>(wall) << " s; wrote " << (out / "sweep.csv").string()
            << ", sweep_poses.csv and " << (out / "sweep.md").string()
            << (sharded ? std::string(" and the shard files ") + report::kShardManifestFile + ", " + report::kShardCellsFile
                        : std::string())
            << "\n";
  if (!a.no_plots && !sharded) {
    const std::string problem = RunPlotScript("plot_sweep.py", {(out / "sweep.csv").string(), out.string()});
    if (!problem.empty()) std::cerr << "warning: plots not written: " << problem << "\n";
  }
  return 0;
}

}  // namespace

Command AddSweepCommand(CLI::App& app) {
  auto args = std::make_shared<SweepArgs>();
  CLI::App* sub = app.add_subcommand("sweep", "robustness sweep of both estimators over disturbances (sweeps/*.yaml)");
  sub->add_option("config", args->config, "sweep file (YAML, see sweeps/default.yaml)")->required();
  sub->add_option("--out", args->out, "output directory (sweep.csv, sweep_poses.csv, sweep.md, PNG plots)")->required();
  sub->add_option("--threads", args->threads, "cells evaluated in parallel (times per frame then include contention)")
      ->check(CLI::Range(1, 64))->capture_default_str();
  sub->add_flag("--no-plots", args->no_plots, "skip the matplotlib plots (a shard never plots: the merge does)");
  sub->add_option("--shard", args->shard,
                  "run shard K of N only (cells i with i mod N = K-1) and write its manifest for "
                  "`stereodock report --merge` (docs/campaigns.md)");
  sub->add_option("--set", args->sets,
                  "KEY=VALUE: override a key of the sweep file (dotted path, e.g. poses=20 or "
                  "disturbances='[{kind: clean}]'), checked like the file; repeatable, later wins")
      ->type_name("KEY=VALUE")
      ->allow_extra_args(false);
  sub->add_flag("--no-timing", args->no_timing,
                "write no measured time (time_ms empty, no wall time): the files then depend on the sweep file "
                "and the code alone, byte for byte");
  return {sub, [args] { return RunSweep(*args); }};
}

}  // namespace stereodock::apps
