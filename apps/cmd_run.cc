// `stereodock run --left SRC --right SRC --out DIR`: the docking loop on recorded stereo
// video or live cameras (runtime/camera_loop.h): the estimator, state machine and
// controller of the simulator, on real images, with the thruster voltages as output.
// Writes telemetry.csv (one row per frame, flushed), events.log, summary.json and the
// resolved configuration into DIR; --commands streams the voltages to a file or stdout.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>
#include <unistd.h>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "apps/cli_common.h"
#include "apps/commands.h"
#include "apps/plot_script.h"
#include "stereodock/common/errors.h"
#include "stereodock/io/calibration_io.h"
#include "stereodock/io/marker_io.h"
#include "stereodock/io/stereo_source.h"
#include "stereodock/pipeline/telemetry_csv.h"
#include "stereodock/report/run_summary.h"
#include "stereodock/runtime/camera_loop.h"
#include "stereodock/sim/scenario_io.h"
#include "stereodock/vision/overlay.h"

namespace stereodock::apps {

namespace {

std::atomic<bool> g_stop{false};
extern "C" void OnRunSigint(int) { g_stop = true; }

struct RunArgs {
  std::string left, right, sbs, calib, marker, scenario, out, commands, estimator;
  std::vector<std::string> sets;  ///< --set KEY=VALUE, as given
  double fps = 0.0;
  long first_index = 0;
  long max_frames = 0;
  long long seed = -1;
  int generations = 0;
  double budget_ms = 0.0;
  bool video = false;
  bool realtime = false;
  bool no_plots = false;
  bool quiet = false;
};

void Event(std::ofstream& ev, double t, const std::string& kind, const std::string& text) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%9.3f", t);
  ev << buf << "  " << kind << ": " << text << '\n' << std::flush;
}

// The scenario's estimator, controller and docking sections with the command line's
// overrides (the rest of a scenario describes the simulator and is not used here).
sim::Scenario RunScenario(const RunArgs& a) {
  const std::vector<io::YamlOverride> overrides = io::ParseYamlOverrides(a.sets);
  if (a.scenario.empty() && !overrides.empty())
    throw InputError(a.sets.front(), "--set", "needs --scenario FILE (the keys are a scenario file's)");
  sim::Scenario s = a.scenario.empty() ? sim::Scenario{} : sim::LoadScenario(a.scenario, overrides);
  if (a.seed >= 0) s.seed = static_cast<std::uint64_t>(a.seed);
  if (!a.estimator.empty()) s.estimator.kind = estimation::ParseEstimatorKind(a.estimator);
  if (a.generations > 0) s.estimator.budget = estimation::FrameBudget::Generations(a.generations);
  if (a.budget_ms > 0) s.estimator.budget = estimation::FrameBudget::Seconds(1e-3 * a.budget_ms);
  return s;
}

// The first images must match the calibration: a wrong recording or rig is fatal.
void CheckImageSizes(const RunArgs& a, const io::StereoFrame& f, const geometry::StereoRig& rig) {
  const std::string side[2] = {a.sbs.empty() ? a.left : a.sbs, a.sbs.empty() ? a.right : a.sbs};
  const cv::Mat* im[2] = {&f.left, &f.right};
  for (int c = 0; c < 2; ++c) {
    if (im[c]->empty()) continue;
    if (im[c]->cols != rig.width() || im[c]->rows != rig.height()) {
      std::ostringstream os;
      os << "image " << f.index << " is " << im[c]->cols << " x " << im[c]->rows << " px, the calibration's "
         << rig.width() << " x " << rig.height() << (a.sbs.empty() ? "" : " (each half)");
      throw InputError(side[c], a.sbs.empty() ? (c == 0 ? "--left" : "--right") : "--sbs", os.str());
    }
  }
}

// Replay at the recorded rate: sleeps until frame time t_s - t_first_s after `t0`; false
// when interrupted meanwhile.
bool WaitForReplayTime(std::chrono::steady_clock::time_point t0, double t_s, double t_first_s) {
  const auto due = t0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                            std::chrono::duration<double>(t_s - t_first_s));
  while (!g_stop && std::chrono::steady_clock::now() < due)
    std::this_thread::sleep_for(std::min<std::chrono::steady_clock::duration>(
        due - std::chrono::steady_clock::now(), std::chrono::milliseconds(20)));
  return !g_stop;
}

// The run's per-frame outputs: telemetry.csv, events.log (state changes, changes of the
// frame check, holds) and the command stream a vehicle driver reads (one line per frame,
// flushed).
class RunLog {
 public:
  RunLog(const RunArgs& a, const std::filesystem::path& out, const std::string& source)
      : csv_(OpenForWrite(out / "telemetry.csv")), ev_(OpenForWrite(out / "events.log")) {
    csv_ << pipeline::FrameCsv().Header() << '\n' << std::flush;
    Event(ev_, 0.0, "start", source);
    Event(ev_, 0.0, "start", "calibration: " + (a.calib.empty() ? std::string("the default rig of docs/parameters.md (no --calib)") : a.calib));
    if (a.commands == "-") {
      cmd_ = &std::cout;
    } else if (!a.commands.empty()) {
      cmd_file_ = OpenForWrite(a.commands, "--commands");
      cmd_ = &cmd_file_;
    }
    if (cmd_) *cmd_ << "t_s,state,pose_used,v_hl_v,v_hr_v,v_vert_v,v_lat_v" << std::endl;
  }

  void Write(const pipeline::FrameRow& r, const docking::DockingStateMachine& sm) {
    csv_ << pipeline::FrameCsv().Format(r) << '\n' << std::flush;
    if (cmd_) {
      const auto& v = r.thruster_v;
      *cmd_ << r.t_s << ',' << docking::DockingStateName(r.state) << ',' << int(r.pose_used) << ','
            << v.horizontal_left_v << ',' << v.horizontal_right_v << ',' << v.vertical_v << ',' << v.lateral_v
            << std::endl;
    }
    // Events: state changes, and changes of the frame check (not every bad frame).
    const std::string check = estimation::FrameCheckName(r.frame);
    if (check != last_check_ || (!r.problem.empty() && !r.estimated && check == "fresh"))
      Event(ev_, r.t_s, "frame", "frame " + std::to_string(r.index) + ": " + check +
                                     (r.problem.empty() ? std::string() : " (" + r.problem + ")"));
    last_check_ = check;
    const auto& tr = sm.transitions();
    for (; transitions_ < tr.size(); ++transitions_) {
      const docking::Transition& t = tr[transitions_];
      Event(ev_, t.time_s, "transition",
            std::string(docking::DockingStateName(t.from)) + " -> " + docking::DockingStateName(t.to) + ": " + t.cause);
      if (t.to == docking::DockingState::kDocked && docked_at_s_ < 0.0) docked_at_s_ = t.time_s;
      if (t.to == docking::DockingState::kAborted && abort_cause_.empty()) abort_cause_ = t.cause;
    }
    const auto& nt = sm.notes();
    for (; notes_ < nt.size(); ++notes_) Event(ev_, nt[notes_].time_s, "hold", nt[notes_].text);
  }

  void Outcome(double t_s, const std::string& text) { Event(ev_, t_s, "outcome", text); }
  double docked_at_s() const { return docked_at_s_; }
  const std::string& abort_cause() const { return abort_cause_; }

 private:
  std::ofstream csv_, ev_, cmd_file_;
  std::ostream* cmd_ = nullptr;
  std::size_t transitions_ = 0, notes_ = 0;
  std::string last_check_ = "fresh";
  double docked_at_s_ = -1.0;
  std::string abort_cause_;
};

// video.mp4 (--video): both images side by side, the model overlaid where a pose was estimated.
class RunVideo {
 public:
  RunVideo(const std::filesystem::path& path, double fps, const geometry::StereoRig& rig,
           const marker::MarkerModel& marker)
      : path_(path), fps_(fps), rig_(rig), marker_(marker) {}

  void Write(const io::StereoFrame& f, const pipeline::FrameRow& r) {
    if (!video_) {
      video_ = std::make_unique<cv::VideoWriter>(path_.string(), cv::VideoWriter::fourcc('m', 'p', '4', 'v'), fps_,
                                                 cv::Size(2 * rig_.width(), rig_.height()));
      if (!video_->isOpened()) std::cerr << "warning: cannot open an MP4 writer; no video\n";
    }
    if (!video_->isOpened() || f.left.empty() || f.right.empty() || f.left.size() != f.right.size() ||
        f.left.cols != rig_.width() || f.left.rows != rig_.height())
      return;
    vision::OverlayOptions oo;
    oo.fitness = r.fitness;
    oo.label = docking::DockingStateName(r.state);
    cv::Mat frame;
    if (r.estimated) {
      frame = vision::DrawOverlay(rig_, marker_, f.left, f.right, r.est_H_T_M, oo);
    } else {
      cv::hconcat(f.left, f.right, frame);
    }
    video_->write(frame);
  }
  void Close() {
    if (video_) video_->release();
  }

 private:
  std::filesystem::path path_;
  double fps_;
  const geometry::StereoRig& rig_;
  const marker::MarkerModel& marker_;
  std::unique_ptr<cv::VideoWriter> video_;
};

}  // namespace

int RunCameras(const RunArgs& a) {
  const sim::Scenario s = RunScenario(a);
  const geometry::StereoRig rig = a.calib.empty()
                                      ? geometry::StereoRig::Default()
                                      : WithOption("--calib", [&] { return io::LoadStereoCalibration(a.calib); });
  const marker::MarkerModel marker =
      a.marker.empty() ? s.world.marker : WithOption("--marker", [&] { return io::LoadMarker(a.marker); });

  io::StereoSourceOptions so;
  so.left = a.left;
  so.right = a.right;
  so.side_by_side = a.sbs;
  so.fps = a.fps;
  so.first_index = a.first_index;
  io::StereoSource source(so);

  runtime::CameraLoopOptions lo;
  lo.pipeline = sim::PipelineOptionsOf(s);  // as the simulator builds its step
  lo.live = source.live();
  lo.period_s = source.live() ? s.control_period_s : 1.0 / source.fps();
  runtime::CameraLoop loop(rig, marker, lo);

  namespace fs = std::filesystem;
  const fs::path out = MakeOutputDir(a.out);
  {
    std::ofstream f = OpenForWrite(out / "config.yaml");
    f << "# configuration of this run (" << (a.scenario.empty() ? std::string("built-in defaults") : a.scenario)
      << SetArguments(a.sets) << "); only estimator, controller, docking and mode are used on camera images\n"
      << "# source: " << source.Describe() << "\n"
      << sim::FormatScenario(s);
  }
  RunLog log(a, out, source.Describe());
  RunVideo video(out / "video.mp4", source.live() ? 30.0 : source.fps(), rig, marker);

  g_stop = false;
  auto previous = std::signal(SIGINT, OnRunSigint);
  const bool tty = !a.quiet && isatty(fileno(stderr));  // progress on stderr, commands on stdout
  // The summary's figures, frame by frame (a live run keeps no rows).
  report::FrameTally tally(lo.pipeline.docking.max_pose_age_s);
  long frames = 0;
  double t_first = 0.0, t_last = 0.0;
  bool size_checked = false;
  const auto t0 = std::chrono::steady_clock::now();
  io::StereoFrame f;
  bool interrupted = false;
  while (a.max_frames <= 0 || frames < a.max_frames) {
    if (g_stop) {
      interrupted = true;
      break;
    }
    if (!source.Next(&f)) break;
    if (a.realtime && !source.live()) {
      if (frames == 0) t_first = f.t_s;
      if (!WaitForReplayTime(t0, f.t_s, t_first)) {
        interrupted = true;
        break;
      }
    }
    if (!size_checked && (!f.left.empty() || !f.right.empty())) {
      CheckImageSizes(a, f, rig);
      size_checked = true;
    }
    const pipeline::FrameRow& r = loop.Process(f);
    if (frames == 0) t_first = r.t_s;
    t_last = r.t_s;
    ++frames;
    tally.Add(r, loop.last_period_s(), loop.state_machine().first_detection_time_s());
    log.Write(r, loop.state_machine());
    if (a.video) video.Write(f, r);
    if (tty && frames % 15 == 0) {
      std::fprintf(stderr, "\rframe %6ld  t %7.2f s  %-9s F=%.2f  ", r.index, r.t_s,
                   docking::DockingStateName(r.state), r.fitness);
      std::fflush(stderr);
    }
  }
  std::signal(SIGINT, previous);
  if (tty) std::fputc('\n', stderr);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  video.Close();
  const docking::DockingState final_state = loop.state_machine().state();
  const std::string outcome = interrupted ? "interrupted"
                              : final_state == docking::DockingState::kDocked ? "docked"
                              : final_state == docking::DockingState::kAborted ? "aborted"
                              : frames == 0 ? "no_frames"
                                            : "ended";
  log.Outcome(t_last, outcome + " after " + std::to_string(frames) + " frames");
  // The one run summary (report/run_summary.h), as `simulate` writes it; the truth fields null.
  report::CameraRunInfo info;
  info.scenario = s.name;
  info.seed = s.seed;
  info.outcome = outcome;
  info.source = source.Describe();
  info.live = source.live();
  info.first_detection_s = loop.state_machine().first_detection_time_s();
  info.docked_at_s = log.docked_at_s();
  info.abort_cause = log.abort_cause();
  info.first_t_s = t_first;
  info.last_t_s = t_last;
  info.wall_time_s = wall;
  info.final_state = final_state;
  const report::RunSummary summary = report::Summarize(info, tally);
  {
    std::ofstream sj(out / "summary.json");
    sj << report::ToJson(summary).dump(2) << '\n';
  }
  std::cerr << "run: " << outcome << ", " << frames << " frames (" << summary.frames_detected << " detected, "
            << summary.frames_pose_used
            << " with the pose used), final state " << docking::DockingStateName(final_state) << "; outputs in "
            << a.out << "\n";
  if (!a.no_plots && frames > 0) {
    const std::string problem = RunPlotScript("plot_run.py", {out.string()});
    if (!problem.empty()) std::cerr << "warning: plots not written: " << problem << "\n";
  }
  return 0;
}

Command AddRunCommand(CLI::App& app) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* sub = app.add_subcommand(
      "run",
      "run the docking loop (estimator, state machine, controller) on recorded stereo video or live cameras; "
      "writes the thruster voltages");
  auto* l = sub->add_option("--left", args->left,
                            "left stream: video file, image-sequence pattern (dir/left_%04d.png) or camera:N");
  auto* r = sub->add_option("--right", args->right, "right stream, as --left");
  auto* sbs = sub->add_option("--sbs", args->sbs, "one side-by-side stream (left half | right half) instead");
  sbs->excludes(l)->excludes(r);
  sub->add_option("--out", args->out, "output directory (created)")->required();
  sub->add_option("--calib", args->calib, "stereo calibration, OpenCV FileStorage YAML (default: the built-in rig, as config/stereo_calib.yaml)");
  sub->add_option("--marker", args->marker, "marker model YAML (default: the scenario's marker)");
  sub->add_option("--scenario", args->scenario,
                  "scenario YAML whose estimator, controller, docking and mode are used (default: built-in)");
  AddSetOption(sub, &args->sets);
  sub->add_option("--fps", args->fps, "recordings: frame rate (default: the video's; sequences 30)")
      ->check(CLI::Range(0.1, 1000.0));
  sub->add_option("--first-index", args->first_index, "image sequences: number of the first image")
      ->check(CLI::Range(0L, 1000000000L));
  sub->add_option("--max-frames", args->max_frames, "stop after this many frames")->check(CLI::PositiveNumber);
  sub->add_option("--seed", args->seed, "RM-GA seed (default: the scenario's)")->check(CLI::NonNegativeNumber);
  auto* gen = sub->add_option("--generations", args->generations, "fixed RM-GA generations per frame")
                  ->check(CLI::Range(1, 100000));
  auto* bud = sub->add_option("--budget-ms", args->budget_ms, "time budget per frame, ms")->check(CLI::PositiveNumber);
  gen->excludes(bud);
  sub->add_option("--estimator", args->estimator, "rmga or blob (default: the scenario's)")
      ->check(CLI::IsMember({"rmga", "blob"}));
  sub->add_option("--commands", args->commands,
                  "also stream t, state and the four thruster voltages per frame as CSV to FILE (- for stdout)");
  sub->add_flag("--video", args->video, "write video.mp4 of both views with the estimate overlaid");
  sub->add_flag("--realtime", args->realtime,
                "recordings: replay at the recorded frame rate instead of as fast as possible");
  sub->add_flag("--no-plots", args->no_plots, "skip the PNG plots (scripts/plot_run.py)");
  sub->add_flag("--quiet", args->quiet, "no progress line");
  return {sub, [args] { return RunCameras(*args); }};
}

}  // namespace stereodock::apps
