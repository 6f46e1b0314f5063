// `--set KEY=VALUE` overrides of a parsed YAML tree, and the re-attribution of the reader's errors.
#include "stereodock/io/yaml_overrides.h"

namespace stereodock::io {

namespace {

std::string Trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t") - b + 1);
}

// A copy of `n` without its source marks: an overridden value has no line in the file, and
// the reader must not append the line of the VALUE text ("line 1") to its errors.
YAML::Node Unmarked(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Scalar: {
      YAML::Node out(n.Scalar());
      out.SetTag(n.Tag());  // keeps "!" of a quoted string: "1" stays text, as in a file
      return out;
    }
    case YAML::NodeType::Sequence: {
      YAML::Node out(YAML::NodeType::Sequence);
      for (const auto& x : n) out.push_back(Unmarked(x));
      return out;
    }
    case YAML::NodeType::Map: {
      YAML::Node out(YAML::NodeType::Map);
      // force_insert keeps a duplicate key for the reader to reject, as in a file.
      for (auto it = n.begin(); it != n.end(); ++it) out.force_insert(Unmarked(it->first), Unmarked(it->second));
      return out;
    }
    default: return YAML::Node(YAML::NodeType::Null);
  }
}

// VALUE as YAML. Throws InputError naming the override.
YAML::Node LoadValue(const YamlOverride& o, const std::string& assignment) {
  if (Trim(o.value_text).empty())
    throw InputError(assignment, o.Field(), "missing value after '=' (null or ~ for the default)");
  YAML::Node v;
  try {
    v = YAML::Load(o.value_text);
  } catch (const YAML::Exception& e) {
    std::string reason = "malformed YAML value at column ";
    reason += std::to_string(e.mark.column + 1) + ": " + e.msg;
    throw InputError(assignment, o.Field(), reason);
  }
  if (v.IsMap())
    throw InputError(assignment, o.Field(),
                     "the value is a map; set its keys one by one (--set " + o.key + ".NAME=VALUE)");
  return v;
}

bool Concerns(const std::string& field, const std::string& key) {
  if (field.compare(0, key.size(), key) != 0) return false;
  return field.size() == key.size() || field[key.size()] == '.' || field[key.size()] == '[';
}

}  // namespace

YamlOverride ParseYamlOverride(const std::string& assignment, const std::string& option) {
  YamlOverride o;
  o.option = option;
  const auto eq = assignment.find('=');
  if (eq == std::string::npos)
    throw InputError(assignment, option, "expected KEY=VALUE (e.g. " + option + " seed=3), got no '='");
  o.key = Trim(assignment.substr(0, eq));
  o.value_text = assignment.substr(eq + 1);
  if (o.key.empty()) throw InputError(assignment, option, "empty KEY before '='");
  for (std::size_t start = 0;;) {
    const auto dot = o.key.find('.', start);
    const std::string name = o.key.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (name.empty())
      throw InputError(assignment, option, "empty name in the key '" + o.key + "' (names are joined by single dots)");
    if (name.find_first_of("[]") != std::string::npos)
      throw InputError(assignment, option, "list entries cannot be set one by one; set the whole list (" + option +
                                               " " + o.key.substr(0, o.key.find('[')) + "=[...])");
    o.path.push_back(name);
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  LoadValue(o, assignment);  // checked now: a bad value fails before any file is read
  return o;
}

std::vector<YamlOverride> ParseYamlOverrides(const std::vector<std::string>& assignments, const std::string& option) {
  std::vector<YamlOverride> out;
  for (const auto& a : assignments) out.push_back(ParseYamlOverride(a, option));
  return out;
}

void ApplyYamlOverrides(YAML::Node root, const std::vector<YamlOverride>& overrides, const std::string& source) {
  for (const YamlOverride& o : overrides) {
    // Node::reset re-points a handle; assigning one Node to another would overwrite the tree.
    YAML::Node map;
    map.reset(root);
    std::string at;
    for (std::size_t i = 0; i + 1 < o.path.size(); ++i) {
      at += (i ? "." : "") + o.path[i];
      YAML::Node child = map[o.path[i]];
      if (!child.IsDefined() || child.IsNull()) {
        map[o.path[i]] = YAML::Node(YAML::NodeType::Map);
        child.reset(map[o.path[i]]);
      } else if (!child.IsMap()) {
        throw InputError(source, o.Field(),
                         "'" + at + "' is " + (child.IsScalar() ? "a scalar" : "a list") + ", not a map of keys");
      }
      map.reset(child);
    }
    map[o.path.back()] = Unmarked(LoadValue(o, o.key + "=" + o.value_text));
  }
}

InputError AttributeToOverrides(const InputError& e, const std::vector<YamlOverride>& overrides) {
  if (overrides.empty()) return e;
  for (auto it = overrides.rbegin(); it != overrides.rend(); ++it)
    if (Concerns(e.field(), it->key)) {
      const std::string inside = e.field().substr(it->key.size());  // "" or ".x", "[1]", ...
      return InputError(e.file(), it->Field() + inside, e.reason());
    }
  std::string applied;
  for (const auto& o : overrides) applied += (applied.empty() ? "" : ", ") + o.key + "=" + o.value_text;
  return InputError(e.file(), e.field(), e.reason() + " (with " + overrides.front().option + " " + applied + ")");
}

}  // namespace stereodock::io
