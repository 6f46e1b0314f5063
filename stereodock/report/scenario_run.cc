// One closed-loop run of a scenario to its end (scenario_run.h).
#include "stereodock/report/scenario_run.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "stereodock/common/errors.h"
#include "stereodock/io/file_util.h"
#include "stereodock/sim/scenario_io.h"

namespace stereodock::report {

namespace fs = std::filesystem;

sim::Scenario WithSeed(sim::Scenario scenario, std::uint64_t seed) {
  scenario.seed = seed;
  scenario.disturbances.current.seed = seed * 7919 + 1;
  return scenario;
}

std::string FormatEventLine(const sim::Event& e) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%9.3f", e.t_s);
  return std::string(buf) + "  " + e.kind + ": " + e.text;
}

ScenarioRun RunScenario(const sim::Scenario& scenario, const geometry::StereoRig& rig, const std::string& run_dir) {
  std::ofstream csv;
  if (!run_dir.empty()) {
    std::error_code ec;
    fs::create_directories(run_dir, ec);
    if (ec) throw InputError(run_dir, "", "cannot create the run directory: " + ec.message());
    io::WriteFileBytes((fs::path(run_dir) / "scenario.yaml").string(), sim::FormatScenario(scenario));
    csv.open(fs::path(run_dir) / "telemetry.csv");
    if (!csv) throw InputError((fs::path(run_dir) / "telemetry.csv").string(), "", "cannot write");
    csv << sim::CsvHeader() << '\n';
  }
  ScenarioRun run;
  sim::ClosedLoop loop(scenario, rig);
  const auto t0 = std::chrono::steady_clock::now();
  while (!loop.Finished()) {
    run.rows.push_back(loop.Step());
    if (csv.is_open()) csv << sim::FormatCsvRow(run.rows.back()) << '\n';
  }
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  run.events = loop.events();
  run.outcome = loop.outcome();
  run.summary = Summarize(scenario, run.rows, run.events, run.outcome, loop.state_machine().first_detection_time_s(), wall_s);
  if (!run_dir.empty()) {
    csv.close();
    std::string log;
    for (const auto& e : run.events) log += FormatEventLine(e) + '\n';
    io::WriteFileBytes((fs::path(run_dir) / "events.log").string(), log);
    io::WriteFileBytes((fs::path(run_dir) / "summary.json").string(), ToJson(run.summary).dump(2) + '\n');
  }
  return run;
}

}  // namespace stereodock::report
