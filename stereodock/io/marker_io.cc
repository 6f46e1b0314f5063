// Strict yaml-cpp reader and writer of the marker model.
#include "stereodock/io/marker_io.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <stdexcept>
#include <vector>

#include "stereodock/common/errors.h"
#include "stereodock/io/file_util.h"
#include "stereodock/io/yaml_reader.h"

namespace stereodock::io {

namespace {

const std::vector<std::string> kTopKeys = {"spheres", "saturation_min", "value_min"};
const std::vector<std::string> kSphereKeys = {"name", "hue_deg", "hue_tol_deg", "center_m",
                                              "radius_m"};

std::string Join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

std::string LineOf(const YAML::Node& n) { return YamlReader::LineOf(n); }
const char* KindName(const YAML::Node& n) { return YamlReader::KindName(n); }

// The strict scalar readers are YamlReader's; this parser adds where each field was read
// (", got VALUE (line N)"), for the errors of the checks that run on the finished model.
class Parser {
 public:
  explicit Parser(std::string source) : r_(std::move(source)) {}

  [[noreturn]] void Fail(const std::string& field, const std::string& reason) const { r_.Fail(field, reason); }
  void CheckKeys(const YAML::Node& n, const std::string& prefix, const std::vector<std::string>& allowed) const {
    r_.CheckKeys(n, prefix, allowed);
  }
  YAML::Node Required(const YAML::Node& map, const std::string& key, const std::string& field) const {
    return r_.Required(map, key, field);
  }

  double Number(const YAML::Node& n, const std::string& field) {
    const double v = r_.Number(n, field);
    where_[field] = ", got " + n.Scalar() + LineOf(n);
    return v;
  }

  std::string Name(const YAML::Node& n, const std::string& field) {
    if (!n.IsScalar()) Fail(field, std::string("must be a name, got ") + KindName(n) + LineOf(n));
    where_[field] = LineOf(n);
    return n.Scalar();
  }

  geometry::Vec3 Point(const YAML::Node& n, const std::string& field) {
    if (!n.IsSequence() || n.size() != 3)
      Fail(field, "must be a list of 3 numbers [x, y, z] in metres, got " +
                      (n.IsSequence() ? "a list of " + std::to_string(n.size())
                                      : std::string(KindName(n))) +
                      LineOf(n));
    geometry::Vec3 p;
    for (int k = 0; k < 3; ++k)
      p[k] = Number(n[static_cast<std::size_t>(k)], field + "[" + std::to_string(k) + "]");
    where_[field] = LineOf(n);
    return p;
  }

  marker::MarkerModel Parse(const std::string& text) {
    YAML::Node root;
    try {
      root = YAML::Load(text);
    } catch (const YAML::ParserException& e) {
      Fail("", "malformed YAML at line " + std::to_string(e.mark.line + 1) + ", column " +
                   std::to_string(e.mark.column + 1) + ": " + e.msg);
    }
    if (root.IsNull() || !root.IsDefined())
      Fail("", "file is empty; expected a map with keys " + Join(kTopKeys));
    if (!root.IsMap())
      Fail("", std::string("top level must be a map with keys ") + Join(kTopKeys) + ", got " +
                   KindName(root));
    CheckKeys(root, "", kTopKeys);

    marker::MarkerModel m;
    const YAML::Node spheres = Required(root, "spheres", "spheres");
    if (!spheres.IsSequence())
      Fail("spheres",
           std::string("must be a list of spheres, got ") + KindName(spheres) + LineOf(spheres));
    if (spheres.size() == 0) Fail("spheres", "must list at least one sphere" + LineOf(spheres));
    if (spheres.size() > static_cast<std::size_t>(marker::MarkerModel::kMaxSpheres))
      Fail("spheres", "has " + std::to_string(spheres.size()) + " spheres, at most " +
                          std::to_string(marker::MarkerModel::kMaxSpheres) + " are supported" +
                          LineOf(spheres));
    for (std::size_t i = 0; i < spheres.size(); ++i) {
      const std::string f = "spheres[" + std::to_string(i) + "]";
      const YAML::Node s = spheres[i];
      if (!s.IsMap())
        Fail(f, std::string("must be a map with keys ") + Join(kSphereKeys) + ", got " +
                    KindName(s) + LineOf(s));
      CheckKeys(s, f + ".", kSphereKeys);
      marker::SphereSpec sp;
      sp.name = Name(Required(s, "name", f + ".name"), f + ".name");
      sp.hue_deg = Number(Required(s, "hue_deg", f + ".hue_deg"), f + ".hue_deg");
      sp.hue_tol_deg = Number(Required(s, "hue_tol_deg", f + ".hue_tol_deg"), f + ".hue_tol_deg");
      sp.center_M = Point(Required(s, "center_m", f + ".center_m"), f + ".center_m");
      sp.radius_m = Number(Required(s, "radius_m", f + ".radius_m"), f + ".radius_m");
      m.spheres.push_back(sp);
    }
    m.saturation_min = Number(Required(root, "saturation_min", "saturation_min"), "saturation_min");
    m.value_min = Number(Required(root, "value_min", "value_min"), "value_min");

    // Semantic checks live in the model; its message is "field: reason".
    std::string why;
    if (!m.IsValid(&why)) {
      const auto colon = why.find(": ");
      const std::string field = colon == std::string::npos ? std::string() : why.substr(0, colon);
      const std::string reason = colon == std::string::npos ? why : why.substr(colon + 2);
      const auto where = where_.find(field);
      Fail(field, reason + (where == where_.end() ? std::string() : where->second));
    }
    return m;
  }

 private:
  YamlReader r_;
  std::map<std::string, std::string> where_;  // field -> ", got VALUE (line N)"
};

}  // namespace

marker::MarkerModel ParseMarker(const std::string& text, const std::string& source) {
  return Parser(source).Parse(text);
}

marker::MarkerModel LoadMarker(const std::string& path) {
  return ParseMarker(ReadFileBytes(path), path);
}

std::string FormatMarker(const marker::MarkerModel& m) {
  std::string why;
  if (!m.IsValid(&why)) throw std::invalid_argument("marker model: " + why);
  YAML::Emitter e;
  e << YAML::Comment("stereodock marker model (docs/files.md); lengths in m, hues in deg");
  e << YAML::BeginMap;
  e << YAML::Key << "spheres" << YAML::Value << YAML::BeginSeq;
  for (const auto& s : m.spheres) {
    e << YAML::BeginMap;
    e << YAML::Key << "name" << YAML::Value << s.name;
    e << YAML::Key << "hue_deg" << YAML::Value << FormatDouble(s.hue_deg);
    e << YAML::Key << "hue_tol_deg" << YAML::Value << FormatDouble(s.hue_tol_deg);
    e << YAML::Key << "center_m" << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (int k = 0; k < 3; ++k) e << FormatDouble(s.center_M[k]);
    e << YAML::EndSeq;
    e << YAML::Key << "radius_m" << YAML::Value << FormatDouble(s.radius_m);
    e << YAML::EndMap;
  }
  e << YAML::EndSeq;
  e << YAML::Key << "saturation_min" << YAML::Value << FormatDouble(m.saturation_min);
  e << YAML::Key << "value_min" << YAML::Value << FormatDouble(m.value_min);
  e << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

void SaveMarker(const std::string& path, const marker::MarkerModel& marker) {
  WriteFileBytes(path, FormatMarker(marker));
}

}  // namespace stereodock::io
