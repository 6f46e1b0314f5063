// Suite shards: a shard's manifest and lossless results, and their merge (suite_shard.h).
#include "stereodock/report/suite_shard.h"

#include <cmath>
#include <filesystem>
#include <map>
#include <utility>

#include <nlohmann/json.hpp>

#include "stereodock/common/errors.h"
#include "stereodock/io/file_util.h"
#include "stereodock/io/yaml_overrides.h"
#include "stereodock/sim/scenario_io.h"

namespace stereodock::report {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

namespace {

constexpr const char* kFormat = "stereodock-suite-shard-2";  // 2: scenarios_fnv1a64

// NaN (no value) is null, ±∞ the strings "inf" and "-inf"; other doubles are written with
// the digits that read back exactly.
ordered_json Number(double v) {
  if (std::isnan(v)) return nullptr;
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return v;
}

double NumberOf(const ordered_json& j) {
  if (j.is_null()) return NAN;
  if (j.is_string()) {
    if (j == "inf") return INFINITY;
    if (j == "-inf") return -INFINITY;
    throw InputError("", "", "a number must be a number, null, \"inf\" or \"-inf\"");
  }
  return j.get<double>();
}

ordered_json ResultJson(std::size_t number, const SuiteRunResult& r) {
  ordered_json j;
  j["run"] = number;
  j["cell"] = r.cell;
  j["seed"] = r.seed;
  j["outcome"] = r.outcome;
  ordered_json values = ordered_json::array();
  for (double v : r.values) values.push_back(Number(v));
  j["values"] = values;
  j["texts"] = r.texts;
  return j;
}

ordered_json ManifestJson(const SuiteShardManifest& m) {
  ordered_json j;
  j["format"] = kFormat;
  j["shard"] = std::to_string(m.shard.k) + "/" + std::to_string(m.shard.n);
  j["revision"] = m.revision;
  j["suite_file"] = m.suite_path;
  j["suite_fnv1a64"] = m.suite_hash;
  j["scenarios_fnv1a64"] = m.scenarios_hash;
  j["runs_total"] = m.runs_total;
  j["runs"] = m.runs;
  j["seeds"] = m.seeds;
  j["sets"] = m.sets;
  j["command"] = m.command;
  j["wall_s"] = m.wall_s;
  j["threads"] = m.threads;
  j["suite_text"] = m.suite_text;
  return j;
}

// DIR/suite_shard.json parsed: an object of this format.
ordered_json ReadShardFile(const std::string& path) {
  ordered_json j;
  try {
    j = ordered_json::parse(io::ReadFileBytes(path));
  } catch (const InputError& e) {
    throw InputError(path, "", e.reason() + " (not a suite shard: write one with `stereodock report --suite FILE --shard K/N --out DIR`)");
  } catch (const ordered_json::exception& e) {
    throw InputError(path, "", std::string("not valid JSON: ") + e.what());
  }
  if (!j.is_object() || !j.contains("format") || j["format"] != kFormat)
    throw InputError(path, "format", std::string("not a suite shard file of this version (expected \"") + kFormat + "\")");
  return j;
}

SuiteShardManifest ManifestOf(const ordered_json& j, const std::string& path) {
  SuiteShardManifest m;
  try {
    m.shard = ParseShardSpec(j.at("shard").get<std::string>());
  } catch (const InputError& e) {
    throw InputError(path, "shard", e.reason());
  }
  try {
    m.revision = j.at("revision").get<std::string>();
    m.suite_path = j.at("suite_file").get<std::string>();
    m.suite_hash = j.at("suite_fnv1a64").get<std::string>();
    m.scenarios_hash = j.at("scenarios_fnv1a64").get<std::string>();
    m.runs_total = j.at("runs_total").get<std::size_t>();
    m.runs = j.at("runs").get<std::vector<std::size_t>>();
    m.seeds = j.at("seeds").get<int>();
    m.sets = j.at("sets").get<std::vector<std::string>>();
    m.command = j.at("command").get<std::string>();
    m.wall_s = j.at("wall_s").get<double>();
    m.threads = j.at("threads").get<int>();
    m.suite_text = j.at("suite_text").get<std::string>();
  } catch (const ordered_json::exception& e) {
    throw InputError(path, "", std::string("malformed manifest: ") + e.what());
  }
  if (Fnv1a64Hex(m.suite_text) != m.suite_hash) throw InputError(path, "suite_fnv1a64", "is not the hash of suite_text");
  if (m.runs != ShardCellIndices(m.shard, m.runs_total))
    throw InputError(path, "runs", "are not the runs shard " + std::to_string(m.shard.k) + "/" + std::to_string(m.shard.n) +
                                       " of " + std::to_string(m.runs_total) + " runs selects");
  return m;
}

// Fails unless shard `m` (read from `path`) agrees with the first shard `first` (from `first_path`).
void CheckSameSuite(const SuiteShardManifest& m, const std::string& path, const SuiteShardManifest& first,
                    const std::string& first_path) {
  auto differ = [&](const std::string& field, const std::string& what) {
    throw InputError(path, field, what + " than " + first_path + "'s: the shards are not of one run of one suite");
  };
  if (m.suite_text != first.suite_text) differ("suite_text", "another suite file");
  if (m.suite_path != first.suite_path) differ("suite_file", "another suite path");
  if (m.scenarios_hash != first.scenarios_hash) differ("scenarios_fnv1a64", "other scenarios");
  if (m.shard.n != first.shard.n) differ("shard", "another number of shards");
  if (m.runs_total != first.runs_total) differ("runs_total", "another number of runs");
  if (m.seeds != first.seeds) differ("seeds", "other seeds");
  if (m.sets != first.sets) differ("sets", "other --set options");
  if (m.command != first.command) differ("command", "another command");
  if (m.revision != first.revision) differ("revision", "another revision of the code");
}

// The shard's results, checked against the plan: run number j's cell and seed, a value and
// a text per column.
std::vector<std::pair<std::size_t, SuiteRunResult>> ResultsOf(const ordered_json& j, const std::string& path,
                                                              const SuiteShardManifest& m, const SuiteConfig& config,
                                                              const std::vector<std::pair<std::size_t, std::uint64_t>>& plan_runs) {
  std::vector<std::pair<std::size_t, SuiteRunResult>> out;
  try {
    const ordered_json& list = j.at("results");
    if (list.size() != m.runs.size())
      throw InputError(path, "results", "has " + std::to_string(list.size()) + " runs, the manifest " +
                                            std::to_string(m.runs.size()));
    for (std::size_t i = 0; i < list.size(); ++i) {
      const ordered_json& e = list.at(i);
      const std::string field = "results[" + std::to_string(i) + "]";
      const std::size_t number = e.at("run").get<std::size_t>();
      SuiteRunResult r;
      r.cell = e.at("cell").get<std::size_t>();
      r.seed = e.at("seed").get<std::uint64_t>();
      if (number != m.runs[i] || plan_runs.at(number) != std::make_pair(r.cell, r.seed))
        throw InputError(path, field, "is not the run the suite's plan has there");
      r.outcome = e.at("outcome").get<std::string>();
      for (const auto& v : e.at("values")) r.values.push_back(NumberOf(v));
      r.texts = e.at("texts").get<std::vector<std::string>>();
      if (r.values.size() != config.columns.size() || r.texts.size() != config.columns.size())
        throw InputError(path, field, "must hold one value and one text per column of the suite");
      out.emplace_back(number, std::move(r));
    }
  } catch (const ordered_json::exception& e) {
    throw InputError(path, "results", std::string("malformed shard results: ") + e.what());
  } catch (const InputError& e) {
    if (!e.file().empty()) throw;
    throw InputError(path, "results", e.reason());
  }
  return out;
}

}  // namespace

std::string ResolvedScenariosHash(const SuitePlan& plan) {
  std::string all;
  for (const SuiteCell& cell : plan.cells) all += sim::FormatScenario(cell.resolved) + "\n---\n";
  return Fnv1a64Hex(all);
}

void WriteSuiteShard(const std::string& dir, const SuiteShardManifest& manifest, const std::vector<SuiteRunResult>& results) {
  ordered_json j = ManifestJson(manifest);
  ordered_json list = ordered_json::array();
  for (std::size_t i = 0; i < results.size(); ++i)
    list.push_back(ResultJson(i < manifest.runs.size() ? manifest.runs[i] : i, results[i]));
  j["results"] = list;
  io::WriteFileBytes((fs::path(dir) / kSuiteShardFile).string(), j.dump(1) + "\n", "--out");
}

bool IsSuiteShardDir(const std::string& dir) { return fs::is_regular_file(fs::path(dir) / kSuiteShardFile); }

MergedSuite MergeSuiteShards(const std::vector<std::string>& dirs, const std::string& scenarios_dir) {
  if (dirs.empty()) throw InputError("--merge", "", "needs the shard directories");
  std::vector<ordered_json> files;
  std::vector<SuiteShardManifest> manifests;
  std::vector<std::string> paths;
  std::map<int, std::size_t> by_k;
  for (const std::string& dir : dirs) {
    paths.push_back((fs::path(dir) / kSuiteShardFile).string());
    files.push_back(ReadShardFile(paths.back()));
    manifests.push_back(ManifestOf(files.back(), paths.back()));
    CheckSameSuite(manifests.back(), paths.back(), manifests.front(), paths.front());
    if (!by_k.emplace(manifests.back().shard.k, manifests.size() - 1).second)
      throw InputError(paths.back(), "shard", "shard " + std::to_string(manifests.back().shard.k) + " given twice");
  }
  const int n = manifests.front().shard.n;
  for (int k = 1; k <= n; ++k)
    if (!by_k.count(k))
      throw InputError("--merge", "shard", "shard " + std::to_string(k) + "/" + std::to_string(n) + " is missing");
  MergedSuite merged;
  merged.manifest = manifests.front();
  const SuiteShardManifest& m = merged.manifest;
  merged.config = ParseSuite(m.suite_text, m.suite_path, scenarios_dir);
  SuiteOptions o;
  o.seeds = m.seeds;
  o.overrides = io::ParseYamlOverrides(m.sets);
  merged.plan = PlanSuite(merged.config, m.suite_path, o);
  if (merged.plan.runs != m.runs_total)
    throw InputError(paths.front(), "runs_total", "is " + std::to_string(m.runs_total) + ", the suite's plan now has " +
                                                      std::to_string(merged.plan.runs) + " runs");
  if (ResolvedScenariosHash(merged.plan) != m.scenarios_hash)
    throw InputError(paths.front(), "scenarios_fnv1a64",
                     "the suite's scenarios resolve differently now than when the shards ran (a scenario file changed)");
  std::vector<std::pair<std::size_t, std::uint64_t>> plan_runs;
  for (std::size_t c = 0; c < merged.plan.cells.size(); ++c)
    for (int k = 1; k <= merged.plan.cells[c].seeds; ++k) plan_runs.emplace_back(c, static_cast<std::uint64_t>(k));
  merged.runs.resize(m.runs_total);
  for (std::size_t s = 0; s < files.size(); ++s)
    for (auto& [number, r] : ResultsOf(files[s], paths[s], manifests[s], merged.config, plan_runs))
      merged.runs[number] = std::move(r);
  return merged;
}

}  // namespace stereodock::report
