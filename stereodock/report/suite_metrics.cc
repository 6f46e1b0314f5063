// The metrics of a suite's columns and the cells that sum up a cell's runs (suite_metrics.h).
#include "stereodock/report/suite_metrics.h"

#include <algorithm>

#include "stereodock/geometry/pose.h"
#include "stereodock/io/file_util.h"
#include "stereodock/report/number_format.h"
#include "stereodock/report/order_statistics.h"

namespace stereodock::report {

namespace {

using S = SuiteStat;

// Kind, label, unit, doc, default stats, digits, needs text, takes window, docking only.
const std::vector<MetricInfo> kMetrics = {
    {"docked", MetricKind::kRun, "docked", "", "1 when the run docked (outcome docked)", {S::kFraction}, 0, false, false, true},
    {"outcome_is", MetricKind::kRun, "runs ending", "", "1 when the run's outcome is `text` (docked, timeout, aborted, false_dock, completed)",
     {S::kSum}, 0, true, false, false},
    {"time_to_dock_s", MetricKind::kRun, "time to dock", "s", "from the first detection to docked; NaN when not docked",
     {S::kMedian, S::kMax}, 1, false, false, true},
    {"docking_attempts", MetricKind::kRun, "docking attempts", "", "entries into the docking state", {S::kMedian, S::kMax}, 0,
     false, false, true},
    {"lost_marker_s", MetricKind::kRun, "lost-marker time", "s", "time after the first detection without a detection",
     {S::kMedian, S::kMax}, 1, false, false, false},
    {"first_detection_s", MetricKind::kRun, "first detection", "s", "time of the first detection; NaN without one",
     {S::kMedian, S::kMax}, 1, false, false, false},
    {"thrust_on_stale_pose", MetricKind::kRun, "thrust on a stale pose", "", "frames thrusting on a pose not fresh (must be 0)",
     {S::kSum}, 0, false, false, false},
    {"collisions", MetricKind::kRun, "collisions", "", "rod collision episodes with the station face", {S::kSum}, 0, false, false,
     false},
    {"frames_dropped", MetricKind::kRun, "frames dropped", "", "frames the frame guard called dropped", {S::kSum}, 0, false, false,
     false},
    {"frames_frozen", MetricKind::kRun, "frames frozen", "", "frames the frame guard called frozen", {S::kSum}, 0, false, false,
     false},
    {"est_error_median_mm", MetricKind::kRun, "estimation error median", "mm",
     "median |p_est - p_true| over the frames whose pose was used", {S::kMedian}, 2, false, false, false},
    {"est_error_p95_mm", MetricKind::kRun, "estimation error p95", "mm", "nearest-rank p95 of the same", {S::kMedian, S::kMax}, 1,
     false, false, false},
    {"rms_e_y_docking_mm", MetricKind::kRun, "RMS e_y while docking", "mm", "RMS true e_y in the docking state; NaN if never in it",
     {S::kMedian}, 1, false, false, true},
    {"rms_e_z_docking_mm", MetricKind::kRun, "RMS e_z while docking", "mm", "RMS true e_z in the docking state; NaN if never in it",
     {S::kMedian}, 1, false, false, true},
    {"mean_generations", MetricKind::kRun, "GA generations per frame", "", "mean generations per estimated frame", {S::kMean}, 1,
     false, false, false},
    {"events", MetricKind::kRun, "events", "", "events whose \"kind: text\" (events.log) contains `text`, in the window",
     {S::kSum}, 0, true, true, false},
    {"first_event_s", MetricKind::kRun, "first event", "s", "time of the first such event in the window; NaN without one",
     {S::kMedian, S::kMin, S::kMax}, 1, true, true, false},
    {"marker_abs_y_at_servoing_mm", MetricKind::kRun, "|y| of the marker at servoing's start", "mm",
     "true |y| of the marker in H at the first change from approach to servoing", {S::kMedian, S::kMax}, 0, false, false, false},
    {"vehicle_y_at_servoing_mm", MetricKind::kRun, "vehicle's y in W at servoing's start", "mm",
     "true y of the vehicle in W at the first servoing row", {S::kMedian, S::kMax}, 0, false, false, false},
    {"vehicle_vy_at_servoing_mmps", MetricKind::kRun, "vehicle's sideways speed at servoing's start", "mm/s",
     "its mean y speed in W over the 15 periods (0.5 s) before", {S::kMedian, S::kMax}, 0, false, false, false},
    {"true_e_x_mm", MetricKind::kSignal, "true e_x", "mm", "desired - true x, in H", {S::kMedian}, 1, false, true, false},
    {"true_e_y_mm", MetricKind::kSignal, "true e_y", "mm", "desired - true y, in H", {S::kMedian}, 1, false, true, false},
    {"true_e_z_mm", MetricKind::kSignal, "true e_z", "mm", "desired - true z, in H", {S::kMedian}, 1, false, true, false},
    {"true_e_yaw_deg", MetricKind::kSignal, "true e_yaw", "deg", "desired - true yaw", {S::kMedian}, 2, false, true, false},
    {"true_yaw_deg", MetricKind::kSignal, "true yaw of the marker", "deg", "the marker's true yaw in H", {S::kMax}, 1, false,
     true, false},
    {"fitness", MetricKind::kSignal, "F", "", "the estimate's fitness (estimated frames only)", {S::kMax}, 3, false, true, false},
    {"detected", MetricKind::kSignal, "detected frames", "", "1 when the frame's estimate detected the marker", {S::kSum}, 0,
     false, true, false},
    {"undetected", MetricKind::kSignal, "frames without detection", "", "1 when it did not", {S::kSum}, 0, false, true, false},
    {"estimated", MetricKind::kSignal, "estimated frames", "", "1 when the estimator took the frame", {S::kSum}, 0, false, true,
     false},
    {"pose_used", MetricKind::kSignal, "periods steered by a pose", "", "1 when thrust came from the frame's pose", {S::kSum}, 0,
     false, true, false},
    {"transitions", MetricKind::kText, "transitions", "", "the state machine's transitions in the window (\"from -> to: cause\")",
     {}, 0, false, true, false},
};

bool InWindow(const MetricSpec& spec, double t_s) { return t_s >= spec.from_s && t_s <= spec.to_s; }

bool InStates(const MetricSpec& spec, docking::DockingState s) {
  return spec.states.empty() || std::find(spec.states.begin(), spec.states.end(), s) != spec.states.end();
}

// One row's value of a signal; NaN where it has none.
double SignalValue(const std::string& metric, const sim::TelemetryRow& r) {
  if (metric == "true_e_x_mm") return 1000.0 * r.true_error.x_m;
  if (metric == "true_e_y_mm") return 1000.0 * r.true_error.y_m;
  if (metric == "true_e_z_mm") return 1000.0 * r.true_error.z_m;
  if (metric == "true_e_yaw_deg") return r.true_error.yaw_rad * 180.0 / M_PI;
  if (metric == "true_yaw_deg") return geometry::RollPitchYaw(r.true_H_T_M.rotation()).z() * 180.0 / M_PI;
  if (metric == "fitness") return r.estimated ? r.fitness : NAN;
  if (metric == "detected") return r.detected ? 1.0 : 0.0;
  if (metric == "undetected") return r.detected ? 0.0 : 1.0;
  if (metric == "estimated") return r.estimated ? 1.0 : 0.0;
  if (metric == "pose_used") return r.pose_used ? 1.0 : 0.0;
  return NAN;
}

double Reduce(RowReduce reduce, const std::vector<double>& v) {
  if (reduce == RowReduce::kSum) {
    double sum = 0.0;
    for (double x : v) sum += x;
    return sum;
  }
  if (v.empty()) return NAN;
  switch (reduce) {
    case RowReduce::kRms: {
      double sq = 0.0;
      for (double x : v) sq += x * x;
      return std::sqrt(sq / static_cast<double>(v.size()));
    }
    case RowReduce::kMaxAbs: {
      double m = 0.0;
      for (double x : v) m = std::max(m, std::abs(x));
      return m;
    }
    case RowReduce::kMax: return Max(v);
    case RowReduce::kMin: return *std::min_element(v.begin(), v.end());
    case RowReduce::kMean: return Mean(v);
    case RowReduce::kP99: return NearestRank(v, 0.99);
    default: return NAN;
  }
}

double SignalMetric(const MetricSpec& spec, const ScenarioRun& run) {
  std::vector<double> v;
  for (const auto& r : run.rows) {
    if (!InWindow(spec, r.t_s) || !InStates(spec, r.state)) continue;
    const double x = SignalValue(spec.metric, r);
    if (std::isfinite(x)) v.push_back(x);
  }
  return Reduce(spec.reduce, v);
}

double PhaseRms(const RunSummary& s, int axis) {
  for (const auto& p : s.phases)
    if (p.phase == "docking") return 1000.0 * p.rms[axis];
  return NAN;
}

// The first row in servoing (after_approach: the first that follows an approach row), or -1.
long FirstServoingRow(const std::vector<sim::TelemetryRow>& rows, bool after_approach) {
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (rows[i].state != docking::DockingState::kServoing) continue;
    if (!after_approach || (i > 0 && rows[i - 1].state == docking::DockingState::kApproach)) return static_cast<long>(i);
  }
  return -1;
}

double ServoingStartMetric(const std::string& metric, const std::vector<sim::TelemetryRow>& rows) {
  if (metric == "marker_abs_y_at_servoing_mm") {
    const long i = FirstServoingRow(rows, true);
    return i < 0 ? NAN : 1000.0 * std::abs(rows[i].true_H_T_M.translation().y());
  }
  const long i = FirstServoingRow(rows, false);
  if (i < 0) return NAN;
  if (metric == "vehicle_y_at_servoing_mm") return 1000.0 * rows[i].W_T_H.translation().y();
  if (i < 15) return NAN;
  const auto& a = rows[i - 15];
  return 1000.0 * (rows[i].W_T_H.translation().y() - a.W_T_H.translation().y()) / (rows[i].t_s - a.t_s);
}

double EventMetric(const MetricSpec& spec, const ScenarioRun& run) {
  double count = 0.0;
  for (const auto& e : run.events) {
    if (!InWindow(spec, e.t_s) || (e.kind + ": " + e.text).find(spec.text) == std::string::npos) continue;
    if (spec.metric == "first_event_s") return e.t_s;
    count += 1.0;
  }
  return spec.metric == "first_event_s" ? NAN : count;
}

std::string Digits(double v, int digits) { return FixedOr(v, digits, "–"); }

}  // namespace

const std::vector<MetricInfo>& Metrics() { return kMetrics; }

const MetricInfo* FindMetric(const std::string& name) {
  for (const auto& m : kMetrics)
    if (name == m.name) return &m;
  return nullptr;
}

const char* SuiteStatName(SuiteStat s) {
  switch (s) {
    case S::kMedian: return "median";
    case S::kMean: return "mean";
    case S::kMin: return "min";
    case S::kMax: return "max";
    case S::kSum: return "sum";
    case S::kFraction: return "fraction";
  }
  return "?";
}

const char* RowReduceName(RowReduce r) {
  switch (r) {
    case RowReduce::kNone: return "none";
    case RowReduce::kRms: return "rms";
    case RowReduce::kMaxAbs: return "max_abs";
    case RowReduce::kMax: return "max";
    case RowReduce::kMin: return "min";
    case RowReduce::kMean: return "mean";
    case RowReduce::kSum: return "sum";
    case RowReduce::kP99: return "p99";
  }
  return "?";
}

std::string DefaultMetricName(const MetricSpec& spec) {
  std::string name = spec.metric;
  if (spec.reduce != RowReduce::kNone) name += std::string("_") + RowReduceName(spec.reduce);
  if (!spec.text.empty() && spec.metric == "outcome_is") name = spec.text;
  return name;
}

std::string DefaultMetricTitle(const MetricSpec& spec) {
  const MetricInfo* info = FindMetric(spec.metric);
  if (!info) return spec.metric;
  std::string t = info->label;
  if (spec.metric == "outcome_is") t += " " + spec.text;
  if (spec.metric == "events" || spec.metric == "first_event_s") t += " \"" + spec.text + "\"";
  static const char* kReduceLabel[] = {"", "RMS", "max |·|", "max", "min", "mean", "sum", "p99"};
  if (spec.reduce != RowReduce::kNone) t = std::string(kReduceLabel[static_cast<int>(spec.reduce)]) + " " + t;
  if (std::isfinite(spec.from_s) || std::isfinite(spec.to_s)) {
    if (std::isfinite(spec.from_s) && std::isfinite(spec.to_s))
      t += ", " + io::FormatDouble(spec.from_s) + "–" + io::FormatDouble(spec.to_s) + " s";
    else if (std::isfinite(spec.from_s))
      t += " after " + io::FormatDouble(spec.from_s) + " s";
    else
      t += " until " + io::FormatDouble(spec.to_s) + " s";
  }
  const bool plain = spec.stats.size() == 1 && (spec.stats[0] == S::kFraction || spec.stats[0] == S::kSum);
  if (!plain && !spec.stats.empty()) {
    t += ",";
    for (std::size_t i = 0; i < spec.stats.size(); ++i) t += std::string(i ? " / " : " ") + SuiteStatName(spec.stats[i]);
  }
  if (*info->unit) t += std::string(" [") + info->unit + "]";
  if (spec.docked_runs_only) t += " (docked runs)";
  return t;
}

double RunValue(const MetricSpec& spec, const ScenarioRun& run) {
  const RunSummary& s = run.summary;
  const std::string& m = spec.metric;
  const bool docked = s.outcome == "docked";
  if (m == "docked") return docked ? 1.0 : 0.0;
  if (m == "outcome_is") return s.outcome == spec.text ? 1.0 : 0.0;
  if (m == "time_to_dock_s") return docked ? s.time_to_dock_s : NAN;
  if (m == "docking_attempts") return s.docking_attempts;
  if (m == "lost_marker_s") return s.lost_marker_s;
  if (m == "first_detection_s") return s.first_detection_s >= 0 ? s.first_detection_s : NAN;
  if (m == "thrust_on_stale_pose") return s.thrust_on_stale_pose;
  if (m == "collisions") return s.collisions;
  if (m == "frames_dropped") return s.frames_dropped;
  if (m == "frames_frozen") return s.frames_frozen;
  if (m == "est_error_median_mm") return 1000.0 * s.est_position_error_median_m;
  if (m == "est_error_p95_mm") return 1000.0 * s.est_position_error_p95_m;
  if (m == "rms_e_y_docking_mm") return PhaseRms(s, 1);
  if (m == "rms_e_z_docking_mm") return PhaseRms(s, 2);
  if (m == "mean_generations") return s.mean_generations;
  if (m == "events" || m == "first_event_s") return EventMetric(spec, run);
  if (m == "marker_abs_y_at_servoing_mm" || m == "vehicle_y_at_servoing_mm" || m == "vehicle_vy_at_servoing_mmps")
    return ServoingStartMetric(m, run.rows);
  return SignalMetric(spec, run);
}

std::string RunText(const MetricSpec& spec, const ScenarioRun& run) {
  std::string out;
  for (const auto& e : run.events)
    if (e.kind == "transition" && InWindow(spec, e.t_s)) out += (out.empty() ? "" : "; ") + e.text;
  return out;
}

std::string NumberCell(const MetricSpec& spec, const std::vector<double>& values, const std::vector<bool>& docked,
                       bool regulation) {
  const MetricInfo* info = FindMetric(spec.metric);
  if (regulation && info && info->docking_only) return "–";
  std::vector<double> v;
  int runs = 0;
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (spec.docked_runs_only && !docked[i]) continue;
    ++runs;
    if (std::isfinite(values[i])) v.push_back(values[i]);
  }
  std::string cell;
  for (std::size_t k = 0; k < spec.stats.size(); ++k) {
    if (k) cell += " / ";
    double sum = 0.0;
    for (double x : v) sum += x;
    switch (spec.stats[k]) {
      case S::kMedian: cell += Digits(Median(v), spec.digits); break;
      case S::kMean: cell += Digits(Mean(v), spec.digits); break;
      case S::kMin: cell += Digits(v.empty() ? NAN : *std::min_element(v.begin(), v.end()), spec.digits); break;
      case S::kMax: cell += Digits(Max(v), spec.digits); break;
      case S::kSum: cell += Digits(sum, spec.digits); break;
      case S::kFraction: cell += Digits(sum, 0) + "/" + std::to_string(runs); break;
    }
  }
  return cell;
}

std::string TextCell(const std::vector<std::string>& texts) {
  std::string cell;
  bool any = false;
  for (std::size_t i = 0; i < texts.size(); ++i) {
    cell += (i ? " / " : "") + (texts[i].empty() ? std::string("–") : texts[i]);
    any |= !texts[i].empty();
  }
  return any ? cell : "–";
}

}  // namespace stereodock::report
