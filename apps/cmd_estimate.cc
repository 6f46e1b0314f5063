// `stereodock estimate`: the pose of the marker in one stereo pair, fed as consecutive
// frames of a still scene to one estimator: the RM-GA PoseEstimator (default; so the GA
// converges as it would while tracking) or, with --estimator blob, the classical baseline
// BlobEstimator (docs/baseline.md). Prints the pose, or only the pose JSON (docs/files.md) with --json.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <stdexcept>

#include "apps/cli_common.h"
#include "apps/commands.h"
#include "stereodock/estimation/blob_estimator.h"
#include "stereodock/estimation/estimator_select.h"
#include "stereodock/io/image_io.h"
#include "stereodock/io/pose_io.h"
#include "stereodock/vision/overlay.h"

namespace stereodock::apps {

namespace {

struct EstimateArgs {
  EstimatorArgs est;
  std::string estimator = "rmga";
  std::string overlay;
  bool json = false;
  /// Options of the RM-GA only (rejected with --estimator blob).
  std::vector<const CLI::Option*> ga_only;
};

void WriteOverlay(const EstimateArgs& a, const Inputs& in, const estimation::FrameEstimate& e,
                  double outer_scale) {
  if (a.overlay.empty()) return;
  vision::OverlayOptions o;
  o.outer_scale = outer_scale;
  o.fitness = e.fitness;
  o.label = e.detected ? "detected" : "not detected";
  io::SaveImage(a.overlay,
                vision::DrawOverlay(in.rig, in.marker, in.pair.left, in.pair.right, e.H_T_M, o),
                "--overlay");
}

int RunRmga(const EstimateArgs& a) {
  const Inputs in = LoadInputs(a.est);
  const EstimationRun run = RunEstimation(in, a.est);
  WriteOverlay(a, in, run.last, run.estimator->fitness().options().outer_scale);
  // Not detecting the marker is a result (detected: false), not an error: exit 0.
  if (a.json) {
    nlohmann::ordered_json j = RunToJson(run, a.est);
    j["estimator"] = "rmga";
    std::cout << j.dump() << std::endl;
  } else {
    PrintRun(std::cout, run, a.est);
    if (!a.overlay.empty()) std::cout << "overlay    " << a.overlay << "\n";
  }
  return 0;
}

int RunBlob(const EstimateArgs& a) {
  RejectGaOnlyOptions(a.ga_only);
  const Inputs in = LoadInputs(a.est);
  const EstimationRun run = RunEstimation(in, a.est, estimation::EstimatorKind::kBlob);
  const estimation::FrameEstimate& last = run.last;
  const double time_s = run.time_s;
  WriteOverlay(a, in, last, run.estimator->fitness().options().outer_scale);
  if (a.json) {
    nlohmann::ordered_json j = io::EstimateToJson(last);
    // No GA ran: its fields would only repeat defaults.
    for (const char* key : {"ga_fitness", "ga_position_m", "ga_quaternion_wxyz"}) j.erase(key);
    j["estimator"] = "blob";
    j["frames"] = a.est.frames;
    j["time_ms"] = time_s * 1e3;
    j["frame_time_ms"] = last.total_s * 1e3;
    if (!last.detected) j["note"] = last.message;
    std::cout << j.dump() << std::endl;
    return 0;
  }
  auto r2 = [](geometry::Vec3 v) {
    for (int i = 0; i < 3; ++i) v[i] = std::round(v[i] * 100.0) / 100.0 + 0.0;
    return v;
  };
  const geometry::Vec3 p = r2(last.H_T_M.translation() * 1e3);
  const geometry::Vec3 rpy = r2(geometry::RollPitchYaw(last.H_T_M.rotation()) * (180.0 / M_PI));
  char line[256];
  auto put = [&](const char* fmt, auto... v) {
    std::snprintf(line, sizeof(line), fmt, v...);
    std::cout << line << "\n";
  };
  put("stereodock estimate --estimator blob: %d frames of a still pair", a.est.frames);
  std::cout << "marker pose H_T_M (marker frame M in vehicle frame H; x forward, y starboard, z down):\n";
  put("  position   x %9.2f mm   y %9.2f mm   z %9.2f mm", p.x(), p.y(), p.z());
  put("  rotation   roll %7.2f deg   pitch %7.2f deg   yaw %7.2f deg", rpy[0], rpy[1], rpy[2]);
  put("  fitness    %.4f  %s (threshold %.2f)", last.fitness,
      last.detected ? "detected" : "NOT detected: the pose is only the best guess",
      run.estimator->detection_threshold());
  put("  time       %.1f ms for %d frames (last frame %.2f ms)", time_s * 1e3, a.est.frames,
      last.total_s * 1e3);
  if (!last.message.empty()) std::cout << "  note       " << last.message << "\n";
  if (!a.overlay.empty()) std::cout << "overlay    " << a.overlay << "\n";
  return 0;
}

int RunEstimate(const EstimateArgs& a) {
  return estimation::ParseEstimatorKind(a.estimator) == estimation::EstimatorKind::kBlob
             ? RunBlob(a)
             : RunRmga(a);
}

}  // namespace

Command AddEstimateCommand(CLI::App& app) {
  auto args = std::make_shared<EstimateArgs>();
  CLI::App* sub = app.add_subcommand(
      "estimate",
      "Estimate the marker pose H_T_M in a stereo pair (RM-GA + refinement, or the blob "
      "baseline). Exit 0 also when the marker is not detected (\"detected\": false).");
  AddEstimatorOptions(sub, &args->est);
  sub->add_option("--estimator", args->estimator,
                  "rmga: the paper's RM-GA on the model fitness (+ refinement); blob: colour "
                  "blobs, triangulation and a rigid fit (docs/baseline.md)")
      ->check(CLI::IsMember({"rmga", "blob"}))
      ->capture_default_str();
  args->ga_only = GaOnlyOptions(sub);
  sub->add_option("--overlay", args->overlay,
                  "write the side-by-side overlay of the model at the estimated pose (PNG)")
      ->type_name("FILE");
  sub->add_flag("--json", args->json,
                "print only the pose JSON object on stdout (docs/files.md), nothing else");
  return {sub, [args] { return RunEstimate(*args); }};
}

}  // namespace stereodock::apps
