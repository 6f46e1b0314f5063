// `--set KEY=VALUE` on `stereodock simulate` and `stereodock run`: the overridden values are
// the ones used and the ones the resolved scenario shows; a bad key, value or path is a
// one-line error naming `--set KEY` before anything runs.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "stereodock/sim/scenario_io.h"
#include "tests/apps/cli_runner.h"

namespace stereodock::testing {
namespace {

namespace fs = std::filesystem;

std::string ShortScenario(const std::string& dir) {
  const std::string path = dir + "/short.yaml";
  std::ofstream(path) << "name: short\nmode: regulate\nduration_s: 0.5\nseed: 2\n"
                         "start: {position_m: [0.63, 0.02, 0.43], yaw_deg: 2}\n"
                         "estimator: {generations: 4}\n";
  return path;
}

// The resolved scenario.yaml (its first line a comment naming the source) read back.
sim::Scenario Resolved(const std::string& path) { return sim::LoadScenario(path); }

TEST(CliSet, SimulateUsesAndRecordsTheOverriddenValues) {
  const std::string dir = MakeTempDir("cli_set");
  const std::string scenario = ShortScenario(dir);
  // --set before the positional scenario: one assignment per --set, the scenario stays positional.
  const CliResult r = RunCli({"simulate", "--set", "seed=7", "--set", "controller.kp_surge_v_per_m=3.25", scenario,
                              "--set", "docking.no_progress_s=20", "--set=image.turbidity=0.25", "--set",
                              "start.position_m=[0.6, 0.0, 0.42]", "--out", dir + "/out", "--quiet", "--no-plots"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const sim::Scenario s = Resolved(dir + "/out/scenario.yaml");
  EXPECT_EQ(s.seed, 7u);
  EXPECT_DOUBLE_EQ(s.controller.kp_surge_v_per_m, 3.25);
  EXPECT_DOUBLE_EQ(s.docking.no_progress_s, 20.0);
  EXPECT_DOUBLE_EQ(s.image.turbidity, 0.25);
  EXPECT_NEAR(s.start_W_T_H.translation().x(), 0.6, 1e-9);
  EXPECT_EQ(s.estimator.budget.generations, 4) << "keys not overridden keep the file's values";
  EXPECT_NE(Lines(ReadText(dir + "/out/scenario.yaml")).at(0).find("--set seed=7"), std::string::npos);
  EXPECT_EQ(nlohmann::json::parse(ReadText(dir + "/out/summary.json")).at("seed"), 7) << "the run used it";
}

TEST(CliSet, BadOverridesAreOneLineErrorsNamingTheKeyAndWriteNothing) {
  const std::string dir = MakeTempDir("cli_set_bad");
  const std::string scenario = ShortScenario(dir);
  struct Case {
    std::string set;
    std::vector<std::string> message;
  };
  int k = 0;
  for (const Case& c : std::vector<Case>{
           {"controller.kp_x=0.4", {scenario, "--set controller.kp_x", "unknown key"}},
           {"seed=abc", {scenario, "--set seed", "must be a number"}},
           {"image.turbidity=2", {scenario, "--set image.turbidity", "must be in 0..1"}},
           {"seed.x=1", {scenario, "--set seed.x", "not a map"}},
           {"seed", {"--set", "KEY=VALUE"}},
           {"=3", {"--set", "empty KEY"}},
           {"start.position_m=[0.1, 0.2", {"--set start.position_m", "malformed"}},
       }) {
    const std::string out = dir + "/out" + std::to_string(k++);
    ExpectOneLineError(RunCli({"simulate", scenario, "--set", c.set, "--out", out, "--quiet"}), c.message);
    EXPECT_FALSE(fs::exists(out)) << c.set << ": outputs written";
  }
}

// `run` on a recording without the marker: an approach timeout given by --set only aborts the run.
TEST(CliSet, RunTakesOverridesToo) {
  const std::string dir = MakeTempDir("cli_set_run");
  for (const char* side : {"left", "right"}) {
    fs::create_directories(dir + "/" + side);
    for (int k = 0; k < 12; ++k) {
      char name[32];
      std::snprintf(name, sizeof name, "/%06d.png", k);
      cv::imwrite(dir + "/" + side + name, cv::Mat(480, 640, CV_8UC3, cv::Scalar(150, 140, 60)));
    }
  }
  const std::string scenario = ShortScenario(dir);
  const std::vector<std::string> streams = {"run", "--left", dir + "/left/%06d.png", "--right", dir + "/right/%06d.png",
                                            "--no-plots", "--quiet"};
  auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> args = streams;
    args.insert(args.end(), extra.begin(), extra.end());
    return RunCli(args);
  };
  const CliResult r =
      with({"--scenario", scenario, "--set", "mode=dock", "--set", "docking.approach_timeout_s=0.2", "--out", dir + "/out"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(ReadText(dir + "/out/summary.json")).at("outcome"), "aborted");
  EXPECT_DOUBLE_EQ(Resolved(dir + "/out/config.yaml").docking.approach_timeout_s, 0.2);
  ExpectOneLineError(with({"--scenario", scenario, "--set", "docking.approach_timeout=1", "--out", dir + "/o2"}),
                     {scenario, "--set docking.approach_timeout", "unknown key"});
  ExpectOneLineError(with({"--set", "seed=3", "--out", dir + "/o3"}), {"--set", "--scenario"});
}

}  // namespace
}  // namespace stereodock::testing
