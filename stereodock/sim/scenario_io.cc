// Strict scenario reader and resolved-scenario writer: every key from the field tables
// (sim/scenario_fields.h and the sections' own) through io/'s YAML codec; by hand only the
// estimator's alternative budget keys and the estimator's nested maps written when changed.
#include "stereodock/sim/scenario_io.h"

#include <vector>

#include <yaml-cpp/yaml.h>

#include "stereodock/common/errors.h"
#include "stereodock/estimation/frame_guard_fields.h"
#include "stereodock/estimation/refine_fields.h"
#include "stereodock/estimation/search_space_fields.h"
#include "stereodock/io/field_yaml.h"
#include "stereodock/io/file_util.h"
#include "stereodock/io/yaml_reader.h"
#include "stereodock/optim/rmga_fields.h"
#include "stereodock/pipeline/estimator_fields.h"
#include "stereodock/sim/scenario_fields.h"
#include "stereodock/vision/mask_fields.h"

namespace stereodock::sim {

using io::FileKeys;
using io::ReadFields;
using io::ReadSection;
using io::WriteChangedSection;
using io::WriteField;
using io::WriteFields;
using io::YamlOverride;
using io::YamlReader;

namespace {

// The nested maps of `estimator:` beside its own keys, in the order the writer writes them.
const char* const kEstimatorMaps[] = {"search_space", "rmga", "refinement", "masks", "frame_guard"};

class ScenarioParser {
 public:
  explicit ScenarioParser(const std::string& source) : r_(source) {}

  Scenario Parse(const std::string& text, const std::vector<YamlOverride>& overrides) {
    const YAML::Node root = r_.LoadMap(text);
    io::ApplyYamlOverrides(root, overrides, r_.source());
    try {
      return ParseRoot(root);
    } catch (const InputError& e) {
      throw io::AttributeToOverrides(e, overrides);
    }
  }

 private:
  // Every key but the estimator's from ScenarioFields() (sim/scenario_fields.h), then the
  // estimator, then the cross-field checks of Scenario::IsValid.
  Scenario ParseRoot(const YAML::Node& root) {
    const params::Table<Scenario>& table = ScenarioFields();
    std::vector<std::string> keys = FileKeys(table);
    keys.insert(keys.begin() + static_cast<std::ptrdiff_t>(ScenarioEstimatorPosition()), "estimator");
    r_.CheckKeys(root, "", keys);
    Scenario s;
    ReadFields(r_, root, "", table, &s);
    Estimator(root, &s.estimator, &s.frame_guard);
    s.disturbances.current.seed = s.seed * 7919 + 1;

    std::string field, why;
    if (!s.IsValid(&field, &why)) r_.Fail(field, why);
    return s;
  }

  void Estimator(const YAML::Node& root, sim::EstimatorConfig* e, estimation::FrameGuardOptions* guard) {
    const params::Table<sim::EstimatorConfig>& table = pipeline::EstimatorFields();
    std::vector<std::string> keys = FileKeys(table);
    keys.insert(keys.end(), std::begin(kEstimatorMaps), std::end(kEstimatorMaps));
    const YAML::Node n = r_.Map(root, "estimator", "estimator", keys);
    if (!n.IsDefined()) return;
    // The library options' nested maps (docs/scenarios.md "estimator"), each its own table.
    ReadSection(r_, n, "search_space", estimation::SearchSpaceFields(), &e->options.space, "estimator.");
    ReadSection(r_, n, "rmga", optim::RmgaFields(), &e->options.ga, "estimator.");
    ReadSection(r_, n, "refinement", estimation::RefineFields(), &e->options.refine, "estimator.");
    ReadSection(r_, n, "masks", vision::MaskFields(), &e->options.mask, "estimator.");
    ReadSection(r_, n, "frame_guard", estimation::FrameGuardFields(), guard, "estimator.");
    // generations and budget_ms are alternatives (estimator_fields.h): the one given sets the
    // budget's mode here (Generations zeroes budget_s, Seconds generations), its value below.
    const bool has_generations = YamlReader::Optional(n, "generations").IsDefined();
    const bool has_budget = YamlReader::Optional(n, "budget_ms").IsDefined();
    if (has_generations && has_budget) r_.Fail("estimator.budget_ms", "give either generations or budget_ms, not both");
    if (has_generations) e->budget = estimation::FrameBudget::Generations(1);
    if (has_budget) e->budget = estimation::FrameBudget::Seconds(1.0);
    ReadFields(r_, n, "estimator.", table, e);
  }

  YamlReader r_;
};

}  // namespace

Scenario ParseScenario(const std::string& text, const std::string& source,
                       const std::vector<YamlOverride>& overrides) {
  return ScenarioParser(source).Parse(text, overrides);
}

Scenario ParseScenario(const std::string& text, const std::string& source) { return ParseScenario(text, source, {}); }

Scenario LoadScenario(const std::string& path, const std::vector<YamlOverride>& overrides) {
  return ParseScenario(io::ReadFileBytes(path), path, overrides);
}

Scenario LoadScenario(const std::string& path) { return LoadScenario(path, {}); }

namespace {

// FormatScenario's estimator section, written into the open top-level map of `e`.

// The estimator's kind, then the one of its alternative budget keys in force, then the rest;
// then the library options' maps with only the keys the scenario changed.
void EmitEstimator(YAML::Emitter& e, const Scenario& s) {
  const params::Table<sim::EstimatorConfig>& estimator_fields = pipeline::EstimatorFields();
  e << YAML::Key << "estimator" << YAML::Value << YAML::BeginMap;
  WriteField(e, estimator_fields.front(), s.estimator);
  if (s.estimator.budget.generations > 0) {
    e << YAML::Key << "generations" << YAML::Value << s.estimator.budget.generations;
  } else {
    e << YAML::Key << "budget_ms" << YAML::Value << 1e3 * s.estimator.budget.budget_s;
  }
  WriteFields(e, estimator_fields, s.estimator, 1);
  // The library options' maps, only the keys a scenario changed (most change none).
  const Scenario d;
  WriteChangedSection(e, "search_space", estimation::SearchSpaceFields(), s.estimator.options.space,
                      d.estimator.options.space);
  WriteChangedSection(e, "rmga", optim::RmgaFields(), s.estimator.options.ga, d.estimator.options.ga);
  WriteChangedSection(e, "refinement", estimation::RefineFields(), s.estimator.options.refine,
                      d.estimator.options.refine);
  WriteChangedSection(e, "masks", vision::MaskFields(), s.estimator.options.mask, d.estimator.options.mask);
  WriteChangedSection(e, "frame_guard", estimation::FrameGuardFields(), s.frame_guard, d.frame_guard);
  e << YAML::EndMap;
}

}  // namespace

std::string FormatScenario(const Scenario& s) {
  YAML::Emitter e;
  e.SetDoublePrecision(10);
  e << YAML::BeginMap;
  const params::Table<Scenario>& table = ScenarioFields();
  WriteFields(e, table, s, 0, ScenarioEstimatorPosition());
  EmitEstimator(e, s);
  WriteFields(e, table, s, ScenarioEstimatorPosition());
  e << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

}  // namespace stereodock::sim
