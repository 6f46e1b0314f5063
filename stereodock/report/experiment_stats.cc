// Docking and regulation statistics of one experiment.
#include "stereodock/report/experiment_stats.h"

#include <algorithm>
#include <cmath>

#include "stereodock/report/order_statistics.h"

namespace stereodock::report {

std::string AbortCauseKind(const std::string& abort_cause) {
  std::string k = abort_cause.substr(0, abort_cause.find('('));
  const std::string tail = ": aborted";
  if (k.size() >= tail.size() && k.compare(k.size() - tail.size(), tail.size(), tail) == 0) k.resize(k.size() - tail.size());
  while (!k.empty() && (k.back() == ' ' || k.back() == ':')) k.pop_back();
  return k;
}

DockingStats SummarizeDocking(const std::vector<const RunSummary*>& runs) {
  DockingStats d;
  std::vector<double> times, rms_y, rms_z, attempts, lost;
  for (const RunSummary* r : runs) {
    ++d.runs;
    ++d.outcomes[r->outcome];
    if (!r->abort_cause.empty()) ++d.abort_causes[AbortCauseKind(r->abort_cause)];
    if (r->outcome == "docked") {
      ++d.docked;
      times.push_back(r->time_to_dock_s);
    }
    for (const auto& p : r->phases) {
      if (p.phase != "docking") continue;
      ++d.runs_reaching_docking;
      rms_y.push_back(p.rms[1]);
      rms_z.push_back(p.rms[2]);
    }
    d.collisions += r->collisions;
    attempts.push_back(r->docking_attempts);
    lost.push_back(r->lost_marker_s);
  }
  d.time_to_dock_median_s = Median(times);
  d.time_to_dock_max_s = Max(times);
  d.rms_y_docking_median_m = Median(rms_y);
  d.rms_z_docking_median_m = Median(rms_z);
  d.docking_attempts_mean = Mean(attempts);
  d.lost_marker_median_s = Median(lost);
  return d;
}

RegulationStats SummarizeRegulation(const std::vector<sim::TelemetryRow>& rows, double settle_s) {
  RegulationStats r;
  AxisArray sq{};
  double fitness_sum = 0.0;
  r.fitness_min = INFINITY;
  for (const auto& row : rows) {
    if (row.t_s < settle_s) continue;
    const AxisArray e = {row.true_error.x_m, row.true_error.y_m, row.true_error.z_m, row.true_error.yaw_rad};
    for (int a = 0; a < 4; ++a) {
      sq[a] += e[a] * e[a];
      r.max_abs[a] = std::max(r.max_abs[a], std::abs(e[a]));
    }
    r.fitness_min = std::min(r.fitness_min, row.fitness);
    fitness_sum += row.fitness;
    ++r.periods;
  }
  if (r.periods == 0) {
    r.rms.fill(NAN);
    r.max_abs.fill(NAN);
    r.fitness_min = r.fitness_mean = NAN;
    return r;
  }
  for (int a = 0; a < 4; ++a) r.rms[a] = std::sqrt(sq[a] / r.periods);
  r.fitness_mean = fitness_sum / r.periods;
  return r;
}

}  // namespace stereodock::report
