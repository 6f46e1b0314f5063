// Command-line overrides of a YAML configuration (`--set KEY=VALUE`, docs/scenarios.md
// "Overriding keys from the command line"): parsed from their text, set in the parsed YAML
// tree before the strict reader (io/yaml_reader.h) reads it, so that an overridden value is
// checked exactly like the file's; the reader's errors about it are re-attributed to the option.
#pragma once

#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "stereodock/common/errors.h"

namespace stereodock::io {

/// One `KEY=VALUE` override. KEY is the dotted path of a key as written in the file
/// (`controller.kp_surge_v_per_m`: the key `kp_surge_v_per_m` of the map `controller`);
/// VALUE is YAML: a scalar (`0.4`, `true`, `pd`, `"quoted"`), a flow list (`[0.1, 0.2]`), or
/// null (`~`, `null`: the key counts as absent and takes its default).
struct YamlOverride {
  std::string option = "--set";   ///< the command-line option it came from, for messages
  std::string key;                ///< the dotted path as given
  std::vector<std::string> path;  ///< the path's names, outermost first (never empty, none empty)
  std::string value_text;         ///< VALUE as given
  /// "--set KEY": the field that errors about this override name.
  std::string Field() const { return option + " " + key; }
};

/// Parses "KEY=VALUE" (split at the first '='; spaces around KEY are dropped). Throws
/// InputError(assignment, option, reason) for a missing '=', an empty key, an empty name in
/// the path (`a..b`) or a list entry (`a[0]`: lists are set whole), and InputError(assignment, option + " KEY", reason) for a VALUE that is
/// empty, malformed YAML or a map.
YamlOverride ParseYamlOverride(const std::string& assignment, const std::string& option = "--set");
/// Each of `assignments`, in order.
std::vector<YamlOverride> ParseYamlOverrides(const std::vector<std::string>& assignments,
                                             const std::string& option = "--set");

/// Sets every override's key in the map `root`, in order (a later override of the same key
/// wins), creating the maps of its path that are absent or null. The values carry no source
/// line. Throws InputError(source, "--set KEY", reason) when the path goes through a value
/// that is not a map (`--set seed.x=1` with `seed: 3`).
void ApplyYamlOverrides(YAML::Node root, const std::vector<YamlOverride>& overrides, const std::string& source);

/// The reader's error `e` on a tree that `overrides` were applied to, re-attributed: an error
/// whose field is an override's key or lies inside it (`KEY.x`, `KEY[1]`) names that override
/// instead (`--set KEY`, the last one of that key); any other error keeps its field and says
/// which overrides were applied. Without overrides, `e` unchanged.
InputError AttributeToOverrides(const InputError& e, const std::vector<YamlOverride>& overrides);

}  // namespace stereodock::io
