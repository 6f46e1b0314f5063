// `stereodock params [--markdown]`: every field table's keys with their defaults (plain text),
// and the Markdown tables exactly as docs/parameters.md holds them; and the estimator's
// library options as scenario keys through `--set` on `simulate` and a suite's `set:`.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "stereodock/params/field_table.h"
#include "stereodock/sim/parameter_tables.h"
#include "stereodock/sim/scenario_io.h"
#include "tests/apps/cli_runner.h"

namespace stereodock::testing {
namespace {

namespace fs = std::filesystem;

std::string Unquoted(std::string key) { return key.substr(1, key.size() - 2); }  // `key` -> key

TEST(CliParams, PrintsEveryTablesKeysWithTheirScenarioPathsAndDefaults) {
  const CliResult r = RunCli({"params"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<sim::ParameterTable> tables = sim::ParameterTables();
  EXPECT_GE(tables.size(), 14u);
  for (const sim::ParameterTable& t : tables) {
    EXPECT_NE(r.out.find(sim::PlaceOf(t) + ": " + t.of + "\n"), std::string::npos) << t.name;
    ASSERT_FALSE(t.rows.empty()) << t.name;
    for (const params::DocRow& row : t.rows) {
      // The key's line: "  path.key  default  ..." (the default right after the padded key).
      const std::string key = "  " + sim::DottedKey(t, Unquoted(row.key)) + " ";
      const std::size_t at = r.out.find(key);
      ASSERT_NE(at, std::string::npos) << key << " not in\n" << r.out;
      const std::string line = r.out.substr(at, r.out.find('\n', at) - at);
      std::string def = row.default_value;
      std::erase(def, '`');
      EXPECT_NE(line.find(" " + def + " "), std::string::npos) << line;
    }
  }
  EXPECT_NE(r.out.find("estimator.refinement.colour_edge_limb "), std::string::npos);
}

TEST(CliParams, MarkdownIsWhatTheParameterDocHolds) {
  const CliResult r = RunCli({"params", "--markdown"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string doc = ReadText(STEREODOCK_SOURCE_DIR "/docs/parameters.md");
  for (const sim::ParameterTable& t : sim::ParameterTables()) {
    auto block = [&](const std::string& text) {
      const std::size_t b = text.find(sim::BeginMarker(t));
      const std::size_t e = text.find(sim::EndMarker(t));
      if (b == std::string::npos || e == std::string::npos || e < b) return std::string("(no table ") + t.name + ")";
      return text.substr(b, e - b);
    };
    EXPECT_EQ(block(r.out), block(doc)) << t.name;
    EXPECT_EQ(block(r.out), sim::BeginMarker(t) + params::MarkdownTable(t.rows)) << t.name;
  }
}

std::string ShortScenario(const std::string& dir) {
  const std::string path = dir + "/short.yaml";
  std::ofstream(path) << "name: short\nmode: regulate\nduration_s: 0.2\nseed: 2\n"
                         "start: {position_m: [0.63, 0.02, 0.43], yaw_deg: 2}\n"
                         "estimator: {generations: 4}\n";
  return path;
}

TEST(CliParams, EstimatorOptionKeysWorkWithSetOnSimulateAndInSuites) {
  const std::string dir = MakeTempDir("cli_params_set");
  const std::string scenario = ShortScenario(dir);
  const CliResult r = RunCli({"simulate", scenario, "--set", "estimator.refinement.colour_edge_limb=true", "--set",
                              "estimator.rmga.population_size=30", "--set", "estimator.frame_guard.frozen_after=2",
                              "--out", dir + "/out", "--quiet", "--no-plots"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const sim::Scenario s = sim::LoadScenario(dir + "/out/scenario.yaml");
  EXPECT_TRUE(s.estimator.options.refine.colour_edge_limb);
  EXPECT_EQ(s.estimator.options.ga.population_size, 30);
  EXPECT_EQ(s.frame_guard.frozen_after, 2);

  ExpectOneLineError(RunCli({"simulate", scenario, "--set", "estimator.refinement.colour_edge_limbs=true", "--out",
                             dir + "/bad", "--quiet"}),
                     {"--set estimator.refinement.colour_edge_limbs", "unknown key"});
  EXPECT_FALSE(fs::exists(dir + "/bad"));

  const std::string suite = dir + "/suite.yaml";
  std::ofstream(suite) << "name: limb\nseeds: 1\nscenarios: [short.yaml]\n"
                          "variants: [{name: off}, {name: limb, set: [estimator.refinement.colour_edge_limb=true]}]\n"
                          "columns: [{metric: estimated, reduce: sum}]\n";
  const CliResult sr = RunCli({"report", "--suite", suite, "--out", dir + "/suite", "--no-plots"});
  ASSERT_EQ(sr.exit_code, 0) << sr.err;
  EXPECT_TRUE(sim::LoadScenario(dir + "/suite/runs/short/limb/seed_1/scenario.yaml")
                  .estimator.options.refine.colour_edge_limb);
  EXPECT_FALSE(sim::LoadScenario(dir + "/suite/runs/short/off/seed_1/scenario.yaml")
                   .estimator.options.refine.colour_edge_limb);
}

}  // namespace
}  // namespace stereodock::testing
