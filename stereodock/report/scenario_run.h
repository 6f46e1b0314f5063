// One closed-loop run of a scenario to its end, as the report's experiments run it: the
// rows, events and outcome kept in memory for their statistics, the summary
// (report::Summarize), and optionally the files `stereodock simulate` writes beside them
// (scenario.yaml, telemetry.csv, events.log, summary.json) in a run directory.
#pragma once

#include <string>
#include <vector>

#include "stereodock/geometry/stereo_rig.h"
#include "stereodock/report/run_summary.h"
#include "stereodock/sim/closed_loop.h"
#include "stereodock/sim/scenario.h"

namespace stereodock::report {

struct ScenarioRun {
  std::vector<sim::TelemetryRow> rows;
  std::vector<sim::Event> events;
  sim::Outcome outcome = sim::Outcome::kRunning;
  RunSummary summary;
};

/// `scenario` with its seed set to `seed` as `stereodock simulate --seed` sets it (the water
/// current's random walk seeded from it too), so that a run of a report is that command's run.
sim::Scenario WithSeed(sim::Scenario scenario, std::uint64_t seed);

/// Runs `scenario` through sim::ClosedLoop on `rig` until it finishes. With `run_dir` not
/// empty, the directory is created and scenario.yaml, telemetry.csv, events.log and
/// summary.json are written there, as `stereodock simulate` writes them; throws InputError
/// naming a file that cannot be written. The summary's wall time is measured; nothing else
/// depends on the machine.
ScenarioRun RunScenario(const sim::Scenario& scenario, const geometry::StereoRig& rig,
                        const std::string& run_dir = "");

/// One events.log line (no newline): "%9.3f  kind: text".
std::string FormatEventLine(const sim::Event& e);

}  // namespace stereodock::report
