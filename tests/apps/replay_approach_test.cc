// An approach through the independent validation set's rig (distorted, toed in and rolled;
// ../shared/validation/calib.yaml), rendered by our simulator with `simulate --record` and
// replayed by `stereodock run` as recorded image sequences (docs/validation.md "An approach
// through the validation rig"): after the first second every frame is detected and the
// position error's p95 is at most 1 mm (issue 16). The first 5 s of
// scenarios/approach-validation-rig.yaml (0.85 -> ~0.55 m), a fixed generation count so that
// it is reproducible; scripts/replay-approach.sh runs the whole approach with a real-time
// budget. Release only (the simulator renders 150 frame pairs at full resolution).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>

#include "stereodock/report/validation.h"
#include "tests/apps/cli_runner.h"
#include "stereodock_source_dir.h"

namespace stereodock::testing {
namespace {

namespace fs = std::filesystem;

std::string ValidationCalib() {
  if (const char* env = std::getenv("STEREODOCK_VALIDATION_DIR"); env && *env) return std::string(env) + "/calib.yaml";
  return std::string(STEREODOCK_SOURCE_DIR) + "/../shared/validation/calib.yaml";
}

// The rows of a telemetry CSV as maps from column name to field.
std::vector<std::map<std::string, std::string>> ReadCsv(const std::string& path) {
  const auto lines = Lines(ReadText(path));
  std::vector<std::map<std::string, std::string>> rows;
  if (lines.empty()) return rows;
  const auto header = CsvFields(lines[0]);
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const auto f = CsvFields(lines[i]);
    std::map<std::string, std::string> row;
    for (std::size_t c = 0; c < header.size() && c < f.size(); ++c) row[header[c]] = f[c];
    rows.push_back(std::move(row));
  }
  return rows;
}

TEST(ReplayApproach, EveryFrameAfterTheFirstSecondIsDetectedWithinAMillimetre) {
  if (Sanitized()) GTEST_SKIP() << "renders 150 frame pairs: Release only";
  const std::string calib = ValidationCalib();
  if (!fs::exists(calib)) GTEST_SKIP() << "no validation rig at " << calib << " (set STEREODOCK_VALIDATION_DIR)";
  const std::string dir = MakeTempDir("replay_approach");
  // The shipped scenario, cut to its first 5 s.
  const std::string scenario = dir + "/approach.yaml";
  {
    std::string text = ReadText(std::string(STEREODOCK_SOURCE_DIR) + "/scenarios/approach-validation-rig.yaml");
    const auto at = text.find("duration_s: 22");
    ASSERT_NE(at, std::string::npos) << "scenarios/approach-validation-rig.yaml: duration_s: 22 expected";
    text.replace(at, 14, "duration_s: 5");
    std::ofstream(scenario) << text;
  }
  const CliResult sim = RunCli({"simulate", scenario, "--calib", calib, "--record", dir + "/frames", "--out",
                                dir + "/sim", "--no-plots", "--quiet"});
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  const CliResult run = RunCli({"run", "--left", dir + "/frames/left/%06d.png", "--right", dir + "/frames/right/%06d.png",
                                "--calib", calib, "--scenario", scenario, "--generations", "100", "--out", dir + "/replay",
                                "--no-plots", "--quiet"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto truth = ReadCsv(dir + "/sim/telemetry.csv");
  const auto replay = ReadCsv(dir + "/replay/telemetry.csv");
  ASSERT_EQ(replay.size(), truth.size());  // recorded frame k is the simulator's period k
  ASSERT_GE(truth.size(), 140u);
  std::vector<double> errors_mm;
  int counted = 0;
  for (std::size_t k = 0; k < replay.size(); ++k) {
    if (std::stod(truth[k].at("t_s")) < 1.0) continue;
    ++counted;
    EXPECT_EQ(replay[k].at("detected"), "1") << "frame " << k << ", F " << replay[k].at("fitness");
    if (replay[k].at("detected") != "1") continue;
    double d2 = 0.0;
    for (const char* c : {"x", "y", "z"}) {
      const double e = std::stod(replay[k].at(std::string("est_") + c + "_m")) - std::stod(truth[k].at(std::string("true_") + c + "_m"));
      d2 += e * e;
    }
    errors_mm.push_back(1000.0 * std::sqrt(d2));
  }
  ASSERT_GT(counted, 100);
  const double p95 = report::Percentile(errors_mm, 95.0);
  std::cout << "replayed " << replay.size() << " frames, " << errors_mm.size() << " of " << counted
            << " from 1 s detected; position error median " << report::Percentile(errors_mm, 50.0) << " mm, p95 " << p95
            << " mm, max " << report::Percentile(errors_mm, 100.0) << " mm\n";
  EXPECT_LE(p95, 1.0);
}

}  // namespace
}  // namespace stereodock::testing
