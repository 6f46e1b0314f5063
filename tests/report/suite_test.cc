// report::Suite: the suite reader's errors name the file and the field; a tiny suite of
// short runs gives one CSV row per run and one Markdown row per cell, the same bytes on
// every run and for any thread count; a scenario's, a variant's and the caller's `--set`
// overrides reach every run they should (seen in the number of periods each run had).
#include <gtest/gtest.h>

#include <fstream>
#include <set>

#include "stereodock/common/errors.h"
#include "stereodock/io/yaml_overrides.h"
#include "stereodock/report/suite.h"
#include "stereodock/report/suite_run.h"
#include "tests/apps/cli_runner.h"
#include "tests/test_util.h"
#include "stereodock_source_dir.h"

namespace stereodock::report {
namespace {

using testing::CsvFields;
using testing::Lines;

const std::string kScenarios = STEREODOCK_SOURCE_DIR "/scenarios";

// A regulation of 0.3 s from near the servoing pose, 4 generations per frame.
std::string ShortScenario(const std::string& dir) {
  const std::string path = dir + "/short.yaml";
  std::ofstream(path) << "name: short\nmode: regulate\nduration_s: 0.3\nseed: 2\n"
                         "start: {position_m: [0.63, 0.02, 0.43], yaw_deg: 2}\n"
                         "estimator: {generations: 4}\n";
  return path;
}

// Every period is detected or not: their sum is the run's number of periods.
const char* kPeriodColumns =
    "columns:\n"
    "  - {metric: detected, reduce: sum}\n"
    "  - {metric: undetected, reduce: sum}\n"
    "  - {metric: fitness, reduce: max, stats: [median, max]}\n"
    "  - docked\n";

std::string TinySuite(const std::string& dir) {
  ShortScenario(dir);
  const std::string path = dir + "/tiny.yaml";
  std::ofstream(path) << "name: tiny\nseeds: 2\n"
                         "scenarios:\n  - short.yaml\n  - {name: shorter, file: short.yaml, set: [duration_s=0.2]}\n"
                         "variants:\n  - {name: a}\n  - {name: b, set: [controller.sway_law=pd], scenarios: [short], seeds: 1}\n"
                      << kPeriodColumns;
  return path;
}

struct Written {
  std::string csv, md;
};

Written RunTiny(const std::string& suite, const SuiteOptions& o) {
  const SuiteConfig c = LoadSuite(suite, kScenarios);
  const SuitePlan plan = PlanSuite(c, suite, o);
  const auto runs = RunSuite(c, plan, o);
  return {FormatSuiteCsv(c, plan, runs), FormatSuiteMarkdown(c, plan, runs, {"tiny.yaml", "", "", {}})};
}

// Periods per CSV row (detected + undetected), keyed "scenario/variant/seed".
std::map<std::string, int> PeriodsPerRun(const std::string& csv) {
  std::map<std::string, int> out;
  const auto lines = Lines(csv);
  EXPECT_EQ(CsvFields(lines.at(0)).at(4), "detected_sum");
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const auto f = CsvFields(lines[i]);
    out[f.at(0) + "/" + f.at(1) + "/" + f.at(2)] = std::stoi(f.at(4)) + std::stoi(f.at(5));
  }
  return out;
}

TEST(SuiteTest, OneCsvRowPerRunOneMarkdownRowPerCellAndTheOverridesReachTheirRuns) {
  const std::string dir = testing::MakeTempDir("suite_tiny");
  const Written w = RunTiny(TinySuite(dir), {});
  // Cells: short×a (2 seeds), short×b (capped to 1), shorter×a (2): 5 runs.
  const auto periods = PeriodsPerRun(w.csv);
  EXPECT_EQ(Lines(w.csv).size(), 6u) << w.csv;
  ASSERT_EQ(periods.size(), 5u) << w.csv;
  for (const char* key : {"short/a/1", "short/a/2", "short/b/1"}) EXPECT_EQ(periods.at(key), 9) << key << ": 0.3 s of 1/30 s periods";
  for (const char* key : {"shorter/a/1", "shorter/a/2"}) EXPECT_EQ(periods.at(key), 6) << key << ": the scenario's own set";
  std::vector<std::string> rows;
  for (const auto& l : Lines(w.md))
    if (l.rfind("| short", 0) == 0) rows.push_back(l);
  ASSERT_EQ(rows.size(), 3u) << w.md;
  EXPECT_EQ(rows[0].rfind("| short | a | ", 0), 0u);
  EXPECT_EQ(rows[1].rfind("| short | b | ", 0), 0u);
  EXPECT_EQ(rows[2].rfind("| shorter | a | ", 0), 0u);
  EXPECT_NE(rows[0].find("| – |"), std::string::npos) << "docked is a docking figure: – for a regulation";
}

TEST(SuiteTest, SameSuiteSameBytesWhateverTheThreads) {
  const std::string dir = testing::MakeTempDir("suite_bytes");
  const std::string suite = TinySuite(dir);
  SuiteOptions one, two;
  two.threads = 2;
  const Written a = RunTiny(suite, one), b = RunTiny(suite, two);
  EXPECT_EQ(a.csv, b.csv);
  EXPECT_EQ(a.md, b.md);
}

TEST(SuiteTest, ASetOptionAppliesToEveryRunAfterTheSuitesOwn) {
  const std::string dir = testing::MakeTempDir("suite_set");
  SuiteOptions o;
  o.overrides = io::ParseYamlOverrides({"duration_s=0.1"});
  o.seeds = 1;
  const auto periods = PeriodsPerRun(RunTiny(TinySuite(dir), o).csv);
  ASSERT_EQ(periods.size(), 3u) << "--seeds 1: one run per cell";
  for (const auto& [key, n] : periods) EXPECT_EQ(n, 3) << key;
}

// The suite `text` fails to parse, naming `path` and `field`.
void ExpectSuiteError(const std::string& dir, const std::string& text, const std::string& field,
                      const std::string& reason_part = "") {
  const std::string path = dir + "/bad.yaml";
  std::ofstream(path) << text;
  try {
    const SuiteConfig c = LoadSuite(path, kScenarios);
    PlanSuite(c, path, {});
    ADD_FAILURE() << "no error for:\n" << text;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path) << text;
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_NE(std::string(e.what()).find(reason_part), std::string::npos) << e.what();
  }
}

TEST(SuiteTest, BadSuitesAreErrorsNamingTheFileAndTheField) {
  const std::string dir = testing::MakeTempDir("suite_bad");
  ShortScenario(dir);
  const std::string ok_scen = "scenarios: [short.yaml]\n";
  const std::string ok_cols = "columns: [docked]\n";
  ExpectSuiteError(dir, "seeds: 2\nscenario: [short.yaml]\n" + ok_cols, "scenario", "unknown key");
  ExpectSuiteError(dir, "seeds: 0\n" + ok_scen + ok_cols, "seeds", "1..10000");
  ExpectSuiteError(dir, "seeds: two\n" + ok_scen + ok_cols, "seeds");
  ExpectSuiteError(dir, ok_cols, "scenarios", "at least one");
  ExpectSuiteError(dir, ok_scen, "columns", "at least one");
  ExpectSuiteError(dir, ok_scen + "columns: [docked, time_to_dok_s]\n", "columns[1]", "unknown metric");
  ExpectSuiteError(dir, ok_scen + "columns: [{metric: docked, stats: [median, p50]}]\n", "columns[0].stats[1]");
  ExpectSuiteError(dir, ok_scen + "columns: [{metric: true_e_y_mm}]\n", "columns[0].reduce", "missing");
  ExpectSuiteError(dir, ok_scen + "columns: [{metric: docked, reduce: rms}]\n", "columns[0].reduce", "only for signals");
  ExpectSuiteError(dir, ok_scen + "columns: [{metric: events}]\n", "columns[0].text", "missing");
  ExpectSuiteError(dir, ok_scen + "columns: [{metric: true_e_y_mm, reduce: rms, states: [servo]}]\n", "columns[0].states[0]");
  ExpectSuiteError(dir, ok_scen + "columns: [{metric: true_e_y_mm, reduce: rms, from_s: 5, to_s: 1}]\n", "columns[0].to_s");
  ExpectSuiteError(dir, ok_scen + "columns: [docked, docked]\n", "columns[1].name", "already used");
  ExpectSuiteError(dir, "scenarios: [short.yaml, short.yaml]\n" + ok_cols, "scenarios[1].name", "already used");
  ExpectSuiteError(dir, ok_scen + "variants: [{name: a, set: [controller.sway_law]}]\n" + ok_cols, "variants[0].set[0]", "=");
  ExpectSuiteError(dir, ok_scen + "variants: [{name: a, scenarios: [nope]}]\n" + ok_cols, "variants[0].scenarios[0]");
  ExpectSuiteError(dir, ok_scen + "variants: [{name: a, seed: 3}]\n" + ok_cols, "variants[0].seed", "unknown key");
  ExpectSuiteError(dir, ok_scen + "variants: [{name: ../up}]\n" + ok_cols, "variants[0].name");
  // Found when the cells are planned: an override of an unknown or ill-typed scenario key,
  // and a scenario that does not exist.
  ExpectSuiteError(dir, ok_scen + "variants: [{name: a, set: [controller.kp_x=1]}]\n" + ok_cols,
                   "variants[0].set controller.kp_x", "unknown key");
  ExpectSuiteError(dir, "scenarios: [{file: short.yaml, set: [duration_s=long]}]\n" + ok_cols,
                   "scenarios[0].set duration_s");
  ExpectSuiteError(dir, "scenarios: [no-such-scenario]\n" + ok_cols, "scenarios[0]", "no-such-scenario.yaml");
}

TEST(SuiteTest, TheShippedSuitesParseAndPlan) {
  std::set<std::string> names;
  for (const char* name : {"compare-sway", "compare-sway-stress", "compare-approach-hold", "compare-search",
                           "compare-yaw-push", "check-hold-threshold"}) {
    const std::string path = std::string(STEREODOCK_SOURCE_DIR "/suites/") + name + ".yaml";
    const SuiteConfig c = LoadSuite(path, kScenarios);
    EXPECT_EQ(c.name, name);
    EXPECT_GT(PlanSuite(c, path, {}).runs, 0u) << name;
  }
}

TEST(SuiteTest, DocsSuitesListsEveryMetric) {
  const std::string doc = testing::ReadText(STEREODOCK_SOURCE_DIR "/docs/suites.md");
  ASSERT_FALSE(doc.empty());
  for (const MetricInfo& m : Metrics()) {
    std::string quoted = "`";
    quoted += m.name;
    quoted += '`';
    EXPECT_NE(doc.find(quoted), std::string::npos) << m.name << " is not in docs/suites.md";
  }
}

}  // namespace
}  // namespace stereodock::report
