// Helpers of the closed-loop tests: run a scenario headless and keep its telemetry,
// events, outcome and summary.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

#include "stereodock/report/run_summary.h"
#include "stereodock/sim/closed_loop.h"
#include "stereodock/sim/scenario_io.h"
#include "stereodock_source_dir.h"

namespace stereodock::sim::testing_util {

struct RunResult {
  std::vector<TelemetryRow> rows;
  std::vector<Event> events;
  Outcome outcome = Outcome::kRunning;
  report::RunSummary summary;
  bool Has(const std::string& kind, const std::string& text) const {
    for (const auto& e : events)
      if (e.kind == kind && e.text.find(text) != std::string::npos) return true;
    return false;
  }
  /// Time of the first event of `kind` containing `text`, or -1.
  double When(const std::string& kind, const std::string& text) const {
    for (const auto& e : events)
      if (e.kind == kind && e.text.find(text) != std::string::npos) return e.t_s;
    return -1.0;
  }
};

inline Scenario Load(const std::string& name) {
  return sim::LoadScenario(std::string(STEREODOCK_SOURCE_DIR) + "/scenarios/" + name + ".yaml");
}

inline RunResult RunScenario(const Scenario& s) {
  ClosedLoop loop(s, geometry::StereoRig::Default());
  RunResult r;
  while (!loop.Finished()) r.rows.push_back(loop.Step());
  r.events = loop.events();
  r.outcome = loop.outcome();
  r.summary = report::Summarize(s, r.rows, r.events, r.outcome, loop.state_machine().first_detection_time_s(), 0.0);
  std::printf("%s: %s", s.name.c_str(), OutcomeName(r.outcome));
  if (r.summary.time_to_dock_s >= 0) std::printf(" in %.1f s", r.summary.time_to_dock_s);
  std::printf(", lost %.1f s, collisions %d\n", r.summary.lost_marker_s, r.summary.collisions);
  return r;
}

}  // namespace stereodock::sim::testing_util
