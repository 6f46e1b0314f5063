// Shared pieces of the `stereodock` subcommands: the estimator options common to estimate,
// landscape and validate, loading the inputs with errors attributed to the option that
// named the file, running either estimator on a still pair, printing its result, and the
// stamp (revision, date, machine, command line) of the documents the commands write.
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iosfwd>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "stereodock/common/errors.h"
#include "stereodock/estimation/estimator_select.h"
#include "stereodock/estimation/pose_estimator.h"
#include "stereodock/geometry/stereo_rig.h"
#include "stereodock/io/image_io.h"
#include "stereodock/marker/marker_model.h"

namespace stereodock::apps {

/// Options of a still-pair estimation (estimate, landscape, validate).
struct EstimatorArgs {
  std::string calib, marker, left, right;
  int frames = 30;         ///< the pair is fed this many times, as a still scene
  int generations = 0;     ///< > 0: fixed GA generations per frame
  double budget_ms = 0.0;  ///< > 0: per-frame time budget, ms; default 33 ms
  std::uint64_t seed = 1;
  int dof = 6;
  bool no_refine = false;
  int threads = 1;
  /// Both cameras' tone curve (linear, srgb, gamma, gamma:G): the refinement's colour edges
  /// decode the images to linear light with it (RefineOptions::camera_tone).
  std::string camera_tone = "linear";
  /// Refinement options as KEY=VALUE (the table of docs/parameters.md "estimator.refinement"),
  /// applied after --camera-tone.
  std::vector<std::string> refinement;
};

/// Registers --calib --marker --left --right --frames --generations --budget-ms --seed
/// --dof --no-refine --threads --camera-tone --refinement on `sub`.
void AddEstimatorOptions(CLI::App* sub, EstimatorArgs* args);
/// Registers only the search options: --frames --generations --budget-ms --seed --dof
/// --no-refine --threads --camera-tone --refinement.
void AddSearchOptions(CLI::App* sub, EstimatorArgs* args);
/// The options of `sub` (registered by AddSearchOptions) that apply to the RM-GA only:
/// --generations --budget-ms --seed --dof --no-refine --threads --camera-tone --refinement.
std::vector<const CLI::Option*> GaOnlyOptions(CLI::App* sub);
/// Throws InputError(field "--estimator blob") when one of `ga_only` was given.
void RejectGaOnlyOptions(const std::vector<const CLI::Option*>& ga_only);

/// Runs `f`; an InputError without a field (a whole-file problem such as "file not found")
/// is re-thrown with `option` as its field, so that the message says which option named it.
template <class F>
auto WithOption(const std::string& option, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const InputError& e) {
    if (!e.field().empty()) throw;
    throw InputError(e.file(), option, e.reason());
  }
}

struct Inputs {
  geometry::StereoRig rig;
  marker::MarkerModel marker;
  io::StereoPair pair;
};

/// Creates the output directory `dir` (named by `option`, e.g. --out). Throws InputError
/// when it cannot be created.
std::filesystem::path MakeOutputDir(const std::string& dir, const std::string& option = "--out");
/// `path` opened for writing. Throws InputError naming it and `option` when it cannot be.
std::ofstream OpenForWrite(const std::filesystem::path& path, const std::string& option = "--out");

/// Loads calibration, marker and the stereo pair (in this order). Throws InputError.
Inputs LoadInputs(const EstimatorArgs& args);

/// An estimator run over `frames` copies of the pair.
struct EstimationRun {
  std::unique_ptr<estimation::AnyEstimator> estimator;
  estimation::FrameEstimate last;  ///< the result of the last frame
  estimation::FrameBudget budget;
  int frames = 0;
  int generations_total = 0;
  long evaluations_total = 0;
  double time_s = 0.0;  ///< wall time of all frames
};

/// The estimator options the arguments describe.
estimation::EstimatorOptions MakeEstimatorOptions(const EstimatorArgs& args);
estimation::FrameBudget MakeBudget(const EstimatorArgs& args);

/// Feeds the pair `args.frames` times to one fresh estimator of `kind` (the RM-GA seeded
/// with `args.seed`, each frame under MakeBudget(args); the blob baseline ignores seed and
/// budget). Throws std::runtime_error if the estimator rejects a frame (the inputs were
/// checked, so that would be a bug).
EstimationRun RunEstimation(const Inputs& inputs, const EstimatorArgs& args,
                            estimation::EstimatorKind kind = estimation::EstimatorKind::kRmga);

/// The pose JSON of the run (docs/files.md), with frames, generations_total, evaluations (all
/// frames), time_ms, seed, dof.
nlohmann::ordered_json RunToJson(const EstimationRun& run, const EstimatorArgs& args);

/// Human-readable result: pose in mm and deg, fitness, detection, GA statistics.
void PrintRun(std::ostream& os, const EstimationRun& run, const EstimatorArgs& args);

/// The source revision the binary was built from (`git describe --always --dirty`), written
/// at build time by cmake/write_revision.cmake, so that a document names the code that made it.
const char* SourceRevision();
/// Today's date, UTC, "YYYY-MM-DD".
std::string Today();
/// The CPU's model name from /proc/cpuinfo ("unknown CPU" elsewhere).
std::string CpuModel();
/// Keeps the process's command line (main() calls it once, before any command runs).
void RecordCommandLine(int argc, char** argv);
/// Sets what CommandLine() returns back to `line` (RunCommandLine, after a nested command).
void RestoreCommandLine(const std::string& line);
/// One printable line: newlines and tabs (e.g. from OpenCV messages) become spaces, other
/// control bytes (a parser quoting a binary file) become '?', trailing space is cut.
std::string OneLineMessage(std::string s);
/// The recorded command line, each argument that needs it single-quoted for /bin/sh.
const std::string& CommandLine();

/// Registers `--set KEY=VALUE` on `sub` (simulate, run): repeatable, one assignment per
/// occurrence, kept as given in `sets`; io::ParseYamlOverrides reads them and sim::LoadScenario
/// applies them (docs/scenarios.md "Overriding keys from the command line").
void AddSetOption(CLI::App* sub, std::vector<std::string>* sets);
/// " --set A --set B" for the assignments `sets`, each quoted for /bin/sh where needed; ""
/// without any (for the command lines the runs write).
std::string SetArguments(const std::vector<std::string>& sets);

}  // namespace stereodock::apps
