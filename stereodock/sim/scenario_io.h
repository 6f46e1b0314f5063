// Scenario files (YAML, scenarios/*.yaml): a strict reader that names the file and the
// field of every problem before anything runs (unknown key, wrong type, negative duration,
// a start pose outside the pool, ...), and a writer of the fully resolved scenario that a
// run records beside its telemetry. Field reference: docs/scenarios.md.
#pragma once

#include <string>
#include <vector>

#include "stereodock/io/yaml_overrides.h"
#include "stereodock/sim/scenario.h"

namespace stereodock::sim {

/// Reads and validates a scenario file. Throws InputError(path, field, reason).
Scenario LoadScenario(const std::string& path);
/// Same, from text; `source` names it in errors.
Scenario ParseScenario(const std::string& text, const std::string& source);
/// Both with command-line overrides (`--set KEY=VALUE`) set in the file's YAML tree before it
/// is read, so that they are checked as the file is; an error about an overridden key names
/// the option (field `--set KEY`, io/yaml_overrides.h).
Scenario LoadScenario(const std::string& path, const std::vector<io::YamlOverride>& overrides);
Scenario ParseScenario(const std::string& text, const std::string& source,
                       const std::vector<io::YamlOverride>& overrides);
/// The resolved scenario as YAML that ParseScenario reads back to the same scenario.
std::string FormatScenario(const Scenario& s);

}  // namespace stereodock::sim
