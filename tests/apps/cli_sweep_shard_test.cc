// `stereodock sweep --shard K/N` and `stereodock report --merge`: a 4-cell sweep run whole
// and as 3 shards (other thread counts, any order of the directories) merges into the same
// bytes as the one-process run, for every file that holds results; a bad --shard and shards
// that do not belong together are one-line errors with exit code 2.
#include <gtest/gtest.h>

#include <filesystem>

#include <nlohmann/json.hpp>

#include "tests/apps/cli_runner.h"

namespace stereodock::testing {
namespace {

namespace fs = std::filesystem;

const std::string& Sweep() {
  static const std::string path = DataPath("sweeps/shard.yaml");
  return path;
}

const char* const kResultFiles[] = {"sweep.csv", "sweep_poses.csv", "sweep.md"};

// Runs shard K/N of the sweep into dir/K with extra `args`; returns dir/K.
std::string RunShard(const std::string& dir, int k, int n, const std::vector<std::string>& args) {
  const std::string out = dir + "/" + std::to_string(k);
  std::vector<std::string> cmd = {"sweep", Sweep(), "--shard", std::to_string(k) + "/" + std::to_string(n),
                                  "--out", out};
  cmd.insert(cmd.end(), args.begin(), args.end());
  const CliResult r = RunCli(cmd);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return out;
}

// One sweep run whole and as 3 shards, once for all the tests.
class CliSweepShard : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(MakeTempDir("cli_sweep_shard"));
    const CliResult whole =
        RunCli({"sweep", Sweep(), "--out", *dir_ + "/whole", "--no-timing", "--no-plots", "--threads", "2"});
    ASSERT_EQ(whole.exit_code, 0) << whole.err;
    for (int k = 1; k <= 3; ++k) shards_.push_back(RunShard(*dir_ + "/shards", k, 3, {"--no-timing"}));
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
    shards_.clear();
  }
  static CliResult Merge(const std::vector<std::string>& dirs, const std::string& out) {
    std::vector<std::string> cmd = {"report", "--merge"};
    cmd.insert(cmd.end(), dirs.begin(), dirs.end());
    cmd.insert(cmd.end(), {"--out", out, "--no-plots"});
    return RunCli(cmd);
  }
  // A copy of the shard directories for a test that edits them.
  static std::vector<std::string> CopyShards(const std::string& tag) {
    std::vector<std::string> out;
    for (const auto& s : shards_) {
      out.push_back(*dir_ + "/" + tag + "/" + fs::path(s).filename().string());
      fs::create_directories(out.back());
      fs::copy(s, out.back(), fs::copy_options::recursive | fs::copy_options::overwrite_existing);
    }
    return out;
  }
  inline static std::string* dir_ = nullptr;
  inline static std::vector<std::string> shards_;
};

TEST_F(CliSweepShard, MergedShardsAreByteIdenticalToOneProcess) {
  const std::string merged = *dir_ + "/merged";
  const CliResult r = Merge({shards_[2], shards_[0], shards_[1]}, merged);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* f : kResultFiles) {
    const std::string want = ReadText(*dir_ + "/whole/" + f);
    ASSERT_FALSE(want.empty()) << f;
    EXPECT_EQ(ReadText(merged + "/" + f), want) << f << " differs";
  }
  EXPECT_EQ(Lines(ReadText(merged + "/sweep.csv")).size(), 1u + 4u * 2u);  // 4 cells x 2 estimators
}

TEST_F(CliSweepShard, AShardRunsItsCellsOnly) {
  // Round robin: shard 1 of 3 has cells 0 and 3 (clean, no_marker_away), shard 2 cell 1.
  const auto one = Lines(ReadText(shards_[0] + "/sweep.csv")), two = Lines(ReadText(shards_[1] + "/sweep.csv"));
  ASSERT_EQ(one.size(), 1u + 2u * 2u);
  EXPECT_EQ(one[1].rfind("clean,clean,0,rmga,", 0), 0u) << one[1];
  EXPECT_EQ(one[3].rfind("no_marker_away,", 0), 0u) << one[3];
  ASSERT_EQ(two.size(), 1u + 2u);
  EXPECT_EQ(two[1].rfind("occlusion_red,", 0), 0u) << two[1];
  const auto manifest = nlohmann::json::parse(ReadText(shards_[0] + "/shard_manifest.json"));
  EXPECT_EQ(manifest.at("shard"), "1/3");
  EXPECT_EQ(manifest.at("cells"), nlohmann::json::array({0, 3}));
  EXPECT_EQ(manifest.at("sweep_text"), ReadText(Sweep()));
  EXPECT_FALSE(manifest.at("revision").get<std::string>().empty());
}

TEST_F(CliSweepShard, WithTimingThePosesFileStillMatches) {
  // Measured times differ from run to run; every other byte of the pose outcomes does not.
  std::vector<std::string> timed;
  for (int k = 1; k <= 2; ++k) timed.push_back(RunShard(*dir_ + "/timed", k, 2, {}));
  const CliResult r = Merge(timed, *dir_ + "/timed_merged");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(ReadText(*dir_ + "/timed_merged/sweep_poses.csv"), ReadText(*dir_ + "/whole/sweep_poses.csv"));
  EXPECT_NE(ReadText(*dir_ + "/timed_merged/sweep.md").find("s wall summed over 2 shards"), std::string::npos);
}

TEST_F(CliSweepShard, BadShardIsAOneLineError) {
  for (const char* bad : {"0/3", "4/3", "1/0", "junk", "2"})
    ExpectOneLineError(RunCli({"sweep", Sweep(), "--shard", bad, "--out", *dir_ + "/bad"}), {"--shard", bad});
  EXPECT_FALSE(fs::exists(*dir_ + "/bad/sweep.csv"));
}

TEST_F(CliSweepShard, MergeOfShardsThatDoNotBelongTogetherIsAOneLineError) {
  ExpectOneLineError(Merge({shards_[0], shards_[2]}, *dir_ + "/m1"), {"shard 2/3 is missing"});
  ExpectOneLineError(Merge({shards_[0], shards_[1], shards_[2], shards_[0]}, *dir_ + "/m2"),
                     {shards_[0] + "/shard_manifest.json", "given twice"});
  ExpectOneLineError(Merge({shards_[0], *dir_ + "/whole", shards_[2]}, *dir_ + "/m3"),
                     {*dir_ + "/whole/shard_manifest.json", "not a shard directory"});
  const auto copy = CopyShards("edited");
  const std::string manifest = copy[1] + "/shard_manifest.json";
  auto j = nlohmann::ordered_json::parse(ReadText(manifest));
  j["revision"] = "0123abc-not-this-one";
  std::ofstream(manifest) << j.dump(2);
  ExpectOneLineError(Merge(copy, *dir_ + "/m4"), {manifest, "revision", "0123abc-not-this-one"});
  const CliResult no_out = RunCli({"report", "--merge", shards_[0], shards_[1], shards_[2]});
  ExpectOneLineError(no_out, {"--out"});
}

}  // namespace
}  // namespace stereodock::testing
