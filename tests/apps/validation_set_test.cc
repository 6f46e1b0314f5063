// The RM-GA on the independent validation set (POV-Ray pairs through a distorted, toed-in
// rig; docs/validation.md), through `stereodock validate` with a FIXED generation count so
// that the figures are reproducible. Finds the set at STEREODOCK_VALIDATION_DIR or
// ${source}/../shared/validation and skips when it is absent. It asserts only what the
// estimator does reliably today, with margin; the bounds are to be tightened as fixes land.
// No estimator constant is tuned to these cases.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <map>

#include "stereodock/report/validation.h"
#include "tests/apps/cli_runner.h"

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

TEST(ValidationSet, RmgaDetectsCleanAndTurbidPairsAccurately) {
  const std::string dir = ValidationDir();
  if (!fs::exists(fs::path(dir) / "truth.json"))
    GTEST_SKIP() << "no validation set at " << dir << " (set STEREODOCK_VALIDATION_DIR to its folder)";
  const std::string out = MakeTempDir("validation_set") + "/out";
  // 10 frames x 100 generations per pair from a cold start: a fifth of what 10 frames of
  // 33 ms give through this distorted rig since the colour codes are remapped into an ideal
  // view (~470 generations per frame, docs/benchmarks.md "Distorted cameras"; 30 were the
  // slow reference path's 27). Release: all 30 pairs. Under the sanitizers (several
  // times slower) only the two conditions asserted below.
  std::vector<std::string> args = {"validate", "--set", dir, "--generations", "100", "--frames", "10", "--out", out};
  if (Sanitized()) args.insert(args.end(), {"--condition", "clean", "--condition", "turbid"});
  const CliResult r = RunCli(args);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto lines = Lines(ReadText(out + "/validation.csv"));
  ASSERT_GE(lines.size(), 2u) << r.out << r.err;
  std::map<std::string, std::vector<Row>> by_condition;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const auto f = CsvFields(lines[i]);
    ASSERT_EQ(f.size(), 12u) << lines[i];
    by_condition[f[1]].push_back({f[0], f[3] == "1", f[5].empty() ? 1e9 : std::stod(f[5])});
  }
  // Measured with the estimator of 69c3020 (validate at 0e5a9a6; seed 1, the same at seeds
  // 2-4, and the same under ASan): clean 5/5 detected, median 0.42 mm, max 1.09 mm; turbid
  // 5/5, median 0.74 mm, max 0.79 mm. Over all 30 pairs 27 detected, no false lock
  // (> 20 mm), max error 6.44 mm (occlusion case_003). Runtime: Release 14-16 s wall for the
  // 30 pairs on a loaded 2-core machine; ASan + UBSan 23 s for the 10 pairs (91 s for 30).
  for (const char* condition : {"clean", "turbid"}) {
    ASSERT_EQ(by_condition[condition].size(), 5u) << condition;
    std::vector<double> errors;
    for (const Row& row : by_condition[condition]) {
      EXPECT_TRUE(row.detected) << condition << " " << row.id << " not detected\n" << r.err;
      errors.push_back(row.error_mm);
    }
    EXPECT_LT(report::Percentile(errors, 50.0), 1.5) << condition << "\n" << r.out;
    EXPECT_LT(report::Percentile(errors, 100.0), 3.0) << condition << "\n" << r.out;
  }
  // No detection of the set lands far from the truth (a false lock is what would steer
  // the vehicle wrong); under the sanitizers this covers the clean and turbid pairs only.
  for (const auto& [condition, rows] : by_condition)
    for (const Row& row : rows)
      EXPECT_FALSE(row.detected && row.error_mm > 20.0) << condition << " " << row.id << ": false lock, "
                                                        << row.error_mm << " mm";
}

}  // namespace
}  // namespace stereodock::testing
