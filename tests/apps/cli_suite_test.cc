// `stereodock report --suite FILE`: a suite file's runs, CSV and Markdown through the CLI
// (report/suite_run.h), `--seeds` and `--set` on every run, and a bad suite as a one-line
// error naming the suite file and the field before anything runs.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "tests/apps/cli_runner.h"

namespace stereodock::testing {
namespace {

namespace fs = std::filesystem;

std::string TinySuite(const std::string& dir, const std::string& variant_set) {
  std::ofstream(dir + "/short.yaml") << "name: short\nmode: regulate\nduration_s: 0.5\nseed: 2\n"
                                        "start: {position_m: [0.63, 0.02, 0.43], yaw_deg: 2}\n"
                                        "estimator: {generations: 4}\n";
  const std::string path = dir + "/tiny.yaml";
  std::ofstream(path) << "name: tiny\nseeds: 3\nscenarios: [short.yaml]\n"
                         "variants: [{name: on_off}, {name: pd, set: [" << variant_set << "]}]\n"
                         "columns: [{metric: estimated, reduce: sum}, {metric: undetected, reduce: sum}, lost_marker_s]\n";
  return path;
}

TEST(CliSuite, WritesOneCsvRowPerRunAndTheTableWithSeedsAndSetOnEveryRun) {
  const std::string dir = MakeTempDir("cli_suite");
  const std::string out = dir + "/out";
  const CliResult r = RunCli({"report", "--suite", TinySuite(dir, "controller.sway_law=pd"), "--seeds", "2", "--set",
                              "duration_s=0.2", "--out", out, "--threads", "2", "--no-plots"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto csv = Lines(ReadText(out + "/tiny.csv"));
  ASSERT_EQ(csv.size(), 5u) << "header + 2 variants x 2 seeds (--seeds 2 replaced the file's 3)";
  EXPECT_EQ(CsvFields(csv[0]).at(4), "estimated_sum");
  for (std::size_t i = 1; i < csv.size(); ++i) {
    const auto f = CsvFields(csv[i]);
    EXPECT_TRUE(fs::exists(out + "/runs/short/" + f.at(1) + "/seed_" + f.at(2) + "/summary.json")) << csv[i];
    EXPECT_EQ(nlohmann::json::parse(ReadText(out + "/runs/short/" + f.at(1) + "/seed_" + f.at(2) + "/summary.json"))
                  .at("frames"),
              6)
        << "--set duration_s=0.2 on every run: 6 periods of 1/30 s";
  }
  const std::string md = ReadText(out + "/tiny.md");
  EXPECT_EQ(r.out, md) << "the table is printed too";
  EXPECT_NE(md.find("| short | on_off |"), std::string::npos) << md;
  EXPECT_NE(md.find("| short | pd |"), std::string::npos) << md;
  EXPECT_NE(md.find("--set duration_s=0.2"), std::string::npos) << "the document names the override";
}

TEST(CliSuite, ABadSuiteIsAOneLineErrorNamingTheFileAndTheFieldAndRunsNothing) {
  const std::string dir = MakeTempDir("cli_suite_bad");
  const std::string suite = TinySuite(dir, "controller.kp_x=1");
  const CliResult r = RunCli({"report", "--suite", suite, "--out", dir + "/out", "--no-plots"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(Lines(r.err).size(), 1u) << r.err;
  EXPECT_NE(r.err.find(suite), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("variants[1].set controller.kp_x"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir + "/out/runs")) << "checked before anything ran";
  const CliResult set = RunCli({"report", "--suite", "paper", "--set", "duration_s=1"});
  EXPECT_EQ(set.exit_code, 2);
  EXPECT_NE(set.err.find("--set"), std::string::npos) << set.err;
}

TEST(CliSuite, AllListsEveryReportAndEverySuiteFileWithTheDocsTheyFeed) {
  const CliResult r = RunCli({"report", "--all", "--list"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* step : {"paper: writes docs/results.md", "stress: writes docs/stress.md", "mismatch: writes out/all/mismatch/"})
    EXPECT_NE(r.out.find(step), std::string::npos) << step << " in\n" << r.out;
  int suites = 0;
  for (const auto& e : fs::directory_iterator(STEREODOCK_SOURCE_DIR "/suites")) {
    if (e.path().extension() != ".yaml") continue;
    ++suites;
    const std::string line = "suite " + e.path().stem().string() + ": writes out/all/suites/";
    EXPECT_NE(r.out.find(line), std::string::npos) << line << " in\n" << r.out;
  }
  EXPECT_GE(suites, 6);
  EXPECT_EQ(r.out.find("(figures of )"), std::string::npos) << "every suite names the docs it feeds:\n" << r.out;
  // The sweeps that name docs (all of sweeps/ but the CLI test's smoke sweep), both
  // validations and the benchmarks.
  for (const char* step : {"sweep default: writes out/all/sweeps/default/sweep.md (figures of docs/robustness.md",
                           "sweep fidelity: writes", "sweep occlusion: writes", "sweep mismatch: writes",
                           "validate rmga: writes out/all/validation/rmga/validation.md (figures of docs/validation.md)",
                           "validate blob: writes", "benchmarks: writes out/all/benchmarks/benchmarks.md"})
    EXPECT_NE(r.out.find(step), std::string::npos) << step << " in\n" << r.out;
  EXPECT_EQ(r.out.find("sweep smoke"), std::string::npos) << r.out;
  EXPECT_EQ(RunCli({"report", "--all", "--suite", "stress"}).exit_code, 2);
}

// --only runs the steps named (a step that is not one is a one-line error naming --only); the
// validation steps say so and pass where there is no validation set.
TEST(CliSuite, AllOnlyRunsTheNamedStepsAndAValidationWithoutASetIsSkipped) {
  const std::string out = testing::MakeTempDir("cli_all_only");
  const CliResult r = RunCli({"report", "--all", "--only", "validate blob", "--out", out},
                             {"STEREODOCK_VALIDATION_DIR=" + out + "/no-such-set"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("no validation set at " + out + "/no-such-set"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("validate blob:"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("paper:"), std::string::npos) << r.out;
  const CliResult bad = RunCli({"report", "--all", "--only", "sweep nothing", "--out", out});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--only"), std::string::npos) << bad.err;
  EXPECT_EQ(RunCli({"report", "--only", "benchmarks"}).exit_code, 2);
}

}  // namespace
}  // namespace stereodock::testing
