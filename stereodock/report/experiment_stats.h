// Statistics over the runs of one experiment as docs/results.md reports them: the docking
// runs of one start (outcomes, time to dock, errors while docking, collisions, attempts) and
// the regulation of one run after it has settled (RMS and largest error per axis, fitness).
// The pooled estimation error is in pooled_error.h, the push recovery in run_summary.h.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "stereodock/report/run_summary.h"
#include "stereodock/sim/telemetry.h"

namespace stereodock::report {

/// The docking runs of one scenario. Figures that do not exist (no run docked, no run
/// reached the docking state) are NaN.
struct DockingStats {
  int runs = 0;
  int docked = 0;                        ///< outcome `docked`
  std::map<std::string, int> outcomes;   ///< runs per outcome name (docked, timeout, aborted, ...)
  /// Aborted runs per cause, the run's abort_cause without its figures in brackets and its
  /// trailing ": aborted" (e.g. "docking suspended 20 times", "no progress towards docking for 30 s").
  std::map<std::string, int> abort_causes;
  double time_to_dock_median_s = 0.0, time_to_dock_max_s = 0.0;  ///< over the docked runs
  int runs_reaching_docking = 0;         ///< runs that entered the docking state at least once
  /// Median over the runs that reached the docking state of each run's RMS true e_y, e_z in
  /// that state (m).
  double rms_y_docking_median_m = 0.0, rms_z_docking_median_m = 0.0;
  int collisions = 0;                    ///< rod collision episodes, all runs
  double docking_attempts_mean = 0.0;
  double lost_marker_median_s = 0.0;
};

/// An abort cause as counted in DockingStats::abort_causes.
std::string AbortCauseKind(const std::string& abort_cause);

DockingStats SummarizeDocking(const std::vector<const RunSummary*>& runs);

/// One run's true errors over t ≥ settle_s (for the push scenarios, pushes included).
struct RegulationStats {
  int periods = 0;
  AxisArray rms{}, max_abs{};  ///< x, y, z (m), yaw (rad); NaN with no period
  double fitness_min = 0.0, fitness_mean = 0.0;  ///< of the estimates; NaN with no period
};

RegulationStats SummarizeRegulation(const std::vector<sim::TelemetryRow>& rows, double settle_s);

}  // namespace stereodock::report
