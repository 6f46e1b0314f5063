// Shared pieces of the `stereodock` subcommands.
#include "apps/cli_common.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <ostream>
#include <stdexcept>

#include "stereodock/common/tone_curve.h"
#include "stereodock/estimation/refine_fields.h"
#include "stereodock/io/calibration_io.h"
#include "stereodock/io/field_yaml.h"
#include "stereodock/io/marker_io.h"
#include "stereodock/io/pose_io.h"

namespace stereodock::apps {

void AddEstimatorOptions(CLI::App* sub, EstimatorArgs* a) {
  sub->add_option("--calib", a->calib, "stereo calibration, OpenCV FileStorage YAML")
      ->required()
      ->type_name("FILE");
  sub->add_option("--marker", a->marker, "marker model YAML")->required()->type_name("FILE");
  sub->add_option("--left", a->left, "left image (PNG or JPEG, 8-bit colour)")
      ->required()
      ->type_name("FILE");
  sub->add_option("--right", a->right, "right image (PNG or JPEG, 8-bit colour)")
      ->required()
      ->type_name("FILE");
  AddSearchOptions(sub, a);
}

void AddSearchOptions(CLI::App* sub, EstimatorArgs* a) {
  sub->add_option("--frames", a->frames,
                  "feed the pair this many times as consecutive frames of a still scene")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  auto* gens = sub->add_option("--generations", a->generations,
                               "fixed RM-GA generations per frame (reproducible)")
                   ->check(CLI::Range(1, 1000000));
  auto* budget = sub->add_option("--budget-ms", a->budget_ms,
                                 "time budget per frame, ms (default 33, the 30 fps period)")
                     ->check(CLI::Range(0.01, 1.0e7));
  gens->excludes(budget);
  sub->add_option("--seed", a->seed, "seed of the RM-GA's random generator")->capture_default_str();
  sub->add_option("--dof", a->dof,
                  "searched degrees of freedom: 6 (x y z e1 e2 e3) or 4 (x y z yaw)")
      ->check(CLI::IsMember({4, 6}))
      ->capture_default_str();
  sub->add_flag("--no-refine", a->no_refine,
                "report the RM-GA's best alone, without the sphere-centre refinement");
  sub->add_option("--threads", a->threads, "threads evaluating a generation")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  sub->add_option("--camera-tone", a->camera_tone,
                  "both cameras' tone curve: linear, srgb, gamma (2.2) or gamma:G; the refinement's colour "
                  "edges decode the images to linear light with it (docs/fitness.md §4, 2a)")
      ->capture_default_str();
  sub->add_option("--refinement", a->refinement,
                  "a refinement option KEY=VALUE (repeatable; the keys of `estimator.refinement` in "
                  "docs/parameters.md, e.g. colour_edge_limb=true)")
      ->type_name("KEY=VALUE");
}

std::vector<const CLI::Option*> GaOnlyOptions(CLI::App* sub) {
  std::vector<const CLI::Option*> out;
  for (const char* name : {"--generations", "--budget-ms", "--seed", "--dof", "--no-refine", "--threads", "--camera-tone",
                           "--refinement"})
    out.push_back(sub->get_option(name));
  return out;
}

void RejectGaOnlyOptions(const std::vector<const CLI::Option*>& ga_only) {
  for (const CLI::Option* o : ga_only)
    if (o->count() > 0)
      throw InputError("", "--estimator blob",
                       o->get_name() + " applies to the RM-GA only (--estimator rmga)");
}

std::filesystem::path MakeOutputDir(const std::string& dir, const std::string& option) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir)) throw InputError(dir, option, "cannot create the output directory");
  return std::filesystem::path(dir);
}

std::ofstream OpenForWrite(const std::filesystem::path& path, const std::string& option) {
  std::ofstream f(path);
  if (!f) throw InputError(path.string(), option, "cannot write");
  return f;
}

Inputs LoadInputs(const EstimatorArgs& a) {
  Inputs in;
  in.rig = WithOption("--calib", [&] { return io::LoadStereoCalibration(a.calib); });
  in.marker = WithOption("--marker", [&] { return io::LoadMarker(a.marker); });
  // A whole-file error of either image: name the option of the file that failed.
  try {
    in.pair = io::LoadStereoPair(a.left, a.right, in.rig);
  } catch (const InputError& e) {
    if (!e.field().empty()) throw;
    throw InputError(e.file(), e.file() == a.left ? "--left" : "--right", e.reason());
  }
  return in;
}

estimation::EstimatorOptions MakeEstimatorOptions(const EstimatorArgs& a) {
  estimation::EstimatorOptions o;
  o.space.dof = a.dof == 4 ? estimation::SearchDof::kFour : estimation::SearchDof::kSix;
  o.refine_enabled = !a.no_refine;
  o.threads = a.threads;
  const auto tone = ParseToneResponse(a.camera_tone);
  if (!tone) throw InputError("", "--camera-tone", "'" + a.camera_tone + "' is not linear, srgb, gamma or gamma:G with G in 0.2..5");
  o.refine.camera_tone = {*tone, *tone};
  // Each KEY=VALUE read as the scenario's `estimator.refinement` map is (strict: key, type, range).
  const io::YamlReader reader("--refinement");
  for (const std::string& kv : a.refinement) {
    const std::size_t eq = kv.find('=');
    if (eq == std::string::npos || eq == 0) throw InputError("", "--refinement", "'" + kv + "' is not KEY=VALUE");
    const YAML::Node root = reader.LoadMap("refinement: {" + kv.substr(0, eq) + ": " + kv.substr(eq + 1) + "}");
    io::ReadSection(reader, root, "refinement", estimation::RefineFields(), &o.refine);
  }
  if (std::string why; !o.refine.IsValid(&why)) throw InputError("", "--refinement", why);
  return o;
}

estimation::FrameBudget MakeBudget(const EstimatorArgs& a) {
  if (a.generations > 0) return estimation::FrameBudget::Generations(a.generations);
  return estimation::FrameBudget::Seconds((a.budget_ms > 0.0 ? a.budget_ms : 33.0) * 1e-3);
}

EstimationRun RunEstimation(const Inputs& in, const EstimatorArgs& a, estimation::EstimatorKind kind) {
  EstimationRun run;
  run.estimator = std::make_unique<estimation::AnyEstimator>(estimation::AnyEstimator::Make(
      kind, in.rig, in.marker, MakeEstimatorOptions(a), estimation::BlobEstimatorOptions{}, a.seed));
  run.budget = MakeBudget(a);
  run.frames = a.frames;
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < a.frames; ++k) {
    run.last = run.estimator->ProcessFrame(in.pair.left, in.pair.right, run.budget);
    if (run.last.status != estimation::FrameStatus::kOk)
      throw std::runtime_error(std::string(estimation::EstimatorKindName(kind)) +
                               " estimator rejected frame " + std::to_string(k) + ": " +
                               run.last.message);
    run.generations_total += run.last.generations;
    run.evaluations_total += run.last.evaluations;
  }
  run.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return run;
}

nlohmann::ordered_json RunToJson(const EstimationRun& run, const EstimatorArgs& a) {
  nlohmann::ordered_json j = io::EstimateToJson(run.last);
  j["evaluations"] = run.evaluations_total;
  j["frames"] = run.frames;
  j["generations_total"] = run.generations_total;
  j["time_ms"] = run.time_s * 1e3;
  j["frame_time_ms"] = run.last.total_s * 1e3;
  j["seed"] = a.seed;
  j["dof"] = a.dof;
  return j;
}

void PrintRun(std::ostream& os, const EstimationRun& run, const EstimatorArgs& a) {
  const auto& e = run.last;
  // Rounded to the printed 0.01 first, so that -0.001 prints as 0.00, not -0.00.
  auto r2 = [](geometry::Vec3 v) {
    for (int i = 0; i < 3; ++i) v[i] = std::round(v[i] * 100.0) / 100.0 + 0.0;
    return v;
  };
  const geometry::Vec3 p = r2(e.H_T_M.translation() * 1e3);
  const geometry::Vec3 rpy = r2(geometry::RollPitchYaw(e.H_T_M.rotation()) * (180.0 / M_PI));
  const geometry::Vec3 pg = r2(e.ga_H_T_M.translation() * 1e3);
  const double threshold = run.estimator->detection_threshold();
  char line[256];
  auto put = [&](const char* fmt, auto... v) {
    std::snprintf(line, sizeof(line), fmt, v...);
    os << line << "\n";
  };
  if (run.budget.generations > 0) {
    put("stereodock estimate: %d frames of a still pair, %d generations/frame, seed %llu, %d-DoF",
        run.frames, run.budget.generations, static_cast<unsigned long long>(a.seed), a.dof);
  } else {
    put("stereodock estimate: %d frames of a still pair, budget %.1f ms/frame, seed %llu, %d-DoF",
        run.frames, run.budget.budget_s * 1e3, static_cast<unsigned long long>(a.seed), a.dof);
  }
  os << "marker pose H_T_M (marker frame M in vehicle frame H; x forward, y starboard, z down):\n";
  put("  position   x %9.2f mm   y %9.2f mm   z %9.2f mm", p.x(), p.y(), p.z());
  put("  rotation   roll %7.2f deg   pitch %7.2f deg   yaw %7.2f deg", rpy[0], rpy[1], rpy[2]);
  put("  fitness    %.4f  %s (threshold %.2f)", e.fitness,
      e.detected ? "detected" : "NOT detected: the pose is only the best guess", threshold);
  put("  refined    %s", e.refined ? "yes" : (a.no_refine ? "no (--no-refine)" : "no"));
  put("  RM-GA      best x %.2f y %.2f z %.2f mm, fitness %.4f", pg.x(), pg.y(), pg.z(),
      e.ga_fitness);
  put("             %d generations in the last frame, %d over %d frames, %ld evaluations",
      e.generations, run.generations_total, run.frames, run.evaluations_total);
  put("  time       %.1f ms for %d frames (last frame %.2f ms)", run.time_s * 1e3, run.frames,
      e.total_s * 1e3);
  if (!e.message.empty()) os << "  note       " << e.message << "\n";
}

std::string Today() {
  const std::time_t now = std::time(nullptr);
  char date[32];
  std::strftime(date, sizeof date, "%Y-%m-%d", std::gmtime(&now));
  return date;
}

std::string CpuModel() {
  std::ifstream f("/proc/cpuinfo");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  return "unknown CPU";
}

namespace {
std::string& RecordedCommandLine() {
  static std::string line;
  return line;
}

// `arg` as one /bin/sh word: as is when it holds no special character, else single-quoted.
std::string ShellWord(const std::string& arg) {
  const bool plain = !arg.empty() && arg.find_first_not_of(
                                         "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                         "0123456789_-./=:,+%@") == std::string::npos;
  if (plain) return arg;
  std::string word = "'";
  for (char c : arg) word += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return word + "'";
}
}  // namespace

void RecordCommandLine(int argc, char** argv) {
  std::string line;
  for (int i = 0; i < argc; ++i) {
    if (i > 0) line += ' ';
    line += ShellWord(argv[i]);
  }
  RecordedCommandLine() = line;
}

const std::string& CommandLine() { return RecordedCommandLine(); }

void RestoreCommandLine(const std::string& line) { RecordedCommandLine() = line; }

std::string OneLineMessage(std::string s) {
  for (char& c : s) {
    if (c == '\n' || c == '\r' || c == '\t') c = ' ';
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
  }
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

void AddSetOption(CLI::App* sub, std::vector<std::string>* sets) {
  sub->add_option("--set", *sets,
                  "override one scenario key as if the file said so (repeatable; later wins): KEY is its "
                  "dotted path as written in the file (controller.kp_surge_v_per_m, docking.no_progress_s), "
                  "VALUE YAML (0.4, true, pd, [0.1, 0.2], ~ for the default); checked like the file")
      ->type_name("KEY=VALUE")
      ->allow_extra_args(false);  // one assignment per --set: a positional argument after it stays one
}

std::string SetArguments(const std::vector<std::string>& sets) {
  std::string out;
  for (const auto& a : sets) {
    out += " --set ";
    out += ShellWord(a);
  }
  return out;
}

}  // namespace stereodock::apps
