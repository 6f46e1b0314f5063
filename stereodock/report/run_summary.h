// The summary of one closed-loop run (summary.json): outcome, time to dock from the first
// detection, RMS and max error per axis in each phase, peak error and recovery time after
// each push, time without the marker, estimation accuracy against the simulator's truth.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "stereodock/sim/closed_loop.h"

namespace stereodock::report {

/// Errors per axis: x, y, z in m, yaw in rad.
using AxisArray = std::array<double, 4>;

struct PhaseStats {
  std::string phase;          ///< docking state name
  double duration_s = 0.0;
  int periods = 0;
  AxisArray rms{}, max_abs{};  ///< of the true error (desired - true)
};

/// Recovery after one push (paper §6.4). A push moves the pushed axis, but the others move
/// too (a yaw push swings the marker sideways in H), so recovery is measured on every axis:
/// an axis is inside when |true error| ≤ the tolerance (SummaryOptions: x, y, z within
/// ±20 mm, yaw within ±2°). Everything is searched from the push's start (recovery from its
/// end) up to the next push's start or the end of the run.
struct PushRecovery {
  std::string axis;            ///< the pushed axis: x, y, z or yaw
  double start_s = 0.0, end_s = 0.0;
  double peak_error = 0.0;     ///< largest |true error| on the pushed axis (m or rad), up to 10 s after the end
  bool recovered = false;      ///< the pushed axis alone came back (the measure before every axis counted)
  double recovery_s = 0.0;     ///< from the push's start until the pushed axis stays inside for settle_s
  AxisArray peak_errors{};     ///< largest |true error| of each axis, same window as peak_error
  std::array<bool, 4> axis_recovered{};  ///< each axis on its own
  AxisArray axis_recovery_s{};           ///< each axis on its own, as recovery_s (0 when not recovered)
  bool all_recovered = false;  ///< every axis inside at once, and staying so for settle_s
  double all_recovery_s = 0.0; ///< from the push's start until then (0 when not recovered)
  /// The axis that settles last on its own (one that never does counts as last; ties go to
  /// the pushed axis, then x, y, z, yaw): what holds up the recovery of every axis.
  std::string last_axis;
};

struct RunSummary {
  std::string scenario;
  std::uint64_t seed = 0;
  std::string outcome;
  double sim_time_s = 0.0;
  double wall_time_s = 0.0;
  double first_detection_s = -1.0;
  double docked_at_s = -1.0;
  double time_to_dock_s = -1.0;  ///< docked_at - first_detection, when docked
  std::vector<PhaseStats> phases;
  std::vector<PushRecovery> pushes;
  double lost_marker_s = 0.0;    ///< time after the first detection without a detection
  int collisions = 0;            ///< contact episodes of the rod with the station face
  int docking_attempts = 0;      ///< entries into the docking state
  /// The cause the state machine gave for entering the aborted state (docs/docking.md,
  /// e.g. "docking suspended 20 times: aborted"); empty if it never did.
  std::string abort_cause;
  int frames = 0, frames_estimated = 0, frames_dropped = 0, frames_frozen = 0;
  double mean_generations = 0.0, mean_estimator_ms = 0.0;
  /// |estimate - truth| while the pose was used: position (m) and yaw (rad).
  double est_position_error_median_m = 0.0, est_position_error_p95_m = 0.0,
         est_position_error_max_m = 0.0, est_yaw_error_median_rad = 0.0;
  int thrust_on_stale_pose = 0;  ///< periods that thrusted from a missing/stale pose (must be 0)
};

/// Tolerances used for the recovery times.
struct SummaryOptions {
  /// Recovery band of x, y, z (m) and of yaw (rad), and how long an error must stay inside it.
  double tolerance_m = 0.020;
  double tolerance_yaw_rad = 2.0 * M_PI / 180.0;
  double settle_s = 2.0;
};

/// Recovery after `push`, from `rows` (in time order) with t < `until_s` (the next push's
/// start, or infinity).
PushRecovery RecoverFromPush(const sim::PushParams& push, const std::vector<sim::TelemetryRow>& rows,
                             double until_s, const SummaryOptions& options = {});

RunSummary Summarize(const sim::Scenario& scenario, const std::vector<sim::TelemetryRow>& rows,
                     const std::vector<sim::Event>& events, sim::Outcome outcome,
                     double first_detection_s, double wall_time_s,
                     const SummaryOptions& options = {});

/// summary.json (SI units, plus *_mm and *_deg copies of the errors for reading).
nlohmann::ordered_json ToJson(const RunSummary& s);

}  // namespace stereodock::report
