// Run summary: phases, pushes, detection, estimation accuracy.
#include "stereodock/report/run_summary.h"

#include <algorithm>
#include <cmath>
#include <map>

namespace stereodock::report {

namespace {

AxisArray ErrorOf(const control::PoseError& e) { return {e.x_m, e.y_m, e.z_m, e.yaw_rad}; }

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t k = std::min(v.size() - 1, static_cast<std::size_t>(std::ceil(q * v.size())) - (q > 0 ? 1 : 0));
  return v[k];
}

const char* kAxes[] = {"x", "y", "z", "yaw"};

// The first time from `from_s` on (and before `until_s`) at which `inside` starts to hold
// and then holds for every row over `settle_s`; -1 if never.
template <typename Inside>
double SettledFrom(const std::vector<sim::TelemetryRow>& rows, double from_s, double until_s, double settle_s,
                   Inside inside) {
  double inside_since = -1.0;
  for (const auto& r : rows) {
    if (r.t_s < from_s) continue;
    if (r.t_s >= until_s) break;
    if (!inside(r)) {
      inside_since = -1.0;
      continue;
    }
    if (inside_since < 0) inside_since = r.t_s;
    if (r.t_s - inside_since >= settle_s) return inside_since;
  }
  return -1.0;
}

}  // namespace

PushRecovery RecoverFromPush(const sim::PushParams& push, const std::vector<sim::TelemetryRow>& rows,
                             double until_s, const SummaryOptions& o) {
  PushRecovery pr;
  const int pushed = static_cast<int>(push.axis);
  pr.axis = kAxes[pushed];
  pr.start_s = push.start_s;
  pr.end_s = push.end_s();
  const AxisArray tol = {o.tolerance_m, o.tolerance_m, o.tolerance_m, o.tolerance_yaw_rad};
  for (const auto& r : rows) {
    if (r.t_s < push.start_s) continue;
    if (r.t_s >= until_s || r.t_s > push.end_s() + 10.0) break;
    const AxisArray e = ErrorOf(r.true_error);
    for (int a = 0; a < 4; ++a) pr.peak_errors[a] = std::max(pr.peak_errors[a], std::abs(e[a]));
  }
  pr.peak_error = pr.peak_errors[pushed];

  // Each axis on its own, then all at once; recovery counts from the push's end on.
  AxisArray settled_at;
  for (int a = 0; a < 4; ++a) {
    settled_at[a] = SettledFrom(rows, push.end_s(), until_s, o.settle_s, [&](const sim::TelemetryRow& r) {
      return std::abs(ErrorOf(r.true_error)[a]) <= tol[a];
    });
    pr.axis_recovered[a] = settled_at[a] >= 0.0;
    pr.axis_recovery_s[a] = pr.axis_recovered[a] ? settled_at[a] - push.start_s : 0.0;
  }
  pr.recovered = pr.axis_recovered[pushed];
  pr.recovery_s = pr.axis_recovery_s[pushed];
  const double all_at = SettledFrom(rows, push.end_s(), until_s, o.settle_s, [&](const sim::TelemetryRow& r) {
    const AxisArray e = ErrorOf(r.true_error);
    for (int a = 0; a < 4; ++a)
      if (!(std::abs(e[a]) <= tol[a])) return false;
    return true;
  });
  pr.all_recovered = all_at >= 0.0;
  pr.all_recovery_s = pr.all_recovered ? all_at - push.start_s : 0.0;

  // The last axis to settle: the pushed one unless another settles strictly later.
  int last = pushed;
  auto later = [&](int a, int b) {  // a settles strictly later than b
    const double ta = settled_at[a] < 0 ? INFINITY : settled_at[a];
    const double tb = settled_at[b] < 0 ? INFINITY : settled_at[b];
    return ta > tb;
  };
  for (int a = 0; a < 4; ++a)
    if (a != pushed && later(a, last)) last = a;
  pr.last_axis = kAxes[last];
  return pr;
}

void FrameTally::Add(const pipeline::FrameRow& r, double period_s, double first_detection_s, bool skipped) {
  ++s_.frames;
  if (r.estimated) {
    ++s_.frames_estimated;
    generations_ += r.generations;
    estimator_ms_ += r.estimator_ms;
  }
  if (r.frame == estimation::FrameCheck::kDropped) ++s_.frames_dropped;
  if (r.frame == estimation::FrameCheck::kFrozen) ++s_.frames_frozen;
  ++s_.frame_checks[estimation::FrameCheckName(r.frame)];
  s_.frames_detected += r.detected;
  s_.frames_pose_used += r.pose_used;
  s_.time_in_state_s[docking::DockingStateName(r.state)] += period_s;
  if (r.state == docking::DockingState::kDocking && previous_ != docking::DockingState::kDocking) ++s_.docking_attempts;
  previous_ = r.state;
  // A period skipped because the estimator is still busy (time-budget mode) did not lose
  // the marker: it was never looked at.
  if (skipped) return;
  if (first_detection_s >= 0.0 && r.t_s >= first_detection_s && !r.detected) s_.lost_marker_s += period_s;
  // Thrust that the state machine computed from a pose it did not have this period, or
  // from a pose that was not this frame's fresh one.
  if (!r.pose_used && (r.state == docking::DockingState::kServoing || r.state == docking::DockingState::kDocking ||
                       r.state == docking::DockingState::kDocked) &&
      !r.axis_v.IsNeutral())
    ++s_.thrust_on_stale_pose;
  if (r.pose_used && (r.frame != estimation::FrameCheck::kFresh || r.age_s > max_pose_age_s_)) ++s_.thrust_on_stale_pose;
  // The approach's sway and yaw are 2.5 V unless the approach hold steered on this
  // period's pose (docking.approach_hold).
  if (!r.pose_used && r.state == docking::DockingState::kApproach &&
      (r.axis_v.sway_v != control::kNeutralVolts || r.axis_v.yaw_v != control::kNeutralVolts))
    ++s_.thrust_on_stale_pose;
}

void FrameTally::WriteTo(RunSummary* s) const {
  s->frames = s_.frames;
  s->frames_estimated = s_.frames_estimated;
  s->frames_dropped = s_.frames_dropped;
  s->frames_frozen = s_.frames_frozen;
  s->frames_detected = s_.frames_detected;
  s->frames_pose_used = s_.frames_pose_used;
  s->frame_checks = s_.frame_checks;
  s->time_in_state_s = s_.time_in_state_s;
  s->docking_attempts = s_.docking_attempts;
  s->lost_marker_s = s_.lost_marker_s;
  s->thrust_on_stale_pose = s_.thrust_on_stale_pose;
  if (s_.frames_estimated > 0) {
    s->mean_generations = generations_ / s_.frames_estimated;
    s->mean_estimator_ms = estimator_ms_ / s_.frames_estimated;
  }
}

RunSummary Summarize(const sim::Scenario& scenario, const std::vector<sim::TelemetryRow>& rows,
                     const std::vector<sim::Event>& events, sim::Outcome outcome,
                     double first_detection_s, double wall_time_s, const SummaryOptions& o) {
  RunSummary s;
  s.scenario = scenario.name;
  s.seed = scenario.seed;
  s.outcome = sim::OutcomeName(outcome);
  s.wall_time_s = wall_time_s;
  s.first_detection_s = first_detection_s;
  const double T = scenario.control_period_s;
  s.sim_time_s = rows.empty() ? 0.0 : rows.back().t_s + T;
  FrameTally tally(scenario.docking.max_pose_age_s);
  for (const auto& r : rows) tally.Add(r, T, first_detection_s, r.fault == "estimator_busy");
  tally.WriteTo(&s);

  // Phases in order of first appearance; only the pose-using states have a setpoint.
  std::vector<std::string> order;
  std::map<std::string, PhaseStats> phases;
  std::map<std::string, AxisArray> sq;
  std::vector<double> pos_err, yaw_err;
  bool prev_collision = false;
  for (const auto& r : rows) {
    if (r.collision && !prev_collision) ++s.collisions;
    prev_collision = r.collision;
    const bool servo = r.state == docking::DockingState::kServoing || r.state == docking::DockingState::kDocking ||
                       r.state == docking::DockingState::kDocked;
    if (!servo) continue;
    const std::string name = docking::DockingStateName(r.state);
    if (!phases.count(name)) {
      order.push_back(name);
      phases[name].phase = name;
      sq[name] = {0, 0, 0, 0};
    }
    PhaseStats& p = phases[name];
    ++p.periods;
    p.duration_s += T;
    const AxisArray e = ErrorOf(r.true_error);
    for (int a = 0; a < 4; ++a) {
      sq[name][a] += e[a] * e[a];
      p.max_abs[a] = std::max(p.max_abs[a], std::abs(e[a]));
    }
    if (r.pose_used) {
      pos_err.push_back((r.est_H_T_M.translation() - r.true_H_T_M.translation()).norm());
      yaw_err.push_back(std::abs(std::remainder(
          geometry::RollPitchYaw(r.est_H_T_M.rotation()).z() - geometry::RollPitchYaw(r.true_H_T_M.rotation()).z(),
          2 * M_PI)));
    }
  }
  for (const auto& name : order) {
    PhaseStats p = phases[name];
    for (int a = 0; a < 4; ++a) p.rms[a] = std::sqrt(sq[name][a] / std::max(1, p.periods));
    s.phases.push_back(p);
  }
  s.est_position_error_median_m = Quantile(pos_err, 0.5);
  s.est_position_error_p95_m = Quantile(pos_err, 0.95);
  s.est_position_error_max_m = pos_err.empty() ? 0.0 : *std::max_element(pos_err.begin(), pos_err.end());
  s.est_yaw_error_median_rad = Quantile(yaw_err, 0.5);

  const std::string into_aborted = std::string("-> ") + docking::DockingStateName(docking::DockingState::kAborted) + ": ";
  for (const auto& e : events) {
    if (e.kind == "docked" && s.docked_at_s < 0) s.docked_at_s = e.t_s;
    const std::size_t k = e.kind == "transition" ? e.text.find(into_aborted) : std::string::npos;
    if (k != std::string::npos && s.abort_cause.empty()) s.abort_cause = e.text.substr(k + into_aborted.size());
  }
  if (outcome == sim::Outcome::kDocked && first_detection_s >= 0.0) s.time_to_dock_s = s.docked_at_s - first_detection_s;

  // Pushes: each is searched up to the next push's start.
  for (const auto& push : scenario.disturbances.pushes) {
    double until_s = INFINITY;
    for (const auto& other : scenario.disturbances.pushes)
      if (other.start_s > push.start_s) until_s = std::min(until_s, other.start_s);
    s.pushes.push_back(RecoverFromPush(push, rows, until_s, o));
  }
  return s;
}

RunSummary Summarize(const CameraRunInfo& info, const FrameTally& tally) {
  RunSummary s;
  s.simulated = false;
  s.scenario = info.scenario;
  s.seed = info.seed;
  s.outcome = info.outcome;
  s.wall_time_s = info.wall_time_s;
  s.first_detection_s = info.first_detection_s;
  s.docked_at_s = info.docked_at_s;
  if (info.outcome == "docked" && info.first_detection_s >= 0.0 && info.docked_at_s >= 0.0)
    s.time_to_dock_s = info.docked_at_s - info.first_detection_s;
  s.abort_cause = info.abort_cause;
  tally.WriteTo(&s);
  s.source = info.source;
  s.live = info.live;
  s.duration_s = s.frames > 0 ? info.last_t_s - info.first_t_s : 0.0;
  s.final_state = docking::DockingStateName(info.final_state);
  return s;
}

nlohmann::ordered_json ToJson(const RunSummary& s) {
  using nlohmann::ordered_json;
  ordered_json j;
  j["scenario"] = s.scenario;
  j["seed"] = s.seed;
  j["outcome"] = s.outcome;
  j["time_to_dock_s"] = s.time_to_dock_s >= 0 ? ordered_json(s.time_to_dock_s) : ordered_json(nullptr);
  j["first_detection_s"] = s.first_detection_s >= 0 ? ordered_json(s.first_detection_s) : ordered_json(nullptr);
  j["docked_at_s"] = s.docked_at_s >= 0 ? ordered_json(s.docked_at_s) : ordered_json(nullptr);
  const ordered_json unknown(nullptr);  // needs the simulator's truth: null for a camera run
  j["sim_time_s"] = s.simulated ? ordered_json(s.sim_time_s) : unknown;
  j["wall_time_s"] = s.wall_time_s;
  j["realtime_factor"] = s.simulated ? ordered_json(s.wall_time_s > 0 ? s.sim_time_s / s.wall_time_s : 0.0) : unknown;
  ordered_json phases = ordered_json::array();
  for (const auto& p : s.phases) {
    ordered_json pj;
    pj["phase"] = p.phase;
    pj["duration_s"] = p.duration_s;
    for (int a = 0; a < 4; ++a) {
      const bool yaw = a == 3;
      const double k = yaw ? 180.0 / M_PI : 1000.0;
      const std::string unit = yaw ? "_deg" : "_mm";
      pj[std::string("rms_") + kAxes[a] + unit] = k * p.rms[a];
      pj[std::string("max_") + kAxes[a] + unit] = k * p.max_abs[a];
    }
    phases.push_back(pj);
  }
  j["phases"] = s.simulated ? phases : unknown;
  ordered_json pushes = ordered_json::array();
  for (const auto& p : s.pushes) {
    ordered_json pj;
    pj["axis"] = p.axis;
    pj["start_s"] = p.start_s;
    pj["end_s"] = p.end_s;
    if (p.axis == "yaw") {
      pj["peak_error_deg"] = p.peak_error * 180.0 / M_PI;
    } else {
      pj["peak_error_mm"] = 1000.0 * p.peak_error;
    }
    pj["recovered"] = p.recovered;
    pj["recovery_s"] = p.recovered ? ordered_json(p.recovery_s) : ordered_json(nullptr);
    pj["recovered_all_axes"] = p.all_recovered;
    pj["recovery_all_axes_s"] = p.all_recovered ? ordered_json(p.all_recovery_s) : ordered_json(nullptr);
    pj["last_axis"] = p.last_axis;
    ordered_json peaks, recoveries;
    for (int a = 0; a < 4; ++a) {
      const bool yaw = a == 3;
      peaks[std::string(kAxes[a]) + (yaw ? "_deg" : "_mm")] = (yaw ? 180.0 / M_PI : 1000.0) * p.peak_errors[a];
      recoveries[kAxes[a]] = p.axis_recovered[a] ? ordered_json(p.axis_recovery_s[a]) : ordered_json(nullptr);
    }
    pj["peak_errors"] = peaks;
    pj["axis_recovery_s"] = recoveries;
    pushes.push_back(pj);
  }
  j["pushes"] = s.simulated ? pushes : unknown;
  j["lost_marker_s"] = s.lost_marker_s;
  j["collisions"] = s.simulated ? ordered_json(s.collisions) : unknown;
  j["docking_attempts"] = s.docking_attempts;
  j["abort_cause"] = s.abort_cause.empty() ? ordered_json(nullptr) : ordered_json(s.abort_cause);
  j["frames"] = s.frames;
  j["frames_estimated"] = s.frames_estimated;
  j["frames_dropped"] = s.frames_dropped;
  j["frames_frozen"] = s.frames_frozen;
  j["mean_generations_per_frame"] = s.mean_generations;
  j["mean_estimator_ms"] = s.mean_estimator_ms;
  if (s.simulated) {
    j["estimation_error"] = {{"position_median_mm", 1000 * s.est_position_error_median_m},
                             {"position_p95_mm", 1000 * s.est_position_error_p95_m},
                             {"position_max_mm", 1000 * s.est_position_error_max_m},
                             {"yaw_median_deg", s.est_yaw_error_median_rad * 180 / M_PI}};
  } else {
    j["estimation_error"] = unknown;
  }
  j["thrust_on_stale_pose"] = s.thrust_on_stale_pose;
  if (!s.simulated) {
    j["source"] = s.source;
    j["live"] = s.live;
    j["duration_s"] = s.duration_s;
    j["final_state"] = s.final_state;
    j["frames_detected"] = s.frames_detected;
    j["frames_pose_used"] = s.frames_pose_used;
    ordered_json checks = ordered_json::object();
    for (const auto& [k, v] : s.frame_checks) checks[k] = v;
    j["frame_checks"] = checks;
    ordered_json states = ordered_json::object();
    for (const auto& [k, v] : s.time_in_state_s) states[k] = v;
    j["time_in_state_s"] = states;
  }
  return j;
}

}  // namespace stereodock::report
