// The RM-GA on the independent validation set (POV-Ray pairs through a distorted, toed-in
// rig; docs/validation.md), through `stereodock validate` with a FIXED generation count so
// that the figures are reproducible. Finds the set at STEREODOCK_VALIDATION_DIR or
// ${source}/../shared/validation and skips when it is absent. It asserts only what the
// estimator must do (issue 16's targets, each with margin over what it measures,
// docs/validation.md). No estimator constant is tuned to these cases.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <map>

#include "stereodock/report/validation.h"
#include "tests/apps/cli_runner.h"
#include "stereodock_source_dir.h"

namespace stereodock::testing {
namespace {

namespace fs = std::filesystem;

std::string ValidationDir() {
  if (const char* env = std::getenv("STEREODOCK_VALIDATION_DIR"); env && *env) return env;
  return std::string(STEREODOCK_SOURCE_DIR) + "/../shared/validation";
}

struct Row {
  std::string id;
  bool detected = false;
  double error_mm = 0.0;
};

// The figures of one `validate` run, per condition.
std::map<std::string, std::vector<Row>> RunValidate(const std::string& dir, const std::vector<std::string>& extra,
                                                    std::string* log) {
  const std::string out = MakeTempDir("validation_set") + "/out";
  std::vector<std::string> args = {"validate", "--set", dir, "--out", out};
  args.insert(args.end(), extra.begin(), extra.end());
  const CliResult r = RunCli(args);
  *log = r.out + r.err;
  EXPECT_EQ(r.exit_code, 0) << r.err;
  std::map<std::string, std::vector<Row>> by_condition;
  const auto lines = Lines(ReadText(out + "/validation.csv"));
  EXPECT_GE(lines.size(), 2u) << *log;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const auto f = CsvFields(lines[i]);
    EXPECT_EQ(f.size(), 12u) << lines[i];
    if (f.size() != 12u) continue;
    by_condition[f[1]].push_back({f[0], f[3] == "1", f[5].empty() ? 1e9 : std::stod(f[5])});
  }
  return by_condition;
}

std::vector<double> Errors(const std::vector<Row>& rows) {
  std::vector<double> e;
  for (const Row& row : rows)
    if (row.detected) e.push_back(row.error_mm);
  return e;
}

// Issue 16's targets per condition: every pair detected; median and p95 position error, mm.
struct Target {
  const char* condition;
  double median_mm, p95_mm;
};
constexpr Target kTargets[] = {{"clean", 0.5, 1.0},   {"turbid", 1.0, 3.0},    {"mixed", 1.0, 3.0},
                               {"bubbles", 1e9, 3.0}, {"occlusion", 1e9, 5.0}, {"distractors", 1e9, 2.0}};

TEST(ValidationSet, RmgaMeetsTheTargetsInEveryCondition) {
  const std::string dir = ValidationDir();
  if (!fs::exists(fs::path(dir) / "truth.json"))
    GTEST_SKIP() << "no validation set at " << dir << " (set STEREODOCK_VALIDATION_DIR to its folder)";
  // 10 frames x 100 generations per pair from a cold start: a fifth of what 10 frames of
  // 33 ms give through this distorted rig since the colour codes are remapped into an ideal
  // view (~470 generations per frame, docs/benchmarks.md "Distorted cameras"). Release: all
  // 30 pairs. Under the sanitizers (several times slower) clean and turbid only.
  // Measured at c2e6b01 (docs/validation.md): 30 of 30 detected, no false lock; clean median
  // 0.42, p95 0.59 mm; turbid 0.31 / 0.39; mixed 0.41 / 0.55; bubbles p95 0.50; occlusion
  // p95 0.70; distractors p95 0.40 mm - the same at the 33 ms budget and seeds 1-3.
  std::vector<std::string> extra = {"--generations", "100", "--frames", "10"};
  if (Sanitized()) extra.insert(extra.end(), {"--condition", "clean", "--condition", "turbid"});
  std::string log;
  auto by_condition = RunValidate(dir, extra, &log);
  for (const Target& t : kTargets) {
    if (Sanitized() && std::string(t.condition) != "clean" && std::string(t.condition) != "turbid") continue;
    const auto& rows = by_condition[t.condition];
    ASSERT_EQ(rows.size(), 5u) << t.condition;
    for (const Row& row : rows) EXPECT_TRUE(row.detected) << t.condition << " " << row.id << " not detected\n" << log;
    const auto e = Errors(rows);
    EXPECT_LE(report::Percentile(e, 50.0), t.median_mm) << t.condition << "\n" << log;
    EXPECT_LE(report::Percentile(e, 95.0), t.p95_mm) << t.condition << "\n" << log;
  }
  // No detection of the set lands far from the truth (a false lock is what would steer
  // the vehicle wrong), the loose marker-coloured sphere of the distractors included.
  for (const auto& [condition, rows] : by_condition)
    for (const Row& row : rows)
      EXPECT_FALSE(row.detected && row.error_mm > 20.0) << condition << " " << row.id << ": false lock, "
                                                        << row.error_mm << " mm";
}

// The classical peer (docs/baseline.md) sees every clean pair, within 1.5 mm median, and the
// RM-GA's p95 is below the blob's in every condition (measured at c2e6b01: blob clean 5/5,
// median 0.34, p95 1.09 mm; occlusion 3 of 5; p95 0.68-1.84 mm against the RM-GA's
// 0.39-0.70). Release only: the comparison needs the RM-GA's full run.
TEST(ValidationSet, BlobSeesEveryCleanPairAndTheRmgaIsTighterEverywhere) {
  const std::string dir = ValidationDir();
  if (!fs::exists(fs::path(dir) / "truth.json"))
    GTEST_SKIP() << "no validation set at " << dir << " (set STEREODOCK_VALIDATION_DIR to its folder)";
  std::string log_blob, log_rmga;
  std::vector<std::string> blob_args = {"--estimator", "blob", "--frames", "3"};
  if (Sanitized()) blob_args.insert(blob_args.end(), {"--condition", "clean"});
  auto blob = RunValidate(dir, blob_args, &log_blob);
  ASSERT_EQ(blob["clean"].size(), 5u);
  for (const Row& row : blob["clean"]) EXPECT_TRUE(row.detected) << "blob: clean " << row.id << "\n" << log_blob;
  EXPECT_LE(report::Percentile(Errors(blob["clean"]), 50.0), 1.5) << log_blob;
  for (const auto& [condition, rows] : blob)
    for (const Row& row : rows) EXPECT_FALSE(row.detected && row.error_mm > 20.0) << "blob: false lock, " << row.id;
  if (Sanitized()) GTEST_SKIP() << "the comparison with the RM-GA: Release only";
  auto rmga = RunValidate(dir, {"--generations", "100", "--frames", "10"}, &log_rmga);
  for (const Target& t : kTargets) {
    const auto eb = Errors(blob[t.condition]), er = Errors(rmga[t.condition]);
    ASSERT_FALSE(eb.empty() || er.empty()) << t.condition;
    EXPECT_LT(report::Percentile(er, 95.0), report::Percentile(eb, 95.0)) << t.condition << "\n" << log_rmga << log_blob;
  }
}

}  // namespace
}  // namespace stereodock::testing
