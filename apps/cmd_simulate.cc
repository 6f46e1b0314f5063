// `stereodock simulate SCENARIO.yaml --out DIR`: a headless closed-loop run that writes the
// resolved scenario, telemetry.csv (one row per control period, flushed as it goes), the
// events log, summary.json and the plots (scripts/plot_run.py) into DIR.
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <unistd.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "apps/cli_common.h"
#include "apps/commands.h"
#include "apps/plot_script.h"
#include "stereodock/common/errors.h"
#include "stereodock/io/calibration_io.h"
#include "stereodock/report/run_summary.h"
#include "stereodock/sim/closed_loop.h"
#include "stereodock/sim/scenario_io.h"
#include "stereodock/vision/overlay.h"

namespace stereodock::apps {

namespace {

std::atomic<bool> g_interrupted{false};
extern "C" void OnSigint(int) { g_interrupted = true; }

struct SimulateArgs {
  std::string scenario, out, calib, estimator, record;
  std::vector<std::string> sets;  ///< --set KEY=VALUE, as given
  long long seed = -1;
  int generations = 0;
  double budget_ms = 0.0;
  bool video = false;
  bool no_plots = false;
  bool quiet = false;
};

void Progress(const sim::ClosedLoop& loop, const sim::TelemetryRow& r, double duration) {
  const int width = 30;
  const double f = std::min(1.0, loop.time_s() / duration);
  const int n = static_cast<int>(f * width);
  std::fprintf(stderr, "\r[%.*s>%*s] %6.1f/%.0f s  %-9s F=%.2f  ", n, "==============================",
               width - n, "", loop.time_s(), duration, docking::DockingStateName(r.state), r.fitness);
  std::fflush(stderr);
}

}  // namespace

/// Runs a scenario and writes its outputs; returns the exit code (0 whatever the outcome:
/// a failed docking is a result, summarised in summary.json).
int RunSimulation(const SimulateArgs& a) {
  sim::Scenario s = sim::LoadScenario(a.scenario, io::ParseYamlOverrides(a.sets));
  if (a.seed >= 0) {
    s.seed = static_cast<std::uint64_t>(a.seed);
    s.disturbances.current.seed = s.seed * 7919 + 1;
  }
  if (!a.estimator.empty()) s.estimator.kind = estimation::ParseEstimatorKind(a.estimator);
  if (a.generations > 0) s.estimator.budget = estimation::FrameBudget::Generations(a.generations);
  if (a.budget_ms > 0) s.estimator.budget = estimation::FrameBudget::Seconds(1e-3 * a.budget_ms);
  const geometry::StereoRig rig = a.calib.empty()
                                      ? geometry::StereoRig::Default()
                                      : WithOption("--calib", [&] { return io::LoadStereoCalibration(a.calib); });
  if (std::string field, why; !s.mismatch.calibration.FitsRig(rig, &field, &why))
    throw InputError(a.scenario, "mismatch.calibration." + field, why + " (rig of " + (a.calib.empty() ? "the default calibration" : a.calib) + ")");
  namespace fs = std::filesystem;
  const fs::path out = MakeOutputDir(a.out);
  {
    std::ofstream f = OpenForWrite(out / "scenario.yaml");
    f << "# resolved scenario of this run (from " << a.scenario << SetArguments(a.sets) << ")\n"
      << sim::FormatScenario(s);
  }
  std::ofstream csv = OpenForWrite(out / "telemetry.csv");
  csv << sim::CsvHeader() << '\n' << std::flush;

  sim::ClosedLoop loop(s, rig);
  // --record: the images the estimator was given, as lossless PNG sequences that
  // `stereodock run` replays (a camera's missing image is a missing file).
  fs::path record;
  if (!a.record.empty() && s.estimator.budget.generations <= 0)
    throw InputError(a.record, "--record", "needs a fixed generation count (--generations): a replay has one frame per period");
  if (!a.record.empty()) {
    record = a.record;
    for (const char* side : {"left", "right"}) MakeOutputDir((record / side).string(), "--record");
    std::ofstream r(record / "README.txt");
    r << "Images of `stereodock simulate " << a.scenario << "` (seed " << s.seed << "), one pair per "
      << s.control_period_s << " s control period (" << 1.0 / s.control_period_s << " frames/s).\n"
      << "Replay: stereodock run --left " << (record / "left" / "%06d.png").string() << " --right "
      << (record / "right" / "%06d.png").string() << " --fps " << 1.0 / s.control_period_s << " --scenario "
      << a.scenario << SetArguments(a.sets) << " --seed " << s.seed << " --out DIR\n";
  }
  std::unique_ptr<cv::VideoWriter> video;
  if (a.video) {
    video = std::make_unique<cv::VideoWriter>((out / "video.mp4").string(), cv::VideoWriter::fourcc('m', 'p', '4', 'v'),
                                              30.0, cv::Size(2 * rig.width(), rig.height()));
    if (!video->isOpened()) {
      std::cerr << "warning: cannot open an MP4 writer (OpenCV videoio without a codec?); no video\n";
      video.reset();
    }
  }
  g_interrupted = false;
  auto previous = std::signal(SIGINT, OnSigint);
  const bool tty = !a.quiet && isatty(fileno(stderr));
  std::vector<sim::TelemetryRow> rows;
  const auto t0 = std::chrono::steady_clock::now();
  while (!loop.Finished()) {
    if (g_interrupted) {
      loop.Interrupt();
      break;
    }
    const sim::TelemetryRow& r = loop.Step();
    rows.push_back(r);
    csv << sim::FormatCsvRow(r) << '\n' << std::flush;  // readable up to the last period
    if (!record.empty() && r.fault != "estimator_busy") {
      char name[32];
      std::snprintf(name, sizeof name, "%06zu.png", rows.size() - 1);
      const char* side[2] = {"left", "right"};
      for (int c = 0; c < 2; ++c) {
        const cv::Mat& im = loop.last_images().image[c];
        const std::string path = (record / side[c] / name).string();
        // A camera that delivered nothing: an empty file (the replay reads it as a dropped image).
        const bool ok = im.empty() ? static_cast<bool>(std::ofstream(path))
                                   : cv::imwrite(path, im, {cv::IMWRITE_PNG_COMPRESSION, 1});
        if (!ok) throw InputError(path, "--record", "cannot write");
      }
    }
    if (video && !loop.last_images().image[0].empty() && !loop.last_images().image[1].empty()) {
      vision::OverlayOptions oo;
      oo.fitness = r.fitness;
      oo.label = docking::DockingStateName(r.state);
      // The estimate drawn with the estimator's own rig and marker: where it believes the spheres are.
      const cv::Mat frame = r.estimated ? vision::DrawOverlay(loop.estimator_rig(), loop.estimator_marker(),
                                                              loop.last_images().image[0], loop.last_images().image[1],
                                                              r.est_H_T_M, oo)
                                        : [&] {
                                            cv::Mat m;
                                            cv::hconcat(loop.last_images().image[0], loop.last_images().image[1], m);
                                            return m;
                                          }();
      video->write(frame);
    }
    if (tty && (rows.size() % 15 == 0 || loop.Finished())) Progress(loop, r, s.duration_s);
  }
  std::signal(SIGINT, previous);
  if (tty) std::fputc('\n', stderr);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  csv.close();
  if (video) video->release();
  {
    std::ofstream ev(out / "events.log");
    for (const auto& e : loop.events()) {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%9.3f", e.t_s);
      ev << buf << "  " << e.kind << ": " << e.text << '\n';
    }
  }
  const report::RunSummary summary =
      report::Summarize(s, rows, loop.events(), loop.outcome(), loop.state_machine().first_detection_time_s(), wall);
  {
    std::ofstream js(out / "summary.json");
    js << report::ToJson(summary).dump(2) << '\n';
  }
  std::cout << s.name << " (seed " << s.seed << "): " << summary.outcome;
  if (summary.time_to_dock_s >= 0) std::cout << " in " << summary.time_to_dock_s << " s from the first detection";
  std::cout << "; " << summary.sim_time_s << " s simulated in " << wall << " s (" << summary.sim_time_s / wall
            << "x real time); outputs in " << a.out << "\n";
  if (!a.no_plots) {
    const std::string problem = RunPlotScript("plot_run.py", {out.string(), "--title", s.name});
    if (!problem.empty()) std::cerr << "warning: plots not written: " << problem << "\n";
  }
  return 0;
}

Command AddSimulateCommand(CLI::App& app) {
  auto args = std::make_shared<SimulateArgs>();
  CLI::App* sub = app.add_subcommand("simulate", "run a closed-loop docking or regulation scenario headless");
  sub->add_option("scenario", args->scenario, "scenario YAML file (scenarios/*.yaml)")->required();
  sub->add_option("--out", args->out, "output directory (created)")->required();
  AddSetOption(sub, &args->sets);
  sub->add_option("--seed", args->seed, "override the scenario's seed (after --set)")->check(CLI::NonNegativeNumber);
  auto* gen = sub->add_option("--generations", args->generations, "fixed RM-GA generations per frame")
                  ->check(CLI::Range(1, 100000));
  auto* bud = sub->add_option("--budget-ms", args->budget_ms,
                              "time budget per frame, ms (the estimator's real compute time is charged "
                              "to the simulated clock)")
                  ->check(CLI::PositiveNumber);
  gen->excludes(bud);
  sub->add_option("--calib", args->calib, "stereo calibration (default: the built-in rig, as config/stereo_calib.yaml)");
  sub->add_option("--estimator", args->estimator, "override the scenario's estimator.kind")
      ->check(CLI::IsMember({"rmga", "blob"}));
  sub->add_flag("--video", args->video, "also write video.mp4 of both cameras with the estimate overlaid");
  sub->add_option("--record", args->record,
                  "also write the camera images as PNG sequences DIR/left/%06d.png, DIR/right/%06d.png "
                  "(replay them with `stereodock run`)");
  sub->add_flag("--no-plots", args->no_plots, "skip the PNG plots");
  sub->add_flag("--quiet", args->quiet, "no progress bar");
  return {sub, [args] { return RunSimulation(*args); }};
}

}  // namespace stereodock::apps
