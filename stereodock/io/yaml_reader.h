// Strict YAML reading shared by the configuration readers (scenarios; marker files use the
// same rules): unknown and duplicate keys are errors, numbers must be numbers (a quoted "1"
// is a string), every error is an InputError naming the file and the dotted field path
// (e.g. `disturbances.pushes[1].axis`) with the YAML line.
#pragma once

#include <initializer_list>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "stereodock/geometry/pose.h"

namespace stereodock::io {

class YamlReader {
 public:
  /// `source`: the file name used in error messages.
  explicit YamlReader(std::string source) : source_(std::move(source)) {}

  /// Parses `text`; the top level must be a map. Throws InputError.
  YAML::Node LoadMap(const std::string& text) const;

  [[noreturn]] void Fail(const std::string& field, const std::string& reason) const;

  /// Rejects keys of map `n` outside `allowed` and duplicate keys. `prefix` is the field
  /// path of `n` ("" at the top, else ending in '.').
  void CheckKeys(const YAML::Node& n, const std::string& prefix,
                 const std::vector<std::string>& allowed) const;

  /// `map[key]` when present and not null; else an undefined node.
  static YAML::Node Optional(const YAML::Node& map, const std::string& key);
  YAML::Node Required(const YAML::Node& map, const std::string& key, const std::string& field) const;

  double Number(const YAML::Node& n, const std::string& field) const;
  /// A number >= 0 (durations, rates, probabilities' lower bound).
  double NonNegative(const YAML::Node& n, const std::string& field) const;
  double Positive(const YAML::Node& n, const std::string& field) const;
  /// A number in [lo, hi].
  double InRange(const YAML::Node& n, const std::string& field, double lo, double hi) const;
  long long Integer(const YAML::Node& n, const std::string& field) const;
  bool Bool(const YAML::Node& n, const std::string& field) const;
  std::string String(const YAML::Node& n, const std::string& field) const;
  /// One of `choices`; returns its index.
  int Choice(const YAML::Node& n, const std::string& field,
             const std::vector<std::string>& choices) const;
  /// A list of exactly 3 numbers.
  geometry::Vec3 Vec3(const YAML::Node& n, const std::string& field) const;
  /// A list (possibly empty); a missing node is an empty list.
  YAML::Node List(const YAML::Node& map, const std::string& key, const std::string& field) const;
  /// Each entry of the list `map[key]` (missing: none): a map whose keys are all in
  /// `allowed`, passed to fn(entry, field path of the entry, e.g. "field[2]").
  template <typename F>
  void ForEachMap(const YAML::Node& map, const std::string& key, const std::string& field,
                  const std::vector<std::string>& allowed, F fn) const {
    const YAML::Node list = List(map, key, field);
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string f = field + "[" + std::to_string(i) + "]";
      const YAML::Node entry = list[i];
      if (!entry.IsMap()) Fail(f, "must be a map");
      CheckKeys(entry, f + ".", allowed);
      fn(entry, f);
    }
  }
  /// A map; a missing node yields an undefined node (callers use Optional on it).
  YAML::Node Map(const YAML::Node& map, const std::string& key, const std::string& field,
                 const std::vector<std::string>& allowed) const;

  /// Reads `map[key]` into `*out` with `read` when the key is present.
  template <typename T, typename F>
  void Maybe(const YAML::Node& map, const std::string& key, const std::string& prefix, T* out,
             F read) const {
    const YAML::Node n = Optional(map, key);
    if (n.IsDefined()) *out = read(n, prefix + key);
  }

  const std::string& source() const { return source_; }

  static std::string LineOf(const YAML::Node& n);
  static const char* KindName(const YAML::Node& n);

 private:
  std::string source_;
};

}  // namespace stereodock::io
