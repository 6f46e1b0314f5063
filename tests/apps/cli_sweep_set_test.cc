// `stereodock sweep --set KEY=VALUE`: a sweep with overrides gives the same results, byte for
// byte, as the same sweep from a file edited by hand; a bad override is a one-line error
// naming `--set KEY`; shards run with different overrides do not merge.
#include <gtest/gtest.h>

#include <fstream>

#include "tests/apps/cli_runner.h"

namespace stereodock::testing {
namespace {

const std::string kSweep =
    "seed: 5\nposes: 2\nframes: 3\ngenerations: 20\nestimators: [rmga, blob]\n"
    "disturbances:\n  - kind: clean\n  - kind: noise\n    severities: [4]\n";

std::string Write(const std::string& dir, const std::string& name, const std::string& text) {
  const std::string path = dir + "/" + name;
  std::ofstream(path) << text;
  return path;
}

TEST(CliSweepSet, OverriddenKeysGiveTheResultsOfTheEditedFile) {
  const std::string dir = MakeTempDir("cli_sweep_set");
  const std::string file = Write(dir, "sweep.yaml", kSweep);
  std::string edited = kSweep;
  edited.replace(edited.find("seed: 5"), 7, "seed: 9");
  edited.replace(edited.find("severities: [4]"), 15, "severities: [8]");
  const std::string by_hand = Write(dir, "edited.yaml", edited);
  const CliResult a = RunCli({"sweep", "--set", "seed=9", file, "--set", "disturbances=[{kind: clean}, {kind: noise, severities: [8]}]",
                              "--out", dir + "/set", "--no-plots", "--no-timing"});
  ASSERT_EQ(a.exit_code, 0) << a.err;
  const CliResult b = RunCli({"sweep", by_hand, "--out", dir + "/edited", "--no-plots", "--no-timing"});
  ASSERT_EQ(b.exit_code, 0) << b.err;
  for (const char* f : {"sweep.csv", "sweep_poses.csv"})
    EXPECT_EQ(ReadText(dir + "/set/" + f), ReadText(dir + "/edited/" + f)) << f;
  EXPECT_NE(ReadText(dir + "/set/sweep.csv").find(",8,"), std::string::npos) << "the overridden severity ran";
  const CliResult plain = RunCli({"sweep", file, "--out", dir + "/plain", "--no-plots", "--no-timing"});
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  EXPECT_NE(ReadText(dir + "/plain/sweep_poses.csv"), ReadText(dir + "/set/sweep_poses.csv"))
      << "the seed override must change the poses";
}

TEST(CliSweepSet, BadOverridesNameTheKey) {
  const std::string dir = MakeTempDir("cli_sweep_set_bad");
  const std::string file = Write(dir, "sweep.yaml", kSweep);
  for (const auto& [set, words] : std::vector<std::pair<std::string, std::vector<std::string>>>{
           {"posse=3", {"--set posse", "unknown"}},
           {"poses=-1", {"--set poses"}},
           {"poses=[", {"--set poses"}},
           {"seed", {"seed"}}}) {
    const CliResult r = RunCli({"sweep", file, "--set", set, "--out", dir + "/out", "--no-plots"});
    EXPECT_EQ(r.exit_code, 2) << set;
    EXPECT_EQ(Lines(r.err).size(), 1u) << set << ": " << r.err;
    for (const auto& w : words) EXPECT_NE(r.err.find(w), std::string::npos) << set << ": " << r.err;
  }
}

TEST(CliSweepSet, ShardsOfDifferentOverridesDoNotMerge) {
  const std::string dir = MakeTempDir("cli_sweep_set_shards");
  const std::string file = Write(dir, "sweep.yaml", kSweep);
  const CliResult s1 = RunCli({"sweep", file, "--shard", "1/2", "--out", dir + "/1", "--no-timing", "--set", "seed=6"});
  ASSERT_EQ(s1.exit_code, 0) << s1.err;
  const CliResult s2 = RunCli({"sweep", file, "--shard", "2/2", "--out", dir + "/2", "--no-timing", "--set", "seed=7"});
  ASSERT_EQ(s2.exit_code, 0) << s2.err;
  const CliResult m = RunCli({"report", "--merge", dir + "/1", dir + "/2", "--out", dir + "/merged", "--no-plots"});
  EXPECT_EQ(m.exit_code, 2) << m.out;
  EXPECT_EQ(Lines(m.err).size(), 1u) << m.err;
}

}  // namespace
}  // namespace stereodock::testing
