// Sweep shards: K/N, a shard's cells, its manifest and lossless results, and their merge.
#include "stereodock/report/sweep_shard.h"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <map>

#include <nlohmann/json.hpp>

#include "stereodock/common/cpu_features.h"
#include "stereodock/common/errors.h"
#include "stereodock/io/file_util.h"

namespace stereodock::report {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

namespace {

constexpr const char* kFormat = "stereodock-sweep-shard-1";

// A whole number 1..100000 filling `s`, else -1.
int ShardNumber(const std::string& s) {
  int v = -1;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size() || v < 1 || v > 100000) return -1;
  return v;
}

// The widest SIMD kernels of this CPU (common/cpu_features.h).
std::string CpuSimd() {
#if defined(__x86_64__)
  return internal::CpuHasAvx512() ? "avx512" : internal::CpuHasAvx2() ? "avx2" : "sse2";
#else
  return "scalar";
#endif
}

// NaN (no value) is JSON null; other doubles are written with the digits that read back exactly.
ordered_json Number(double v) { return std::isnan(v) ? ordered_json(nullptr) : ordered_json(v); }
double NumberOf(const ordered_json& j) { return j.is_null() ? NAN : j.get<double>(); }

ordered_json PoseOutcomeJson(const PoseOutcome& p) {
  return ordered_json::array({p.pose, p.true_position_H.x(), p.true_position_H.y(), p.true_position_H.z(),
                              p.detected, Number(p.error_mm), Number(p.along_mm), Number(p.rotation_deg)});
}

PoseOutcome PoseOutcomeOf(const ordered_json& j) {
  PoseOutcome p;
  p.pose = j.at(0).get<int>();
  p.true_position_H = geometry::Vec3(j.at(1).get<double>(), j.at(2).get<double>(), j.at(3).get<double>());
  p.detected = j.at(4).get<bool>();
  p.error_mm = NumberOf(j.at(5));
  p.along_mm = NumberOf(j.at(6));
  p.rotation_deg = NumberOf(j.at(7));
  return p;
}

// The computed fields of a cell's result; the cell's identity (disturbance, kind, severity,
// estimator) is written for readers and checked against the sweep file on merge.
ordered_json CellResultJson(const CellResult& r) {
  ordered_json j;
  j["disturbance"] = r.disturbance;
  j["severity"] = r.severity;
  j["estimator"] = estimation::EstimatorKindName(r.estimator);
  j["marker_present"] = r.marker_present;
  j["poses"] = r.poses;
  j["detected"] = r.detected;
  j["false_locks"] = r.false_locks;
  j["detection_rate"] = Number(r.detection_rate);
  j["false_detection_rate"] = Number(r.false_detection_rate);
  j["pos_median_mm"] = Number(r.pos_median_mm);
  j["pos_p95_mm"] = Number(r.pos_p95_mm);
  j["rot_median_deg"] = Number(r.rot_median_deg);
  j["rot_p95_deg"] = Number(r.rot_p95_deg);
  j["time_ms"] = Number(r.time_ms);
  j["measure_name"] = r.measure_name;
  j["measure"] = Number(r.measure);
  j["depth_rel_median_pct"] = Number(r.depth_rel_median_pct);
  j["pred_pos_median_mm"] = Number(r.pred_pos_median_mm);
  j["pred_depth_rel_median_pct"] = Number(r.pred_depth_rel_median_pct);
  ordered_json poses = ordered_json::array();
  for (const auto& p : r.pose_outcomes) poses.push_back(PoseOutcomeJson(p));
  j["pose_outcomes"] = poses;
  return j;
}

// The result `j` of cell `cell`'s estimator `e`; `where` names the file for errors.
CellResult CellResultOf(const ordered_json& j, const SweepConfig& config, const SweepCell& cell, std::size_t e,
                        const std::string& where, const std::string& field) {
  const DisturbanceSpec& spec = config.disturbances[cell.disturbance];
  CellResult r;
  r.disturbance = spec.name;
  r.kind = spec.kind;
  r.severity = spec.severities[cell.severity];
  r.estimator = config.estimators[e];
  if (j.at("disturbance").get<std::string>() != r.disturbance || j.at("severity").get<double>() != r.severity ||
      j.at("estimator").get<std::string>() != estimation::EstimatorKindName(r.estimator))
    throw InputError(where, field, "is not the cell the sweep file has there (" + r.disturbance + " " +
                                       io::FormatDouble(r.severity) + ", " +
                                       estimation::EstimatorKindName(r.estimator) + ")");
  r.marker_present = j.at("marker_present").get<bool>();
  r.poses = j.at("poses").get<int>();
  r.detected = j.at("detected").get<int>();
  r.false_locks = j.at("false_locks").get<int>();
  r.detection_rate = NumberOf(j.at("detection_rate"));
  r.false_detection_rate = NumberOf(j.at("false_detection_rate"));
  r.pos_median_mm = NumberOf(j.at("pos_median_mm"));
  r.pos_p95_mm = NumberOf(j.at("pos_p95_mm"));
  r.rot_median_deg = NumberOf(j.at("rot_median_deg"));
  r.rot_p95_deg = NumberOf(j.at("rot_p95_deg"));
  r.time_ms = NumberOf(j.at("time_ms"));
  r.measure_name = j.at("measure_name").get<std::string>();
  r.measure = NumberOf(j.at("measure"));
  r.depth_rel_median_pct = NumberOf(j.at("depth_rel_median_pct"));
  r.pred_pos_median_mm = NumberOf(j.at("pred_pos_median_mm"));
  r.pred_depth_rel_median_pct = NumberOf(j.at("pred_depth_rel_median_pct"));
  for (const auto& p : j.at("pose_outcomes")) r.pose_outcomes.push_back(PoseOutcomeOf(p));
  return r;
}

ordered_json ManifestJson(const SweepShardManifest& m) {
  ordered_json j;
  j["format"] = kFormat;
  j["shard"] = std::to_string(m.shard.k) + "/" + std::to_string(m.shard.n);
  j["revision"] = m.revision;
  j["cpu_simd"] = m.cpu_simd;
  j["sweep_file"] = m.sweep_path;
  j["sweep_fnv1a64"] = m.sweep_hash;
  j["calibration_fnv1a64"] = m.calibration_hash;
  j["timing"] = m.timing;
  j["cells_total"] = m.cells_total;
  j["cells"] = m.cells;
  j["wall_s"] = m.wall_s;
  j["threads"] = m.threads;
  j["sweep_text"] = m.sweep_text;
  return j;
}

// A JSON file of a shard directory: parsed, an object of this format.
ordered_json ReadShardJson(const std::string& path) {
  ordered_json j;
  try {
    j = ordered_json::parse(io::ReadFileBytes(path));
  } catch (const InputError& e) {
    throw InputError(path, "", e.reason() + " (not a shard directory: write one with `stereodock sweep FILE --shard K/N --out DIR`)");
  } catch (const ordered_json::exception& e) {
    throw InputError(path, "", std::string("not valid JSON: ") + e.what());
  }
  if (!j.is_object() || !j.contains("format") || j["format"] != kFormat)
    throw InputError(path, "format", std::string("not a sweep shard file of this version (expected \"") + kFormat + "\")");
  return j;
}

SweepShardManifest ManifestOf(const ordered_json& j) {
  SweepShardManifest m;
  m.shard = ParseShardSpec(j.at("shard").get<std::string>());
  m.revision = j.at("revision").get<std::string>();
  m.cpu_simd = j.value("cpu_simd", "");
  m.sweep_path = j.at("sweep_file").get<std::string>();
  m.sweep_hash = j.at("sweep_fnv1a64").get<std::string>();
  m.calibration_hash = j.at("calibration_fnv1a64").get<std::string>();
  m.timing = j.at("timing").get<bool>();
  m.cells_total = j.at("cells_total").get<std::size_t>();
  m.cells = j.at("cells").get<std::vector<std::size_t>>();
  m.wall_s = j.at("wall_s").get<double>();
  m.threads = j.at("threads").get<int>();
  m.sweep_text = j.at("sweep_text").get<std::string>();
  return m;
}

// One shard directory's manifest; a missing or mistyped field is an InputError naming the file.
SweepShardManifest ReadManifest(const std::string& dir) {
  const std::string path = (fs::path(dir) / kShardManifestFile).string();
  const ordered_json j = ReadShardJson(path);
  try {
    return ManifestOf(j);
  } catch (const ordered_json::exception& e) {
    throw InputError(path, "", std::string("malformed manifest: ") + e.what());
  } catch (const InputError& e) {
    throw InputError(path, "shard", e.reason());
  }
}

// `m` (of `dir`) against the first shard's manifest `first` (of `first_dir`).
void CheckSameCampaign(const SweepShardManifest& m, const std::string& dir, const SweepShardManifest& first,
                       const std::string& first_dir) {
  const std::string path = (fs::path(dir) / kShardManifestFile).string();
  auto differs = [&](const std::string& field, const std::string& what, const std::string& mine,
                     const std::string& theirs) {
    throw InputError(path, field, what + " than " + first_dir + "'s (" + mine + " here, " + theirs + " there)");
  };
  if (m.sweep_hash != first.sweep_hash || m.sweep_text != first.sweep_text)
    differs("sweep_fnv1a64", "another sweep file", m.sweep_hash, first.sweep_hash);
  if (m.calibration_hash != first.calibration_hash)
    differs("calibration_fnv1a64", "another rig calibration", m.calibration_hash, first.calibration_hash);
  if (m.shard.n != first.shard.n)
    differs("shard", "another shard count N", std::to_string(m.shard.n), std::to_string(first.shard.n));
  if (m.revision != first.revision) differs("revision", "another binary revision", m.revision, first.revision);
  if (m.timing != first.timing)
    differs("timing", "another timing setting (--no-timing on one, off on the other)", m.timing ? "on" : "off",
            first.timing ? "on" : "off");
  if (m.cells_total != first.cells_total)
    differs("cells_total", "another cell count", std::to_string(m.cells_total), std::to_string(first.cells_total));
}

// The manifest's cells are the ones its K/N selects.
void CheckShardCells(const SweepShardManifest& m, const std::string& dir) {
  if (m.cells != ShardCellIndices(m.shard, m.cells_total))
    throw InputError((fs::path(dir) / kShardManifestFile).string(), "cells",
                     "are not the cells shard " + std::to_string(m.shard.k) + "/" + std::to_string(m.shard.n) +
                         " of " + std::to_string(m.cells_total) + " cells selects");
}

// DIR/shard_cells.json: cell number -> the cell's results, checked against the sweep.
void ReadShardCells(const std::string& dir, const SweepShardManifest& m, const SweepConfig& config,
                    const std::vector<SweepCell>& cells, std::vector<std::vector<CellResult>>* by_cell) {
  const std::string path = (fs::path(dir) / kShardCellsFile).string();
  const ordered_json j = ReadShardJson(path);
  try {
    const ordered_json& list = j.at("cells");
    if (list.size() != m.cells.size())
      throw InputError(path, "cells", "has " + std::to_string(list.size()) + " cells, the manifest " +
                                          std::to_string(m.cells.size()));
    for (std::size_t c = 0; c < list.size(); ++c) {
      const std::string field = "cells[" + std::to_string(c) + "]";
      const std::size_t number = list[c].at("cell").get<std::size_t>();
      const ordered_json& results = list[c].at("results");
      if (number != m.cells[c]) throw InputError(path, field + ".cell", "is not the manifest's cell");
      if (results.size() != config.estimators.size())
        throw InputError(path, field + ".results", "must hold one result per estimator of the sweep");
      for (std::size_t e = 0; e < results.size(); ++e)
        (*by_cell)[number].push_back(
            CellResultOf(results[e], config, cells[number], e, path, field + ".results[" + std::to_string(e) + "]"));
    }
  } catch (const ordered_json::exception& e) {
    throw InputError(path, "", std::string("malformed shard results: ") + e.what());
  }
}

}  // namespace

ShardSpec ParseShardSpec(const std::string& text) {
  const auto slash = text.find('/');
  const int k = slash == std::string::npos ? -1 : ShardNumber(text.substr(0, slash));
  const int n = slash == std::string::npos ? -1 : ShardNumber(text.substr(slash + 1));
  if (k < 1 || n < 1 || k > n)
    throw InputError(text, "--shard", "must be K/N with whole numbers 1 <= K <= N <= 100000 (shard K of N, e.g. 2/8)");
  return {k, n};
}

std::vector<std::size_t> ShardCellIndices(const ShardSpec& shard, std::size_t cells_total) {
  std::vector<std::size_t> out;
  for (std::size_t i = static_cast<std::size_t>(shard.k - 1); i < cells_total; i += static_cast<std::size_t>(shard.n))
    out.push_back(i);
  return out;
}

std::string Fnv1a64Hex(const std::string& bytes) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 0x100000001b3ull;
  }
  static const char* kHex = "0123456789abcdef";
  std::string out(16, '0');
  for (int i = 15; i >= 0; --i, h >>= 4) out[static_cast<std::size_t>(i)] = kHex[h & 0xf];
  return out;
}

SweepShardManifest MakeSweepShardManifest(const std::string& sweep_path, const std::string& sweep_text,
                                          const SweepConfig& config, const ShardSpec& shard,
                                          const std::string& revision) {
  SweepShardManifest m;
  m.sweep_path = sweep_path;
  m.sweep_text = sweep_text;
  m.sweep_hash = Fnv1a64Hex(sweep_text);
  if (!config.calibration.empty()) m.calibration_hash = Fnv1a64Hex(io::ReadFileBytes(config.calibration));
  m.shard = shard;
  m.cells_total = SweepCells(config).size();
  m.cells = ShardCellIndices(shard, m.cells_total);
  m.revision = revision;
  m.cpu_simd = CpuSimd();
  return m;
}

void WriteSweepShard(const std::string& dir, const SweepShardManifest& manifest,
                     const std::vector<std::vector<CellResult>>& results) {
  ordered_json cells = ordered_json::array();
  for (std::size_t c = 0; c < results.size(); ++c) {
    ordered_json list = ordered_json::array();
    for (const auto& r : results[c]) list.push_back(CellResultJson(r));
    cells.push_back(ordered_json{{"cell", manifest.cells.at(c)}, {"results", list}});
  }
  const ordered_json file = {{"format", kFormat}, {"cells", cells}};
  io::WriteFileBytes((fs::path(dir) / kShardCellsFile).string(), file.dump() + "\n", "--out");
  io::WriteFileBytes((fs::path(dir) / kShardManifestFile).string(), ManifestJson(manifest).dump(2) + "\n", "--out");
}

MergedSweep MergeSweepShards(const std::vector<std::string>& dirs) {
  if (dirs.empty()) throw InputError("--merge", "", "needs the shard directories");
  std::vector<SweepShardManifest> manifests;
  std::map<int, std::string> dir_of_k;
  for (const auto& dir : dirs) {
    manifests.push_back(ReadManifest(dir));
    const SweepShardManifest& m = manifests.back();
    CheckShardCells(m, dir);
    if (manifests.size() > 1) CheckSameCampaign(m, dir, manifests.front(), dirs.front());
    const auto [it, fresh] = dir_of_k.emplace(m.shard.k, dir);
    if (!fresh)
      throw InputError((fs::path(dir) / kShardManifestFile).string(), "shard",
                       "shard " + std::to_string(m.shard.k) + "/" + std::to_string(m.shard.n) +
                           " given twice (also " + it->second + ")");
  }
  const SweepShardManifest& first = manifests.front();
  for (int k = 1; k <= first.shard.n; ++k)
    if (!dir_of_k.count(k))
      throw InputError("--merge", "shard", "shard " + std::to_string(k) + "/" + std::to_string(first.shard.n) +
                                               " is missing: give every shard's directory once (" +
                                               std::to_string(dirs.size()) + " given)");
  MergedSweep merged;
  merged.config = ParseSweepFile(first.sweep_text, first.sweep_path);
  const std::vector<SweepCell> cells = SweepCells(merged.config);
  if (cells.size() != first.cells_total)
    throw InputError((fs::path(dirs.front()) / kShardManifestFile).string(), "cells_total",
                     "differs from the cells of its sweep text");
  std::vector<std::vector<CellResult>> by_cell(cells.size());
  for (std::size_t d = 0; d < dirs.size(); ++d) ReadShardCells(dirs[d], manifests[d], merged.config, cells, &by_cell);
  for (const auto& cell_results : by_cell)
    merged.results.insert(merged.results.end(), cell_results.begin(), cell_results.end());
  merged.info.config_path = first.sweep_path;
  merged.info.cells_total = merged.info.cells_here = cells.size();
  merged.info.merged_shards = first.shard.n;
  merged.info.timing = first.timing;
  for (const auto& m : manifests) merged.info.wall_s += m.wall_s;
  return merged;
}

}  // namespace stereodock::report
