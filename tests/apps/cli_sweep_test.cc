// `stereodock sweep`: the smoke sweep runs, exits 0 and writes the CSV and the markdown; a
// bad sweep file is a one-line error with exit code 2.
#include <gtest/gtest.h>

#include <filesystem>

#include "tests/apps/cli_runner.h"
#include "stereodock_source_dir.h"

namespace stereodock::testing {
namespace {

namespace fs = std::filesystem;

TEST(CliSweep, SmokeSweepWritesTheCsv) {
  const std::string out = MakeTempDir("cli_sweep") + "/out";
  const CliResult r = RunCli({"sweep", std::string(STEREODOCK_SOURCE_DIR) + "/sweeps/smoke.yaml", "--out", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ASSERT_TRUE(fs::exists(out + "/sweep.csv"));
  const auto lines = Lines(ReadText(out + "/sweep.csv"));
  ASSERT_EQ(lines.size(), 1u + 3u * 2u);  // header + 3 cells x 2 estimators
  EXPECT_EQ(lines[0].rfind("disturbance,kind,severity,estimator", 0), 0u) << lines[0];
  EXPECT_EQ(lines[1].rfind("clean,clean,0,rmga,1,2,", 0), 0u) << lines[1];
  EXPECT_EQ(lines[2].rfind("clean,clean,0,blob,1,2,", 0), 0u) << lines[2];
  EXPECT_TRUE(fs::exists(out + "/sweep.md"));
  EXPECT_NE(r.out.find("sweep.csv"), std::string::npos) << r.out;
}

TEST(CliSweep, BadSweepFileIsAOneLineError) {
  const std::string dir = MakeTempDir("cli_sweep_bad");
  const std::string path = dir + "/bad.yaml";
  {
    std::ofstream f(path);
    f << "poses: 2\ndisturbances:\n  - kind: turbidity\n    severities: [2]\n";
  }
  const CliResult r = RunCli({"sweep", path, "--out", dir + "/out"});
  ExpectOneLineError(r, {"bad.yaml", "disturbances[0].severities[0]"});
}

}  // namespace
}  // namespace stereodock::testing
