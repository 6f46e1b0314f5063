// `stereodock sweep SWEEP.yaml --out DIR`: the robustness sweep (issue 4). Both estimators on
// rendered frames with known truth, per disturbance and severity (report/sweep.h); writes
// DIR/sweep.csv, DIR/sweep.md and one PNG per disturbance (scripts/plot_sweep.py).
#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <mutex>
#include <thread>

#include "apps/cli_common.h"
#include "apps/commands.h"
#include "apps/plot_script.h"
#include "stereodock/common/errors.h"
#include "stereodock/io/calibration_io.h"
#include "stereodock/io/file_util.h"
#include "stereodock/report/sweep.h"

namespace stereodock::apps {

namespace fs = std::filesystem;

namespace {

struct SweepArgs {
  std::string config;
  std::string out;
  int threads = 1;
  bool no_plots = false;
};

int RunSweep(const SweepArgs& a) {
  const report::SweepConfig config = report::LoadSweepConfig(a.config);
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

  struct Job {
    const report::DisturbanceSpec* spec;
    double severity;
    std::vector<report::CellResult> results;
  };
  std::vector<Job> jobs;
  for (const auto& d : config.disturbances)
    for (double s : d.severities) jobs.push_back({&d, s, {}});
  std::atomic<std::size_t> next{0};
  std::mutex log_mutex;
  const auto t0 = std::chrono::steady_clock::now();
  auto work = [&] {
    for (std::size_t i = next++; i < jobs.size(); i = next++) {
      jobs[i].results = evaluator.Evaluate(*jobs[i].spec, jobs[i].severity);
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::lock_guard<std::mutex> lock(log_mutex);
      std::cerr << "[" << i + 1 << "/" << jobs.size() << ", " << static_cast<int>(wall) << " s] "
                << jobs[i].spec->name << " " << io::FormatDouble(jobs[i].severity) << ":";
      for (const auto& r : jobs[i].results)
        std::cerr << "  " << estimation::EstimatorKindName(r.estimator) << " " << r.detected << "/" << r.poses
                  << " p95 " << r.pos_p95_mm << " mm";
      std::cerr << "\n";
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < a.threads; ++t) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  std::vector<report::CellResult> all;
  for (const auto& j : jobs) all.insert(all.end(), j.results.begin(), j.results.end());
  const fs::path out(a.out);
  std::string csv = report::SweepCsvHeader() + "\n";
  for (const auto& r : all) csv += report::SweepCsvRow(r) + "\n";
  io::WriteFileBytes((out / "sweep.csv").string(), csv, "--out");
  std::string poses_csv = report::SweepPosesCsvHeader() + "\n";
  for (const auto& r : all) poses_csv += report::SweepPosesCsvRows(r);
  io::WriteFileBytes((out / "sweep_poses.csv").string(), poses_csv, "--out");
  std::string md = "# Robustness sweep\n\nConfig: `" + a.config + "`" +
                   (config.calibration.empty() ? std::string(" (default rig)") : ", rig `" + config.calibration + "`") +
                   ", " + std::to_string(jobs.size()) +
                   " cells, " + std::to_string(static_cast<int>(wall)) + " s wall on " +
                   std::to_string(a.threads) + " thread(s).\n\n" + report::SweepMarkdown(config, all);
  io::WriteFileBytes((out / "sweep.md").string(), md, "--out");
  std::cout << "sweep: " << jobs.size() << " cells x " << config.estimators.size() << " estimators, "
            << config.poses << " poses each, " << static_cast<int>(wall) << " s; wrote "
            << (out / "sweep.csv").string() << ", sweep_poses.csv and " << (out / "sweep.md").string() << "\n";
  if (!a.no_plots) {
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
  sub->add_flag("--no-plots", args->no_plots, "skip the matplotlib plots");
  return {sub, [args] { return RunSweep(*args); }};
}

}  // namespace stereodock::apps
