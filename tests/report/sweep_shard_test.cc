// Sweep shards (report/sweep_shard.h): K/N reads only whole numbers 1 <= K <= N; the shards'
// cells cover every cell exactly once; results survive the shard files bit for bit (random
// values, NaN included); a cell's results do not depend on which evaluator or thread ran it;
// the merge refuses shards that do not belong together, naming the directory and field.
#include "stereodock/report/sweep_shard.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>

#include <nlohmann/json.hpp>

#include "stereodock/common/errors.h"
#include "stereodock/io/file_util.h"
#include "stereodock/world/world.h"
#include "tests/test_util.h"

namespace stereodock::report {
namespace {

namespace fs = std::filesystem;

std::string ShardSweepPath() { return std::string(STEREODOCK_TEST_DATA_DIR) + "/sweeps/shard.yaml"; }

TEST(SweepShard, ParsesKOverN) {
  const ShardSpec s = ParseShardSpec("2/7");
  EXPECT_EQ(s.k, 2);
  EXPECT_EQ(s.n, 7);
  EXPECT_EQ(ParseShardSpec("1/1").n, 1);
}

TEST(SweepShard, BadShardIsAnInputErrorNamingTheOption) {
  for (const char* bad : {"0/3", "4/3", "1/0", "junk", "", "/", "1/", "/3", "1/3/2", "-1/3", "1.5/3", "1/3x",
                          " 1/3", "1/100001", "99999999999/3"}) {
    try {
      ParseShardSpec(bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), "--shard") << bad;
      EXPECT_EQ(e.file(), bad);
    }
  }
}

TEST(SweepShard, ShardsCoverEveryCellOnce) {
  std::mt19937_64 rng(17);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = std::uniform_int_distribution<int>(1, 40)(rng);
    const std::size_t cells = std::uniform_int_distribution<std::size_t>(0, 120)(rng);
    std::vector<int> seen(cells, 0);
    std::size_t largest = 0, smallest = cells + 1;
    for (int k = 1; k <= n; ++k) {
      const auto mine = ShardCellIndices({k, n}, cells);
      EXPECT_TRUE(std::is_sorted(mine.begin(), mine.end()));
      for (std::size_t i : mine) {
        ASSERT_LT(i, cells);
        ++seen[i];
      }
      largest = std::max(largest, mine.size());
      smallest = std::min(smallest, mine.size());
    }
    for (std::size_t i = 0; i < cells; ++i) EXPECT_EQ(seen[i], 1) << "cell " << i << " of " << cells << ", N " << n;
    EXPECT_LE(largest - smallest, 1u) << "round robin: shard sizes differ by at most one";
  }
}

TEST(SweepShard, Fnv1a64MatchesThePublishedVectors) {
  // The FNV reference test vectors (Fowler, Noll, Vo: FNV-1a 64 of "" and "a").
  EXPECT_EQ(Fnv1a64Hex(""), "cbf29ce484222325");
  EXPECT_EQ(Fnv1a64Hex("a"), "af63dc4c8601ec8c");
  EXPECT_NE(Fnv1a64Hex("seed: 1\n"), Fnv1a64Hex("seed: 2\n"));
}

// Random results of the sweep's cells: doubles of every size, NaN where a field can lack a value.
std::vector<std::vector<CellResult>> RandomResults(const SweepConfig& config, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto value = [&] { return u(rng) < -0.8 ? NAN : std::ldexp(u(rng), static_cast<int>(40 * u(rng))); };
  std::vector<std::vector<CellResult>> out;
  for (const SweepCell& cell : SweepCells(config)) {
    const DisturbanceSpec& spec = config.disturbances[cell.disturbance];
    std::vector<CellResult> results;
    for (const auto kind : config.estimators) {
      CellResult r;
      r.disturbance = spec.name;
      r.kind = spec.kind;
      r.severity = spec.severities[cell.severity];
      r.estimator = kind;
      r.marker_present = u(rng) > 0;
      r.poses = config.poses;
      r.detected = static_cast<int>(rng() % 3);
      r.false_locks = static_cast<int>(rng() % 2);
      r.detection_rate = value();
      r.false_detection_rate = value();
      r.pos_median_mm = value();
      r.pos_p95_mm = value();
      r.rot_median_deg = value();
      r.rot_p95_deg = value();
      r.time_ms = value();
      r.measure_name = u(rng) > 0 ? "hidden_fraction" : "";
      r.measure = value();
      r.depth_rel_median_pct = value();
      r.pred_pos_median_mm = value();
      r.pred_depth_rel_median_pct = value();
      for (int p = 0; p < config.poses; ++p) {
        PoseOutcome o;
        o.pose = p;
        o.true_position_H = geometry::Vec3(u(rng), u(rng), 1e-9 * u(rng));
        o.detected = u(rng) > 0;
        o.error_mm = value();
        o.along_mm = value();
        o.rotation_deg = value();
        r.pose_outcomes.push_back(o);
      }
      results.push_back(r);
    }
    out.push_back(results);
  }
  return out;
}

// Writes shard K/N of `results` (all cells) into dir/K; returns the directories.
std::vector<std::string> WriteShards(const std::string& dir, const std::string& text, const SweepConfig& config,
                                     const std::vector<std::vector<CellResult>>& results, int n,
                                     bool timing = true) {
  std::vector<std::string> dirs;
  for (int k = 1; k <= n; ++k) {
    SweepShardManifest m = MakeSweepShardManifest(ShardSweepPath(), text, config, {k, n}, "rev-test");
    m.timing = timing;
    m.wall_s = 1.5 * k;
    std::vector<std::vector<CellResult>> mine;
    for (std::size_t i : m.cells) mine.push_back(results[i]);
    dirs.push_back(dir + "/" + std::to_string(k));
    fs::create_directories(dirs.back());
    WriteSweepShard(dirs.back(), m, mine);
  }
  return dirs;
}

std::vector<CellResult> Flat(const std::vector<std::vector<CellResult>>& per_cell) {
  std::vector<CellResult> all;
  for (const auto& c : per_cell) all.insert(all.end(), c.begin(), c.end());
  return all;
}

TEST(SweepShard, ResultsSurviveTheShardFilesBitForBit) {
  const std::string text = io::ReadFileBytes(ShardSweepPath());
  const SweepConfig config = ParseSweepFile(text, ShardSweepPath());
  std::mt19937_64 rng(5);
  for (int n : {1, 2, 3, 4, 6}) {
    const auto results = RandomResults(config, rng);
    const std::string dir = stereodock::testing::MakeTempDir("sweep_shard_roundtrip") + "/n" + std::to_string(n);
    auto dirs = WriteShards(dir, text, config, results, n, /*timing=*/false);
    std::reverse(dirs.begin(), dirs.end());  // any order
    const MergedSweep merged = MergeSweepShards(dirs);
    const auto all = Flat(results);
    ASSERT_EQ(merged.results.size(), all.size());
    for (std::size_t i = 0; i < all.size(); ++i) {
      const CellResult &a = all[i], &b = merged.results[i];
      auto same = [](double x, double y) { return (std::isnan(x) && std::isnan(y)) || x == y; };
      EXPECT_TRUE(same(a.pos_median_mm, b.pos_median_mm) && same(a.pos_p95_mm, b.pos_p95_mm) &&
                  same(a.rot_median_deg, b.rot_median_deg) && same(a.measure, b.measure) &&
                  same(a.depth_rel_median_pct, b.depth_rel_median_pct) && same(a.time_ms, b.time_ms) &&
                  same(a.pred_depth_rel_median_pct, b.pred_depth_rel_median_pct))
          << "result " << i;
      ASSERT_EQ(a.pose_outcomes.size(), b.pose_outcomes.size());
      for (std::size_t p = 0; p < a.pose_outcomes.size(); ++p) {
        EXPECT_EQ(a.pose_outcomes[p].true_position_H, b.pose_outcomes[p].true_position_H);
        EXPECT_TRUE(same(a.pose_outcomes[p].error_mm, b.pose_outcomes[p].error_mm));
      }
    }
    SweepRunInfo one;
    one.config_path = ShardSweepPath();
    one.cells_total = one.cells_here = SweepCells(config).size();
    one.timing = false;
    const SweepFiles want = FormatSweepFiles(one, config, all);
    const SweepFiles got = FormatSweepFiles(merged.info, merged.config, merged.results);
    EXPECT_EQ(got.csv, want.csv);
    EXPECT_EQ(got.poses_csv, want.poses_csv);
    EXPECT_EQ(got.markdown, want.markdown);
  }
}

TEST(SweepShard, ACellsResultsDoNotDependOnTheRunThatHadIt) {
  const SweepConfig config = LoadSweepConfig(ShardSweepPath());
  const auto rig = geometry::StereoRig::Default();
  const std::vector<SweepCell> cells = SweepCells(config);
  const auto whole = RunSweepCells(SweepEvaluator(config, rig, world::DefaultWorld()), config, cells, 2);
  SweepRunInfo info;
  info.timing = false;
  for (int k = 1; k <= 3; ++k) {
    const SweepEvaluator own(config, rig, world::DefaultWorld());  // as in another process
    std::vector<SweepCell> mine;
    const auto indices = ShardCellIndices({k, 3}, cells.size());
    for (std::size_t i : indices) mine.push_back(cells[i]);
    const auto part = RunSweepCells(own, config, mine, 1);
    for (std::size_t j = 0; j < indices.size(); ++j)
      EXPECT_EQ(FormatSweepFiles(info, config, part[j]).poses_csv + FormatSweepFiles(info, config, part[j]).csv,
                FormatSweepFiles(info, config, whole[indices[j]]).poses_csv +
                    FormatSweepFiles(info, config, whole[indices[j]]).csv)
          << "cell " << indices[j];
  }
}

// The message of the merge's InputError, "" when it merged.
std::string MergeError(const std::vector<std::string>& dirs) {
  try {
    MergeSweepShards(dirs);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// Rewrites one field of dir's manifest.
void EditManifest(const std::string& dir, const std::string& key, const nlohmann::json& value) {
  const std::string path = dir + "/" + kShardManifestFile;
  auto j = nlohmann::ordered_json::parse(io::ReadFileBytes(path));
  j[key] = value;
  io::WriteFileBytes(path, j.dump(2));
}

TEST(SweepShard, MergeRefusesShardsThatDoNotBelongTogether) {
  const std::string text = io::ReadFileBytes(ShardSweepPath());
  const SweepConfig config = ParseSweepFile(text, ShardSweepPath());
  std::mt19937_64 rng(9);
  const auto results = RandomResults(config, rng);
  const std::string base = stereodock::testing::MakeTempDir("sweep_shard_bad");
  int serial = 0;
  auto fresh = [&](int n) { return WriteShards(base + "/" + std::to_string(serial++), text, config, results, n); };
  auto expect = [](const std::string& e, const std::string& where, const std::string& field, const std::string& why) {
    EXPECT_NE(e.find(where), std::string::npos) << e;
    EXPECT_NE(e.find(field), std::string::npos) << e;
    EXPECT_NE(e.find(why), std::string::npos) << e;
  };
  {
    const auto d = fresh(3);
    expect(MergeError({d[0], d[2]}), "--merge", "shard", "shard 2/3 is missing");
    expect(MergeError({d[0], d[1], d[2], d[1]}), d[1] + "/shard_manifest.json", "shard", "given twice");
    expect(MergeError({d[0], d[1], base + "/nowhere"}), base + "/nowhere/shard_manifest.json", "", "not a shard directory");
  }
  {
    const auto d = fresh(3), e = fresh(2);
    expect(MergeError({d[0], d[1], e[1]}), e[1] + "/shard_manifest.json", "shard", "another shard count N");
  }
  {
    const auto d = fresh(3);
    EditManifest(d[2], "revision", "other-rev");
    expect(MergeError(d), d[2] + "/shard_manifest.json", "revision", "another binary revision");
  }
  {
    const auto d = fresh(3);
    EditManifest(d[1], "sweep_text", text + "# edited\n");
    EditManifest(d[1], "sweep_fnv1a64", Fnv1a64Hex(text + "# edited\n"));
    expect(MergeError(d), d[1] + "/shard_manifest.json", "sweep_fnv1a64", "another sweep file");
  }
  {
    const auto d = fresh(3);
    EditManifest(d[1], "timing", false);
    expect(MergeError(d), d[1] + "/shard_manifest.json", "timing", "another timing setting");
  }
  {
    const auto d = fresh(3);
    EditManifest(d[0], "cells", nlohmann::json::array({0, 2}));
    expect(MergeError(d), d[0] + "/shard_manifest.json", "cells", "are not the cells shard 1/3");
  }
  {
    const auto d = fresh(3);
    EditManifest(d[0], "format", "something-else");
    expect(MergeError(d), d[0] + "/shard_manifest.json", "format", "not a sweep shard file");
  }
  {
    const auto d = fresh(3);
    io::WriteFileBytes(d[1] + "/" + kShardCellsFile, "{\"format\": \"stereodock-sweep-shard-1\", \"cells\": [");
    expect(MergeError(d), d[1] + "/shard_cells.json", "", "not valid JSON");
  }
  EXPECT_EQ(MergeError(fresh(3)), "");
}

}  // namespace
}  // namespace stereodock::report
