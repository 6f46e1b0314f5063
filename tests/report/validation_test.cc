// Validation statistics (report/validation.h) on hand-made case lists: the linear-interpolation
// percentile (score.py's), per-condition rows (detection rate, false locks, errors over the
// detected cases only, fitness over all), empty conditions as NaN / "—", the per-case error
// split along and across the viewing direction, and the CSV read back by Python's csv module.
#include "stereodock/report/validation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <random>

#include "stereodock/geometry/pose.h"
#include "tests/test_util.h"

namespace stereodock::report {
namespace {

using geometry::Vec3;

ValidationCaseResult Case(const std::string& condition, bool detected, double error_mm, double fitness = 0.9,
                          double rotation_deg = 1.0) {
  ValidationCaseResult r;
  r.id = "case_" + condition + std::to_string(static_cast<int>(error_mm * 10));
  r.condition = condition;
  r.detected = detected;
  r.error_mm = error_mm;
  r.rotation_error_deg = rotation_deg;
  r.fitness = fitness;
  return r;
}

TEST(ValidationPercentile, InterpolatesLinearlyBetweenRanks) {
  EXPECT_TRUE(std::isnan(Percentile({}, 50.0)));
  EXPECT_DOUBLE_EQ(Percentile({7.0}, 95.0), 7.0);
  // Unsorted input; n = 4: k = 3 p / 100.
  const std::vector<double> v = {4.0, 1.0, 3.0, 2.0};
  EXPECT_DOUBLE_EQ(Percentile(v, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(Percentile(v, 50.0), 2.5);   // k = 1.5
  EXPECT_DOUBLE_EQ(Percentile(v, 95.0), 3.85);  // k = 2.85: 3 + 0.85
  EXPECT_DOUBLE_EQ(Percentile(v, 100.0), 4.0);
  // n = 5 (a condition of the validation set): the median is the middle value, p95 lies
  // 80 % of the way from the 4th to the 5th.
  EXPECT_DOUBLE_EQ(Percentile({0.4, 0.8, 0.2, 1.0, 0.6}, 50.0), 0.6);
  EXPECT_NEAR(Percentile({0.4, 0.8, 0.2, 1.0, 0.6}, 95.0), 0.8 + 0.8 * 0.2, 1e-15);
}

TEST(ValidationPercentile, IsMonotoneAndBoundedOnRandomLists) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> value(-5.0, 5.0);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<double> v(1 + rng() % 9);
    for (double& x : v) x = value(rng);
    const double lo = *std::min_element(v.begin(), v.end()), hi = *std::max_element(v.begin(), v.end());
    double last = lo;
    for (double p = 0.0; p <= 100.0; p += 2.5) {
      const double q = Percentile(v, p);
      EXPECT_GE(q, last - 1e-12);
      EXPECT_LE(q, hi + 1e-12);
      last = q;
    }
    EXPECT_EQ(Percentile(v, 0.0), lo);
    EXPECT_EQ(Percentile(v, 100.0), hi);
  }
}

TEST(ValidationSummary, RowsPerConditionThenOverall) {
  const std::vector<ValidationCaseResult> cases = {
      Case("clean", true, 1.0, 0.95), Case("clean", true, 3.0, 0.90), Case("clean", false, 80.0, 0.30),
      Case("bubbles", true, 25.0, 0.60),  // a false lock (> 20 mm)
      Case("bubbles", true, 20.0, 0.70),  // exactly 20 mm: not farther, not a false lock
      Case("bubbles", false, 300.0, 0.10),  // far but not detected: a miss, not a false lock
  };
  const auto rows = SummarizeValidation(cases, {"clean", "bubbles"}, ValidationOptions{});
  ASSERT_EQ(rows.size(), 3u);
  const ValidationRow& clean = rows[0];
  EXPECT_EQ(clean.condition, "clean");
  EXPECT_EQ(clean.cases, 3);
  EXPECT_EQ(clean.detected, 2);
  EXPECT_DOUBLE_EQ(clean.detection_rate, 2.0 / 3.0);
  EXPECT_EQ(clean.false_locks, 0);
  EXPECT_DOUBLE_EQ(clean.error_median_mm, 2.0);       // detected only: {1, 3}
  EXPECT_DOUBLE_EQ(clean.error_p95_mm, 1.0 + 0.95 * 2.0);
  EXPECT_DOUBLE_EQ(clean.error_max_mm, 3.0);          // the undetected 80 mm left out
  EXPECT_DOUBLE_EQ(clean.fitness_median, 0.90);       // all three cases
  const ValidationRow& bubbles = rows[1];
  EXPECT_EQ(bubbles.false_locks, 1);
  EXPECT_DOUBLE_EQ(bubbles.error_max_mm, 25.0);       // false locks count in the errors
  const ValidationRow& all = rows[2];
  EXPECT_TRUE(all.overall);
  EXPECT_EQ(all.cases, 6);
  EXPECT_EQ(all.detected, 4);
  EXPECT_EQ(all.false_locks, 1);
  EXPECT_DOUBLE_EQ(all.error_median_mm, 11.5);        // {1, 3, 20, 25}
  EXPECT_DOUBLE_EQ(all.fitness_median, 0.65);         // {0.1, 0.3, 0.6, 0.7, 0.9, 0.95}
}

TEST(ValidationSummary, FalseLockDistanceIsAnOption) {
  ValidationOptions o;
  o.false_lock_mm = 2.0;
  const auto rows = SummarizeValidation({Case("clean", true, 1.0), Case("clean", true, 3.0)}, {}, o);
  EXPECT_EQ(rows[0].false_locks, 1);
  o.false_lock_mm = 0.0;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_THROW(SummarizeValidation({}, {}, o), std::invalid_argument);
}

TEST(ValidationSummary, EmptyConditionIsNaNAndPrintsADash) {
  const auto rows = SummarizeValidation({Case("clean", false, 50.0)}, {"turbid", "clean"}, ValidationOptions{});
  ASSERT_EQ(rows.size(), 3u);
  const ValidationRow& turbid = rows[0];
  EXPECT_EQ(turbid.condition, "turbid");
  EXPECT_EQ(turbid.cases, 0);
  for (double v : {turbid.detection_rate, turbid.error_median_mm, turbid.error_p95_mm, turbid.error_max_mm,
                   turbid.rotation_median_deg, turbid.fitness_median})
    EXPECT_TRUE(std::isnan(v));
  // clean: one case, none detected: a rate of 0, no error figures, a fitness.
  EXPECT_DOUBLE_EQ(rows[1].detection_rate, 0.0);
  EXPECT_TRUE(std::isnan(rows[1].error_median_mm));
  EXPECT_FALSE(std::isnan(rows[1].fitness_median));
  const std::string md = ValidationMarkdownTable(rows);
  EXPECT_NE(md.find("| turbid | 0 | 0 | — | 0 | — | — | — | — | — |"), std::string::npos) << md;
  EXPECT_NE(md.find("| **all** | 1 | 0 | 0 % |"), std::string::npos) << md;
  const std::string text = ValidationTextTable(rows);
  EXPECT_NE(text.find("—"), std::string::npos) << text;
  EXPECT_EQ(text.find("nan"), std::string::npos) << text;
}

TEST(ValidationSummary, ConditionsNotAskedForAreAppendedInOrderOfAppearance) {
  const auto rows = SummarizeValidation({Case("b", true, 1.0), Case("a", true, 1.0), Case("b", true, 2.0)},
                                        {}, ValidationOptions{});
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0].condition, "b");
  EXPECT_EQ(rows[1].condition, "a");
  EXPECT_EQ(rows[0].cases, 2);
}

TEST(ValidationTextTable, ColumnsLineUp) {
  const auto rows = SummarizeValidation({Case("clean", true, 1.234), Case("distractors", false, 9.0)}, {"clean", "distractors", "none"},
                                        ValidationOptions{});
  const std::string text = ValidationTextTable(rows);
  std::vector<std::size_t> widths;
  std::size_t start = 0;
  while (start < text.size()) {
    const std::size_t nl = text.find('\n', start);
    const std::string line = text.substr(start, nl - start);
    // Width in characters: "—" and "°" are one each.
    widths.push_back(static_cast<std::size_t>(
        std::count_if(line.begin(), line.end(), [](char c) { return (static_cast<unsigned char>(c) & 0xC0) != 0x80; })));
    start = nl + 1;
  }
  ASSERT_EQ(widths.size(), 5u);  // header, 3 conditions, all
  for (std::size_t w : widths) EXPECT_EQ(w, widths[0]) << text;
}

TEST(ValidationCase, SplitsTheErrorAlongAndAcrossTheViewingDirection) {
  io::ValidationCase truth;
  truth.id = "case_007";
  truth.condition = "clean";
  truth.tags = {"clean", "x"};
  // The marker 0.8 m ahead and 0.6 m to starboard: the viewing direction u = (0.8, 0.6, 0).
  truth.H_T_M = geometry::MakeIsometry(geometry::Mat3::Identity(), Vec3(0.8, 0.6, 0.0));
  estimation::FrameEstimate e;
  e.status = estimation::FrameStatus::kOk;
  e.detected = true;
  e.fitness = 0.8;
  e.generations = 42;
  e.spheres_used = 0b101;
  e.message = "partial pose: green not used";
  // 3 mm farther along u, 4 mm across it (along z_H), rotated 10 deg about y_H.
  const Vec3 u(0.8, 0.6, 0.0);
  e.H_T_M = geometry::MakeIsometry(geometry::RotationFromRollPitchYaw(0.0, 10.0 * M_PI / 180.0, 0.0),
                                   truth.H_T_M.translation() + 0.003 * u + Vec3(0.0, 0.0, 0.004));
  const ValidationCaseResult r = EvaluateCase(truth, e, marker::MarkerModel::Default());
  EXPECT_EQ(r.id, "case_007");
  EXPECT_EQ(r.tags, truth.tags);
  EXPECT_TRUE(r.detected);
  EXPECT_NEAR(r.error_mm, 5.0, 1e-9);
  EXPECT_NEAR(r.along_mm, 3.0, 1e-9);
  EXPECT_NEAR(r.across_mm, 4.0, 1e-9);
  EXPECT_NEAR(r.rotation_error_deg, 10.0, 1e-9);
  EXPECT_EQ(r.generations, 42);
  EXPECT_EQ(r.spheres_used, "red+blue");
  EXPECT_EQ(r.note, e.message);
  // Nearer than the truth: a negative along component.
  e.H_T_M.translation() = truth.H_T_M.translation() - 0.002 * u;
  EXPECT_NEAR(EvaluateCase(truth, e, marker::MarkerModel::Default()).along_mm, -2.0, 1e-9);
}

TEST(ValidationCsv, ReadsBackWithPythonsCsvModule) {
  ValidationCaseResult a = Case("clean", true, 1.5);
  a.id = "case_000";
  a.tags = {"clean", "dim"};
  a.spheres_used = "red+green+blue";
  a.note = "partial pose: red not used, \"rejected\"";
  ValidationCaseResult b = Case("turbid", false, 0.0);
  b.id = "case_001";
  b.fitness = ValidationCaseResult::kNaN;
  b.error_mm = ValidationCaseResult::kNaN;
  const std::string csv = ValidationCsv({a, b});
  EXPECT_EQ(csv.rfind("id,condition,tags,detected,fitness,error_mm,along_mm,across_mm,rotation_error_deg,"
                      "generations,spheres_used,note\n", 0), 0u) << csv;
  if (std::system("/usr/bin/python3 -c 'import csv' >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "python3 not available to read the CSV back";
  const std::string dir = testing::MakeTempDir("validation_csv");
  std::ofstream(dir + "/v.csv") << csv;
  // Exit 0 only if every row has 12 fields and the quoted note and the tags read back whole.
  const std::string script =
      "import csv,sys\n"
      "rows=list(csv.reader(open(sys.argv[1],newline='')))\n"
      "assert len(rows)==3 and all(len(r)==12 for r in rows), rows\n"
      "assert rows[1][0]=='case_000' and rows[1][2]=='clean;dim' and rows[1][3]=='1', rows[1]\n"
      "assert rows[1][11]=='partial pose: red not used, \"rejected\"', rows[1][11]\n"
      "assert rows[1][10]=='red+green+blue' and float(rows[1][5])==1.5, rows[1]\n"
      "assert rows[2][3]=='0' and rows[2][4]=='' and rows[2][5]=='', rows[2]\n";
  std::ofstream(dir + "/check.py") << script;
  EXPECT_EQ(std::system(("/usr/bin/python3 " + dir + "/check.py " + dir + "/v.csv").c_str()), 0) << csv;
}

}  // namespace
}  // namespace stereodock::report
