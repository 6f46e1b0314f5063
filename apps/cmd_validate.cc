// `stereodock validate --set DIR`: one estimator on every stereo pair of a validation set with
// known truth (DIR/truth.json, calib.yaml, marker.yaml, <id>/left.png and right.png; layout and
// conventions in docs/validation.md; e.g. the independent set outside this repository at
// ../shared/validation). Each pair is fed as --frames frames of a still
// scene to a fresh estimator exactly as `stereodock estimate` feeds it (RunEstimation,
// apps/cli_common.h); the last frame's pose is scored against the truth (report/validation.h).
// Prints the per-condition table; with --out writes validation.csv and validation.md.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "apps/cli_common.h"
#include "apps/commands.h"
#include "stereodock/common/errors.h"
#include "stereodock/io/calibration_io.h"
#include "stereodock/io/file_util.h"
#include "stereodock/io/image_io.h"
#include "stereodock/io/marker_io.h"
#include "stereodock/io/validation_truth.h"
#include "stereodock/report/validation.h"

namespace stereodock::apps {

namespace fs = std::filesystem;

namespace {

struct ValidateArgs {
  std::string set;
  std::string out;
  std::string estimator = "rmga";
  EstimatorArgs est;  ///< --frames and the RM-GA's search options, as `estimate` has them
  double false_lock_mm = 20.0;
  std::vector<std::string> conditions;
  std::vector<const CLI::Option*> ga_only;
};

/// A validation set as read from its folder.
struct ValidationSet {
  fs::path dir;
  std::string truth_path;
  std::vector<io::ValidationCase> cases;  ///< all cases of truth.json, in its order
  geometry::StereoRig rig;
  marker::MarkerModel marker;
};

ValidationSet LoadSet(const std::string& dir) {
  if (!fs::is_directory(dir))
    throw InputError(dir, "--set",
                     "not a directory (a validation set: truth.json, calib.yaml, marker.yaml, <id>/left.png, right.png)");
  ValidationSet s;
  s.dir = fs::path(dir);
  s.truth_path = (s.dir / "truth.json").string();
  s.cases = WithOption("--set", [&] { return io::LoadValidationTruth(s.truth_path); });
  s.rig = WithOption("--set", [&] { return io::LoadStereoCalibration((s.dir / "calib.yaml").string()); });
  s.marker = WithOption("--set", [&] { return io::LoadMarker((s.dir / "marker.yaml").string()); });
  return s;
}

/// `names` without repeats, in order of first appearance.
std::vector<std::string> Unique(const std::vector<std::string>& names) {
  std::vector<std::string> out;
  for (const auto& n : names)
    if (std::find(out.begin(), out.end(), n) == out.end()) out.push_back(n);
  return out;
}

/// Conditions in order of first appearance in truth.json.
std::vector<std::string> Conditions(const std::vector<io::ValidationCase>& cases) {
  std::vector<std::string> all;
  for (const auto& c : cases) all.push_back(c.condition);
  return Unique(all);
}

/// Indices into set.cases of the cases to run: those of `wanted` (all when empty). Every
/// wanted condition must occur in the set, and every chosen case must have both images (a
/// listed case without its images is an error, not a case left out: the figures would
/// silently describe a smaller set).
std::vector<std::size_t> ChooseCases(const ValidationSet& set, const std::vector<std::string>& wanted) {
  const std::vector<std::string> present = Conditions(set.cases);
  for (const auto& w : wanted) {
    if (std::find(present.begin(), present.end(), w) != present.end()) continue;
    std::string list;
    for (const auto& p : present) list += (list.empty() ? "" : ", ") + p;
    throw InputError(set.truth_path, "--condition", "no case has condition '" + w + "' (the set has: " + list + ")");
  }
  std::vector<std::size_t> chosen;
  for (std::size_t i = 0; i < set.cases.size(); ++i) {
    const io::ValidationCase& c = set.cases[i];
    if (!wanted.empty() && std::find(wanted.begin(), wanted.end(), c.condition) == wanted.end()) continue;
    for (const char* image : {"left.png", "right.png"}) {
      const fs::path path = set.dir / c.id / image;
      if (!fs::is_regular_file(path))
        throw InputError(path.string(), "truth.json cases[" + std::to_string(i) + "].id",
                         "case '" + c.id + "' is listed but its image does not exist");
    }
    chosen.push_back(i);
  }
  return chosen;
}

/// The pair of case `i`; a whole-file error names the case as its field.
io::StereoPair LoadCasePair(const ValidationSet& set, std::size_t i) {
  const fs::path dir = set.dir / set.cases[i].id;
  try {
    return io::LoadStereoPair((dir / "left.png").string(), (dir / "right.png").string(), set.rig);
  } catch (const InputError& e) {
    if (!e.field().empty()) throw;
    throw InputError(e.file(), "truth.json cases[" + std::to_string(i) + "].id", e.reason());
  }
}

/// "30 frames of 33.0 ms", "30 frames x 300 generations", or the blob's frames (and the
/// cameras' tone curve where it is not linear).
std::string BudgetText(const ValidateArgs& a, estimation::EstimatorKind kind) {
  char text[160];
  const estimation::FrameBudget b = MakeBudget(a.est);
  if (kind == estimation::EstimatorKind::kBlob)
    std::snprintf(text, sizeof text, "%d frames (no search: each frame measured afresh)", a.est.frames);
  else if (b.generations > 0)
    std::snprintf(text, sizeof text, "%d frames x %d generations, seed %llu", a.est.frames, b.generations,
                  static_cast<unsigned long long>(a.est.seed));
  else
    std::snprintf(text, sizeof text, "%d frames of %.1f ms, seed %llu", a.est.frames, b.budget_s * 1e3,
                  static_cast<unsigned long long>(a.est.seed));
  if (kind != estimation::EstimatorKind::kBlob && a.est.camera_tone != "linear")
    return std::string(text) + ", camera tone " + a.est.camera_tone;
  return text;
}

void PrintCase(std::size_t k, std::size_t n, const report::ValidationCaseResult& r) {
  std::fprintf(stderr, "[%2zu/%zu] %-10s %-12s %-12s error %7.2f mm %6.2f deg  F %.3f  %4d gen  %s%s%s\n",
               k + 1, n, r.id.c_str(), r.condition.c_str(), r.detected ? "detected" : "NOT detected",
               r.error_mm, r.rotation_error_deg, r.fitness, r.generations, r.spheres_used.c_str(),
               r.spheres_used.empty() || r.note.empty() ? "" : "  ", r.note.c_str());
}

std::string MarkdownDocument(const ValidateArgs& a, estimation::EstimatorKind kind, std::size_t cases,
                             double wall_s, const std::vector<report::ValidationRow>& rows) {
  char wall[32];
  std::snprintf(wall, sizeof wall, "%.1f", wall_s);
  char lock[32];
  std::snprintf(lock, sizeof lock, "%g", a.false_lock_mm);
  std::string md = "# Validation: " + std::string(estimation::EstimatorKindName(kind)) + " on `" + a.set + "`\n\n";
  md += "Written by `stereodock validate` (`" + CommandLine() + "`), " + Today() + ", code at `" + SourceRevision() +
        "`, on " + CpuModel() + " (" + std::to_string(std::thread::hardware_concurrency()) + " cores); " + wall +
        " s.\n\n";
  md += std::to_string(cases) + " cases; each pair fed to a fresh estimator as " + BudgetText(a, kind) +
        ", the last frame counts (as `stereodock estimate` does). Position error |p_est − p_true| of H_T_M over the "
        "detected cases (median, p95, max; percentiles by linear interpolation), rotation error the angle of "
        "R_estᵀ R_true, median F over all cases. A false lock is a detection farther than " +
        std::string(lock) + " mm from the truth. Per case: `validation.csv`.\n\n";
  md += report::ValidationMarkdownTable(rows);
  return md;
}

int RunValidate(const ValidateArgs& a) {
  const estimation::EstimatorKind kind = estimation::ParseEstimatorKind(a.estimator);
  if (kind == estimation::EstimatorKind::kBlob) RejectGaOnlyOptions(a.ga_only);
  const ValidationSet set = LoadSet(a.set);
  const std::vector<std::size_t> chosen = ChooseCases(set, a.conditions);
  const fs::path out = a.out.empty() ? fs::path() : MakeOutputDir(a.out);

  // Every pair read before any runs: a bad image fails at once, with its one line alone.
  std::vector<io::StereoPair> pairs;
  for (std::size_t i : chosen) pairs.push_back(LoadCasePair(set, i));

  std::vector<report::ValidationCaseResult> results;
  const auto t0 = std::chrono::steady_clock::now();
  for (std::size_t k = 0; k < chosen.size(); ++k) {
    const io::ValidationCase& c = set.cases[chosen[k]];
    const Inputs in{set.rig, set.marker, std::move(pairs[k])};
    const EstimationRun run = RunEstimation(in, a.est, kind);
    results.push_back(report::EvaluateCase(c, run.last, set.marker));
    PrintCase(k, chosen.size(), results.back());
  }
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  report::ValidationOptions options;
  options.false_lock_mm = a.false_lock_mm;
  const std::vector<std::string> conditions = a.conditions.empty() ? Conditions(set.cases) : Unique(a.conditions);
  const std::vector<report::ValidationRow> rows = report::SummarizeValidation(results, conditions, options);
  std::printf("stereodock validate: %s on %zu cases of %s, %s; %.1f s\n", estimation::EstimatorKindName(kind),
              chosen.size(), a.set.c_str(), BudgetText(a, kind).c_str(), wall_s);
  std::cout << report::ValidationTextTable(rows);
  if (!out.empty()) {
    io::WriteFileBytes((out / "validation.csv").string(), report::ValidationCsv(results), "--out");
    io::WriteFileBytes((out / "validation.md").string(), MarkdownDocument(a, kind, chosen.size(), wall_s, rows),
                       "--out");
    std::cout << "wrote " << (out / "validation.csv").string() << " and " << (out / "validation.md").string()
              << "\n";
  }
  return 0;
}

}  // namespace

Command AddValidateCommand(CLI::App& app) {
  auto args = std::make_shared<ValidateArgs>();
  CLI::App* sub = app.add_subcommand(
      "validate",
      "Score an estimator on a validation set with known truth (truth.json, calib.yaml, marker.yaml, "
      "<id>/left.png, right.png; docs/validation.md). Exit 0 whatever the figures.");
  sub->add_option("--set", args->set, "the validation set's folder, e.g. ../shared/validation")
      ->required()
      ->type_name("DIR");
  sub->add_option("--estimator", args->estimator,
                  "rmga: the paper's RM-GA on the model fitness (+ refinement); blob: colour blobs, "
                  "triangulation and a rigid fit (docs/baseline.md)")
      ->check(CLI::IsMember({"rmga", "blob"}))
      ->capture_default_str();
  AddSearchOptions(sub, &args->est);
  args->ga_only = GaOnlyOptions(sub);
  sub->add_option("--false-lock-mm", args->false_lock_mm,
                  "a detection farther than this from the true position is a false lock, mm")
      ->check(CLI::Range(1e-3, 1e6))
      ->capture_default_str();
  sub->add_option("--condition", args->conditions, "run only the cases of these conditions (repeatable)")
      ->type_name("NAME");
  sub->add_option("--out", args->out, "write validation.csv (per case) and validation.md (the table) here")
      ->type_name("DIR");
  return {sub, [args] { return RunValidate(*args); }};
}

}  // namespace stereodock::apps
