// The YAML codec of field tables (params/field_table.h): reads a map's keys into an options
// struct with the strict rules of YamlReader (unknown keys, types, the table's ranges, each
// error naming the file, the dotted field and the line), and writes the struct's keys back
// in the table's order, so that the resolved scenario reads back to the same values.
#pragma once

#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "stereodock/io/yaml_reader.h"
#include "stereodock/params/field_table.h"

namespace stereodock::io {

/// The file keys of `table`, in its order (for YamlReader::CheckKeys).
template <typename S>
std::vector<std::string> FileKeys(const params::Table<S>& table) {
  std::vector<std::string> keys;
  for (const auto& f : table)
    if (f.in_file) keys.push_back(f.key);
  return keys;
}

/// Reads node `n`, the value of field `f` at `path`, into *s (type, range, choice checked).
template <typename S>
void ReadField(const YamlReader& r, const YAML::Node& n, const std::string& path, const params::Field<S>& f, S* s) {
  double v = 0.0;
  switch (f.kind) {
    case params::Kind::kBool: v = r.Bool(n, path) ? 1.0 : 0.0; break;
    case params::Kind::kChoice: v = r.Choice(n, path, f.choices); break;
    case params::Kind::kInteger: v = static_cast<double>(r.Integer(n, path)); break;
    case params::Kind::kNumber: v = r.Number(n, path); break;
  }
  if (f.kind == params::Kind::kNumber || f.kind == params::Kind::kInteger) {
    v *= f.scale.to_member;
    if (!f.MemberRange().Contains(v))
      r.Fail(path, f.range.Requirement() + ", got " + n.Scalar() + YamlReader::LineOf(n));
  }
  f.set(*s, v);
}

/// Reads the keys of `table` present in map `n` (already checked with FileKeys) into *s;
/// `prefix` is the map's field path ending in '.'.
template <typename S>
void ReadFields(const YamlReader& r, const YAML::Node& n, const std::string& prefix, const params::Table<S>& table,
                S* s) {
  for (const auto& f : table) {
    if (!f.in_file) continue;
    const YAML::Node x = YamlReader::Optional(n, f.key);
    if (x.IsDefined()) ReadField(r, x, prefix + f.key, f, s);
  }
}

/// The map `root[key]` (absent: nothing changes), its keys checked against the table's;
/// `prefix` is the field path of `root` ending in '.' ("" at the top: `estimator.` for the
/// map `estimator.refinement`).
template <typename S>
void ReadSection(const YamlReader& r, const YAML::Node& root, const std::string& key, const params::Table<S>& table,
                 S* s, const std::string& prefix = "") {
  const YAML::Node n = r.Map(root, key, prefix + key, FileKeys(table));
  if (n.IsDefined()) ReadFields(r, n, prefix + key + ".", table, s);
}

/// Writes one field's key and value (in file units) into the open map of `e`.
template <typename S>
void WriteField(YAML::Emitter& e, const params::Field<S>& f, const S& s) {
  const double v = f.get(s);
  e << YAML::Key << f.key << YAML::Value;
  switch (f.kind) {
    case params::Kind::kBool: e << (v != 0.0); break;
    case params::Kind::kChoice: e << f.choices.at(static_cast<std::size_t>(v)); break;
    case params::Kind::kInteger: e << static_cast<long long>(v); break;
    case params::Kind::kNumber: e << v * f.scale.to_file; break;
  }
}

/// Writes the file keys of `table` from `first` on, in its order, into the open map of `e`
/// (alternative keys are the section's own code's to write).
template <typename S>
void WriteFields(YAML::Emitter& e, const params::Table<S>& table, const S& s, std::size_t first = 0) {
  for (std::size_t i = first; i < table.size(); ++i)
    if (table[i].in_file && !table[i].alternative) WriteField(e, table[i], s);
}

/// Writes `key:` and a map of the file keys of `table` whose value in `s` differs from the one
/// in `defaults`, in the table's order; nothing when none does (a nested map of options most
/// scenarios leave alone, which then read back to the same values).
template <typename S>
void WriteChangedSection(YAML::Emitter& e, const std::string& key, const params::Table<S>& table, const S& s,
                         const S& defaults) {
  bool open = false;
  for (const auto& f : table) {
    if (!f.in_file || f.alternative || f.get(s) == f.get(defaults)) continue;
    if (!open) e << YAML::Key << key << YAML::Value << YAML::BeginMap;
    open = true;
    WriteField(e, f, s);
  }
  if (open) e << YAML::EndMap;
}

/// Writes `key:` and a map of every file key of `table`, in its order.
template <typename S>
void WriteSection(YAML::Emitter& e, const std::string& key, const params::Table<S>& table, const S& s) {
  e << YAML::Key << key << YAML::Value << YAML::BeginMap;
  WriteFields(e, table, s);
  e << YAML::EndMap;
}

}  // namespace stereodock::io
