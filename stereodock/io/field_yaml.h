// The YAML codec of field tables (params/field_table.h): reads a map's keys into an options
// struct with the strict rules of YamlReader (unknown keys, types, the table's ranges, each
// error naming the file, the dotted field and the line), and writes the struct's keys back
// in the table's order, so that the resolved scenario reads back to the same values.
#pragma once

#include <any>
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

template <typename S>
void ReadFields(const YamlReader& r, const YAML::Node& n, const std::string& prefix, const params::Table<S>& table,
                S* s);

/// A number of field `f` at `path` in its file units, its range checked (in file units).
template <typename S>
double ReadNumber(const YamlReader& r, const YAML::Node& n, const std::string& path, const params::Field<S>& f) {
  const double v = f.kind == params::Kind::kInteger ? static_cast<double>(r.Integer(n, path)) : r.Number(n, path);
  if (!f.range.Contains(v) || !f.MemberRange().Contains(v * f.scale.to_member))
    r.Fail(path, f.range.Requirement() + ", got " + n.Scalar() + YamlReader::LineOf(n));
  return v;
}

/// A list of `f.size` numbers at `path` (each at `path[k]`), in member units.
template <typename S>
std::vector<double> ReadVector(const YamlReader& r, const YAML::Node& n, const std::string& path,
                               const params::Field<S>& f) {
  if (!n.IsSequence() || n.size() != f.size)
    r.Fail(path, "must be a list of " + std::to_string(f.size) + " numbers" + (f.shape.empty() ? "" : " " + f.shape) +
                     ", got " + (n.IsSequence() ? "a list of " + std::to_string(n.size()) : YamlReader::KindName(n)) +
                     YamlReader::LineOf(n));
  std::vector<double> v(f.size);
  for (std::size_t k = 0; k < f.size; ++k)
    v[k] = ReadNumber(r, n[k], path + "[" + std::to_string(k) + "]", f) * f.scale.to_member;
  return v;
}

/// The list of records at `path` (each a map at `path[i]`, its keys those of the record table).
template <typename S>
void ReadRecords(const YamlReader& r, const YAML::Node& n, const std::string& path, const params::Field<S>& f, S* s) {
  if (!n.IsSequence()) r.Fail(path, std::string("must be a list, got ") + YamlReader::KindName(n) + YamlReader::LineOf(n));
  const params::RecordList<S>& list = *f.records;
  std::vector<std::any> records;
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string at = path + "[" + std::to_string(i) + "]";
    const YAML::Node entry = n[i];
    if (!entry.IsMap()) r.Fail(at, "must be a map");
    r.CheckKeys(entry, at + ".", FileKeys(list.fields));
    std::any record = list.make();
    ReadFields(r, entry, at + ".", list.fields, &record);
    if (std::string key, why; list.finish && !list.finish(*s, record, &key, &why))
      r.Fail(key.empty() ? at : at + "." + key, why);
    records.push_back(std::move(record));
  }
  list.set(*s, std::move(records));
}

/// Reads node `n`, the value of field `f` at `path`, into *s (type, range, choice, keys checked).
template <typename S>
void ReadField(const YamlReader& r, const YAML::Node& n, const std::string& path, const params::Field<S>& f, S* s) {
  switch (f.kind) {
    case params::Kind::kBool: f.set(*s, r.Bool(n, path) ? 1.0 : 0.0); break;
    case params::Kind::kChoice: f.set(*s, r.Choice(n, path, f.choices)); break;
    case params::Kind::kInteger:
    case params::Kind::kNumber: f.set(*s, ReadNumber(r, n, path, f) * f.scale.to_member); break;
    case params::Kind::kText: f.set_text(*s, r.String(n, path)); break;
    case params::Kind::kVector: f.set_vector(*s, ReadVector(r, n, path, f)); break;
    case params::Kind::kMap:
      if (!n.IsMap()) r.Fail(path, std::string("must be a map, got ") + YamlReader::KindName(n) + YamlReader::LineOf(n));
      r.CheckKeys(n, path + ".", FileKeys(*f.map));
      if (f.reset) f.reset(*s);
      ReadFields(r, n, path + ".", *f.map, s);
      break;
    case params::Kind::kRecords: ReadRecords(r, n, path, f, s); break;
  }
}

/// Reads the keys of `table` present in map `n` (already checked with FileKeys) into *s, in
/// the table's order (a required key absent is an error); `prefix` is the map's field path
/// ending in '.'.
template <typename S>
void ReadFields(const YamlReader& r, const YAML::Node& n, const std::string& prefix, const params::Table<S>& table,
                S* s) {
  for (const auto& f : table) {
    if (!f.in_file) continue;
    if (f.required) {
      const YAML::Node x = n[f.key];
      if (!x.IsDefined()) r.Fail(prefix + f.key, f.missing == "missing" ? "missing" + YamlReader::LineOf(n) : f.missing);
      if (x.IsNull()) r.Fail(prefix + f.key, "has no value" + YamlReader::LineOf(x));
    }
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

template <typename S>
void WriteFields(YAML::Emitter& e, const params::Table<S>& table, const S& s, std::size_t first = 0,
                 std::size_t last = static_cast<std::size_t>(-1));

/// Writes one field's key and value (in file units) into the open map of `e`.
template <typename S>
void WriteField(YAML::Emitter& e, const params::Field<S>& f, const S& s) {
  e << YAML::Key << f.key << YAML::Value;
  switch (f.kind) {
    case params::Kind::kBool: e << (f.get(s) != 0.0); break;
    case params::Kind::kChoice: e << f.choices.at(static_cast<std::size_t>(f.get(s))); break;
    case params::Kind::kInteger: e << static_cast<long long>(f.get(s)); break;
    case params::Kind::kNumber: e << f.scale.ToFile(f.get(s)); break;
    case params::Kind::kText: e << f.get_text(s); break;
    case params::Kind::kVector:
      e << YAML::Flow << YAML::BeginSeq;
      for (double v : f.get_vector(s)) e << f.scale.ToFile(v);
      e << YAML::EndSeq;
      break;
    case params::Kind::kMap:
      e << YAML::BeginMap;
      WriteFields(e, *f.map, s);
      e << YAML::EndMap;
      break;
    case params::Kind::kRecords:
      e << YAML::BeginSeq;
      for (const std::any& record : f.records->get(s)) {
        e << YAML::BeginMap;
        WriteFields(e, f.records->fields, record);
        e << YAML::EndMap;
      }
      e << YAML::EndSeq;
      break;
  }
}

/// Writes the file keys of `table` in [first, last), in its order, into the open map of `e`
/// (alternative keys are the section's own code's to write; a key written only under a
/// condition only when it holds).
template <typename S>
void WriteFields(YAML::Emitter& e, const params::Table<S>& table, const S& s, std::size_t first, std::size_t last) {
  for (std::size_t i = first; i < table.size() && i < last; ++i) {
    const params::Field<S>& f = table[i];
    if (f.in_file && !f.alternative && (!f.written_if || f.written_if(s))) WriteField(e, f, s);
  }
}

/// Writes `key:` and a map of the scalar file keys (number, integer, flag, choice) of `table`
/// whose value in `s` differs from the one in `defaults`, in the table's order; nothing when none does (a nested map of options most
/// scenarios leave alone, which then read back to the same values).
template <typename S>
void WriteChangedSection(YAML::Emitter& e, const std::string& key, const params::Table<S>& table, const S& s,
                         const S& defaults) {
  bool open = false;
  for (const auto& f : table) {
    if (!f.in_file || f.alternative || !f.get || f.get(s) == f.get(defaults)) continue;  // scalar rows only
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
