// The strict reader of suite files (suite.h, docs/suites.md).
#include "stereodock/report/suite.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <set>

#include "stereodock/common/errors.h"
#include "stereodock/io/file_util.h"
#include "stereodock/io/yaml_reader.h"

namespace stereodock::report {

namespace {

namespace fs = std::filesystem;
using io::YamlReader;

// A label used as a directory name: letters, digits, '.', '_', '-', and '/' between parts
// (no empty, "." or ".." part).
bool IsSafeName(const std::string& name) {
  if (name.empty() || name.front() == '/' || name.back() == '/') return false;
  std::string part;
  for (std::size_t i = 0; i <= name.size(); ++i) {
    if (i == name.size() || name[i] == '/') {
      if (part.empty() || part == "." || part == "..") return false;
      part.clear();
      continue;
    }
    const char c = name[i];
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-')) return false;
    part += c;
  }
  return true;
}

std::string Name(const YamlReader& r, const YAML::Node& n, const std::string& field) {
  const std::string name = r.String(n, field);
  if (!IsSafeName(name))
    r.Fail(field, "'" + name + "' must be letters, digits, '.', '_', '-' (and '/' between parts)" + YamlReader::LineOf(n));
  return name;
}

// A list of strings, each through `read`.
template <typename F>
void ForEachString(const YamlReader& r, const YAML::Node& map, const std::string& key, const std::string& field, F read) {
  const YAML::Node list = r.List(map, key, field);
  for (std::size_t i = 0; i < list.size(); ++i) read(list[i], field + "[" + std::to_string(i) + "]");
}

// `set: [KEY=VALUE, ...]`: each parsed as `--set` parses it, attributed to `option` (the
// entry's field) in the errors about the scenario.
std::vector<io::YamlOverride> Overrides(const YamlReader& r, const YAML::Node& map, const std::string& field) {
  std::vector<io::YamlOverride> out;
  ForEachString(r, map, "set", field + ".set", [&](const YAML::Node& n, const std::string& f) {
    const std::string text = r.String(n, f);
    try {
      out.push_back(io::ParseYamlOverride(text, field + ".set"));
    } catch (const InputError& e) {
      r.Fail(f, e.reason() + YamlReader::LineOf(n));
    }
  });
  return out;
}

int Seeds(const YamlReader& r, const YAML::Node& n, const std::string& field) {
  const long long k = r.Integer(n, field);
  if (k < 1 || k > 10000) r.Fail(field, "must be in 1..10000" + YamlReader::LineOf(n));
  return static_cast<int>(k);
}

SuiteScenario ReadScenario(const YamlReader& r, const YAML::Node& n, const std::string& f, const std::string& scenarios_dir) {
  SuiteScenario s;
  if (n.IsMap()) {
    r.CheckKeys(n, f + ".", {"name", "file", "set", "seeds"});
    r.Required(n, "file", f + ".file");
    s.overrides = Overrides(r, n, f);
    r.Maybe(n, "seeds", f + ".", &s.seeds, [&](const YAML::Node& x, const std::string& ff) { return Seeds(r, x, ff); });
  } else if (!n.IsScalar()) {
    r.Fail(f, std::string("must be a scenario name or a map {name, file, set, seeds}, got ") + YamlReader::KindName(n) +
                  YamlReader::LineOf(n));
  }
  // (A YAML::Node assigned to is the node it refers to overwritten: hence no `file = n["file"]`.)
  const YAML::Node file = n.IsMap() ? n["file"] : n;
  const std::string ff = n.IsMap() ? f + ".file" : f;
  s.file = r.String(file, ff);
  const bool is_path = s.file.size() > 5 && s.file.compare(s.file.size() - 5, 5, ".yaml") == 0;
  if (is_path) {
    const fs::path p(s.file);
    s.path = p.is_absolute() ? s.file : (fs::path(r.source()).parent_path() / p).lexically_normal().string();
  } else {
    if (!IsSafeName(s.file)) r.Fail(ff, "'" + s.file + "' is neither a shipped scenario name nor a .yaml file" + YamlReader::LineOf(file));
    s.path = scenarios_dir + "/" + s.file + ".yaml";
  }
  if (n.IsMap() && YamlReader::Optional(n, "name").IsDefined())
    s.name = Name(r, n["name"], f + ".name");
  else
    s.name = is_path ? fs::path(s.file).stem().string() : s.file;
  return s;
}

SuiteVariant ReadVariant(const YamlReader& r, const YAML::Node& n, const std::string& f) {
  SuiteVariant v;
  if (!n.IsMap()) r.Fail(f, std::string("must be a map {name, set, scenarios, seeds}, got ") + YamlReader::KindName(n) + YamlReader::LineOf(n));
  r.CheckKeys(n, f + ".", {"name", "set", "scenarios", "seeds"});
  v.name = Name(r, r.Required(n, "name", f + ".name"), f + ".name");
  v.overrides = Overrides(r, n, f);
  ForEachString(r, n, "scenarios", f + ".scenarios",
                [&](const YAML::Node& x, const std::string& ff) { v.scenarios.push_back(r.String(x, ff)); });
  r.Maybe(n, "seeds", f + ".", &v.seeds, [&](const YAML::Node& x, const std::string& ff) { return Seeds(r, x, ff); });
  return v;
}

template <typename E>
E Choose(const YamlReader& r, const YAML::Node& n, const std::string& field, const std::vector<E>& values,
         const char* (*name)(E)) {
  std::vector<std::string> names;
  for (E e : values) names.push_back(name(e));
  return values[static_cast<std::size_t>(r.Choice(n, field, names))];
}

const char* StateName(docking::DockingState s) { return docking::DockingStateName(s); }

MetricSpec ReadColumn(const YamlReader& r, const YAML::Node& n, const std::string& f) {
  MetricSpec c;
  const YAML::Node metric = n.IsMap() ? r.Required(n, "metric", f + ".metric") : n;
  const std::string mf = n.IsMap() ? f + ".metric" : f;
  if (!n.IsMap() && !n.IsScalar())
    r.Fail(f, std::string("must be a metric name or a map {metric, ...}, got ") + YamlReader::KindName(n) + YamlReader::LineOf(n));
  c.metric = r.String(metric, mf);
  const MetricInfo* info = FindMetric(c.metric);
  if (!info) {
    std::string names;
    for (const auto& m : Metrics()) names += (names.empty() ? "" : ", ") + std::string(m.name);
    r.Fail(mf, "unknown metric '" + c.metric + "' (expected one of: " + names + ")" + YamlReader::LineOf(metric));
  }
  c.stats = info->default_stats;
  c.digits = info->default_digits;
  if (n.IsMap()) {
    r.CheckKeys(n, f + ".", {"metric", "name", "title", "stats", "runs", "digits", "reduce", "from_s", "to_s", "states", "text"});
    auto refuse = [&](const char* key, const std::string& why) {
      if (YamlReader::Optional(n, key).IsDefined()) r.Fail(f + "." + key, why + YamlReader::LineOf(n[key]));
    };
    if (!info->needs_text) refuse("text", "only for the metrics events, first_event_s and outcome_is");
    if (!info->takes_window) {
      for (const char* k : {"from_s", "to_s", "states"}) refuse(k, "only for signals, events, first_event_s and transitions");
    } else if (info->kind != MetricKind::kSignal) {
      refuse("states", "only for signals (metrics reduced over rows)");
    }
    if (info->kind != MetricKind::kSignal) refuse("reduce", "only for signals (metrics reduced over rows)");
    if (info->kind == MetricKind::kText) {
      for (const char* k : {"stats", "runs", "digits"}) refuse(k, "not for a text metric");
    }
    r.Maybe(n, "name", f + ".", &c.name, [&](const YAML::Node& x, const std::string& ff) { return Name(r, x, ff); });
    r.Maybe(n, "title", f + ".", &c.title, [&](const YAML::Node& x, const std::string& ff) { return r.String(x, ff); });
    r.Maybe(n, "text", f + ".", &c.text, [&](const YAML::Node& x, const std::string& ff) { return r.String(x, ff); });
    r.Maybe(n, "from_s", f + ".", &c.from_s, [&](const YAML::Node& x, const std::string& ff) { return r.Number(x, ff); });
    r.Maybe(n, "to_s", f + ".", &c.to_s, [&](const YAML::Node& x, const std::string& ff) { return r.Number(x, ff); });
    if (c.to_s < c.from_s) r.Fail(f + ".to_s", "must be >= from_s" + YamlReader::LineOf(n["to_s"]));
    r.Maybe(n, "digits", f + ".", &c.digits,
            [&](const YAML::Node& x, const std::string& ff) { return static_cast<int>(r.InRange(x, ff, 0, 6)); });
    if (const YAML::Node x = YamlReader::Optional(n, "runs"); x.IsDefined())
      c.docked_runs_only = r.Choice(x, f + ".runs", {"all", "docked"}) == 1;
    if (const YAML::Node x = YamlReader::Optional(n, "reduce"); x.IsDefined())
      c.reduce = Choose<RowReduce>(r, x, f + ".reduce",
                                   {RowReduce::kRms, RowReduce::kMaxAbs, RowReduce::kMax, RowReduce::kMin, RowReduce::kMean,
                                    RowReduce::kSum, RowReduce::kP99},
                                   RowReduceName);
    if (YamlReader::Optional(n, "stats").IsDefined()) {
      c.stats.clear();
      ForEachString(r, n, "stats", f + ".stats", [&](const YAML::Node& x, const std::string& ff) {
        c.stats.push_back(Choose<SuiteStat>(
            r, x, ff, {SuiteStat::kMedian, SuiteStat::kMean, SuiteStat::kMin, SuiteStat::kMax, SuiteStat::kSum, SuiteStat::kFraction},
            SuiteStatName));
      });
      if (c.stats.empty()) r.Fail(f + ".stats", "must list at least one of median, mean, min, max, sum, fraction" + YamlReader::LineOf(n["stats"]));
    }
    ForEachString(r, n, "states", f + ".states", [&](const YAML::Node& x, const std::string& ff) {
      c.states.push_back(Choose<docking::DockingState>(
          r, x, ff,
          {docking::DockingState::kApproach, docking::DockingState::kServoing, docking::DockingState::kDocking,
           docking::DockingState::kDocked, docking::DockingState::kSafe, docking::DockingState::kBackOff,
           docking::DockingState::kSearch, docking::DockingState::kAborted},
          StateName));
    });
  }
  if (info->needs_text && c.text.empty()) r.Fail(f + ".text", std::string("missing: the metric ") + info->name + " needs it" + YamlReader::LineOf(n));
  if (info->kind == MetricKind::kSignal && c.reduce == RowReduce::kNone)
    r.Fail(f + ".reduce", std::string("missing: the signal ") + info->name + " needs one of rms, max_abs, max, min, mean, sum, p99" + YamlReader::LineOf(n));
  if (c.name.empty()) c.name = DefaultMetricName(c);
  if (c.title.empty()) c.title = DefaultMetricTitle(c);
  return c;
}

// Names unique within a list (`what` in the message).
template <typename T>
void CheckUnique(const YamlReader& r, const std::vector<T>& items, const std::string& list, const std::string& key,
                 std::string T::*member) {
  std::set<std::string> seen;
  for (std::size_t i = 0; i < items.size(); ++i)
    if (!seen.insert(items[i].*member).second)
      r.Fail(list + "[" + std::to_string(i) + "]." + key,
             "'" + items[i].*member + "' is already used by an earlier entry (give this one its own " + key + ")");
}

}  // namespace

SuiteConfig ParseSuite(const std::string& text, const std::string& path, const std::string& scenarios_dir) {
  const YamlReader r(path);
  const YAML::Node root = r.LoadMap(text);
  r.CheckKeys(root, "", {"name", "title", "description", "docs", "seeds", "scenarios", "variants", "columns", "plots"});
  SuiteConfig c;
  c.name = fs::path(path).stem().string();
  r.Maybe(root, "name", "", &c.name, [&](const YAML::Node& x, const std::string& f) { return Name(r, x, f); });
  c.title = c.name;
  r.Maybe(root, "title", "", &c.title, [&](const YAML::Node& x, const std::string& f) { return r.String(x, f); });
  r.Maybe(root, "description", "", &c.description, [&](const YAML::Node& x, const std::string& f) { return r.String(x, f); });
  r.Maybe(root, "seeds", "", &c.seeds, [&](const YAML::Node& x, const std::string& f) { return Seeds(r, x, f); });
  r.Maybe(root, "plots", "", &c.plots, [&](const YAML::Node& x, const std::string& f) { return r.Bool(x, f); });
  ForEachString(r, root, "docs", "docs", [&](const YAML::Node& x, const std::string& f) { c.docs.push_back(r.String(x, f)); });

  const YAML::Node scenarios = r.List(root, "scenarios", "scenarios");
  if (scenarios.size() == 0) r.Fail("scenarios", "must list at least one scenario" + YamlReader::LineOf(root));
  for (std::size_t i = 0; i < scenarios.size(); ++i)
    c.scenarios.push_back(ReadScenario(r, scenarios[i], "scenarios[" + std::to_string(i) + "]", scenarios_dir));
  CheckUnique(r, c.scenarios, "scenarios", "name", &SuiteScenario::name);

  const YAML::Node variants = r.List(root, "variants", "variants");
  for (std::size_t i = 0; i < variants.size(); ++i)
    c.variants.push_back(ReadVariant(r, variants[i], "variants[" + std::to_string(i) + "]"));
  if (c.variants.empty()) c.variants.push_back({"default", {}, {}, 0});
  CheckUnique(r, c.variants, "variants", "name", &SuiteVariant::name);
  for (std::size_t i = 0; i < c.variants.size(); ++i)
    for (std::size_t k = 0; k < c.variants[i].scenarios.size(); ++k) {
      const std::string& want = c.variants[i].scenarios[k];
      if (std::none_of(c.scenarios.begin(), c.scenarios.end(), [&](const SuiteScenario& s) { return s.name == want; }))
        r.Fail("variants[" + std::to_string(i) + "].scenarios[" + std::to_string(k) + "]",
               "'" + want + "' is not the name of one of the suite's scenarios");
    }

  const YAML::Node columns = r.List(root, "columns", "columns");
  if (columns.size() == 0) r.Fail("columns", "must list at least one column" + YamlReader::LineOf(root));
  for (std::size_t i = 0; i < columns.size(); ++i)
    c.columns.push_back(ReadColumn(r, columns[i], "columns[" + std::to_string(i) + "]"));
  CheckUnique(r, c.columns, "columns", "name", &MetricSpec::name);
  return c;
}

SuiteConfig LoadSuite(const std::string& path, const std::string& scenarios_dir) {
  return ParseSuite(io::ReadFileBytes(path), path, scenarios_dir);
}

}  // namespace stereodock::report
