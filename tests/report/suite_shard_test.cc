// report::Suite as shards (report/suite_shard.h): a tiny suite of short runs run as three
// shards (one of them empty of a cell's seeds, shards of unequal size) and merged gives the
// one-process CSV and Markdown byte for byte; shards that do not belong together, a missing
// or repeated shard and a tampered result are InputErrors naming the shard's file and field.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "stereodock/common/errors.h"
#include "stereodock/io/file_util.h"
#include "stereodock/report/suite.h"
#include "stereodock/report/suite_run.h"
#include "stereodock/report/suite_shard.h"
#include "tests/test_util.h"
#include "stereodock_source_dir.h"

namespace stereodock::report {
namespace {

namespace fs = std::filesystem;

const std::string kScenarios = STEREODOCK_SOURCE_DIR "/scenarios";

// Five runs: short × a (seeds 1, 2), short × b (seed 1), shorter × a (seeds 1, 2).
std::string TinySuite(const std::string& dir) {
  std::ofstream(dir + "/short.yaml") << "name: short\nmode: regulate\nduration_s: 0.3\nseed: 2\n"
                                        "start: {position_m: [0.63, 0.02, 0.43], yaw_deg: 2}\n"
                                        "estimator: {generations: 4}\n";
  const std::string path = dir + "/tiny.yaml";
  std::ofstream(path) << "name: tiny\nseeds: 2\n"
                         "scenarios:\n  - short.yaml\n  - {name: shorter, file: short.yaml, set: [duration_s=0.2]}\n"
                         "variants:\n  - {name: a}\n  - {name: b, set: [controller.sway_law=pd], scenarios: [short], seeds: 1}\n"
                         "columns:\n  - {metric: detected, reduce: sum}\n  - {metric: fitness, reduce: max, stats: [median, max]}\n"
                         "  - {metric: true_e_y_mm, reduce: rms}\n  - transitions\n";
  return path;
}

struct Files {
  std::string csv, md;
};

SuiteDocInfo Info(const std::string& suite) { return {suite, "stereodock report --suite " + suite, "rev-1", {}}; }

// Runs shard K/N of `suite` into dir/K and writes its suite_shard.json.
void RunShard(const std::string& suite, int k, int n, const std::string& dir) {
  const SuiteConfig c = LoadSuite(suite, kScenarios);
  SuiteOptions o;
  o.shard = {k, n};
  const SuitePlan plan = PlanSuite(c, suite, o);
  SuiteShardManifest m;
  m.suite_path = suite;
  m.suite_text = io::ReadFileBytes(suite);
  m.suite_hash = Fnv1a64Hex(m.suite_text);
  m.scenarios_hash = ResolvedScenariosHash(plan);
  m.shard = o.shard;
  m.runs_total = plan.runs;
  m.runs = ShardCellIndices(o.shard, plan.runs);
  m.command = Info(suite).command;
  m.revision = Info(suite).revision;
  fs::create_directories(dir + "/" + std::to_string(k));
  WriteSuiteShard(dir + "/" + std::to_string(k), m, RunSuite(c, plan, o));
}

Files Merge(const std::vector<std::string>& dirs) {
  const MergedSuite m = MergeSuiteShards(dirs, kScenarios);
  const SuiteDocInfo info{m.manifest.suite_path, m.manifest.command, m.manifest.revision, m.manifest.sets};
  return {FormatSuiteCsv(m.config, m.plan, m.runs), FormatSuiteMarkdown(m.config, m.plan, m.runs, info)};
}

void ExpectMergeError(const std::vector<std::string>& dirs, const std::string& file_part, const std::string& field) {
  try {
    Merge(dirs);
    ADD_FAILURE() << "no error for " << field;
  } catch (const InputError& e) {
    EXPECT_NE(e.file().find(file_part), std::string::npos) << e.what();
    EXPECT_EQ(e.field(), field) << e.what();
  }
}

class SuiteShardTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(testing::MakeTempDir("suite_shard"));
    suite_ = new std::string(TinySuite(*dir_));
    const SuiteConfig c = LoadSuite(*suite_, kScenarios);
    const SuitePlan plan = PlanSuite(c, *suite_, {});
    const auto runs = RunSuite(c, plan, {});
    whole_ = new Files{FormatSuiteCsv(c, plan, runs), FormatSuiteMarkdown(c, plan, runs, Info(*suite_))};
    for (int k = 1; k <= 3; ++k) RunShard(*suite_, k, 3, *dir_ + "/of3");
  }
  static void TearDownTestSuite() {
    delete dir_;
    delete suite_;
    delete whole_;
  }
  static std::string Shard(int k) { return *dir_ + "/of3/" + std::to_string(k); }
  static std::string* dir_;
  static std::string* suite_;
  static Files* whole_;
};
std::string* SuiteShardTest::dir_ = nullptr;
std::string* SuiteShardTest::suite_ = nullptr;
Files* SuiteShardTest::whole_ = nullptr;

TEST_F(SuiteShardTest, MergedShardsAreByteIdenticalToOneProcess) {
  const Files merged = Merge({Shard(3), Shard(1), Shard(2)});  // any order
  EXPECT_EQ(merged.csv, whole_->csv);
  EXPECT_EQ(merged.md, whole_->md);
  EXPECT_EQ(std::count(merged.csv.begin(), merged.csv.end(), '\n'), 6);  // the header and five runs
}

TEST_F(SuiteShardTest, ShardsThatDoNotBelongTogetherAreErrorsNamingTheField) {
  ExpectMergeError({Shard(1), Shard(2)}, "--merge", "shard");            // 3/3 missing
  ExpectMergeError({Shard(1), Shard(1), Shard(2)}, "suite_shard.json", "shard");  // 1/3 twice
  RunShard(*suite_, 1, 2, *dir_ + "/of2");
  ExpectMergeError({Shard(1), *dir_ + "/of2/1"}, "of2/1/suite_shard.json", "shard");  // another N
  // A result moved to another run number.
  const std::string bad = *dir_ + "/bad";
  fs::create_directories(bad);
  std::string text = io::ReadFileBytes(Shard(2) + "/suite_shard.json");
  const std::size_t at = text.find("\"seed\": 2");
  ASSERT_NE(at, std::string::npos) << text;
  text.replace(at, 9, "\"seed\": 1");
  io::WriteFileBytes(bad + "/suite_shard.json", text);
  ExpectMergeError({Shard(1), bad, Shard(3)}, "bad/suite_shard.json", "results[0]");
  ExpectMergeError({Shard(1), *dir_ + "/nothing", Shard(3)}, "nothing/suite_shard.json", "");
}

// The suite text alone does not fix a run: a scenario file it names, edited after a shard ran,
// is an error of the merge, and so are shards that ran on different scenario files.
TEST(SuiteShardScenarios, AScenarioFileEditedBetweenShardsOrBeforeTheMergeIsAnError) {
  const std::string dir = testing::MakeTempDir("suite_shard_scenarios");
  const std::string suite = TinySuite(dir);
  RunShard(suite, 1, 2, dir + "/of2");
  std::string text = io::ReadFileBytes(dir + "/short.yaml");
  const std::size_t at = text.find("duration_s: 0.3");
  ASSERT_NE(at, std::string::npos) << text;
  text.replace(at, 15, "duration_s: 0.25");
  io::WriteFileBytes(dir + "/short.yaml", text);
  RunShard(suite, 2, 2, dir + "/of2");  // on the edited file
  for (const auto& dirs : {std::vector<std::string>{dir + "/of2/1", dir + "/of2/2"},
                           std::vector<std::string>{dir + "/of2/2", dir + "/of2/1"}}) {
    try {
      MergeSuiteShards(dirs, kScenarios);
      ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), "scenarios_fnv1a64") << e.what();
      EXPECT_NE(e.file().find(dirs[1].substr(dir.size())), std::string::npos) << e.what();
    }
  }
  RunShard(suite, 1, 2, dir + "/of2");  // both shards now on the edited file: they merge ...
  EXPECT_NO_THROW(MergeSuiteShards({dir + "/of2/1", dir + "/of2/2"}, kScenarios));
  text.replace(text.find("seed: 2"), 7, "seed: 3");
  io::WriteFileBytes(dir + "/short.yaml", text);  // ... until the file changes again
  try {
    MergeSuiteShards({dir + "/of2/1", dir + "/of2/2"}, kScenarios);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "scenarios_fnv1a64") << e.what();
    EXPECT_NE(std::string(e.what()).find("scenario file changed"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace stereodock::report
