// The summary of one run (summary.json), of `stereodock simulate` and of `stereodock run`
// alike: outcome, time to dock from the first detection, time without the marker, frames
// and their checks, the estimator's load, thrust on a stale pose; and, where the simulator's
// truth is known, RMS and max error per axis in each phase, peak error and recovery time
// after each push, collisions and estimation accuracy (null for a camera run).
#pragma once

#include <array>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "stereodock/pipeline/frame_row.h"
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
  /// Frames whose voltages came from a pose that was not this frame's fresh one, or that
  /// thrusted without a pose (must be 0).
  int thrust_on_stale_pose = 0;

  /// The rows carry the simulator's truth. False for a camera run (`stereodock run`):
  /// sim_time_s, the phases, pushes, collisions and estimation errors are then unknown
  /// (null in summary.json), and the fields below are written.
  bool simulated = true;
  std::string source;            ///< a camera run's stereo source (io::StereoSource::Describe)
  bool live = false;             ///< live cameras
  double duration_s = 0.0;       ///< capture time of the last frame minus the first's
  std::string final_state;       ///< the state machine's state after the last frame
  int frames_detected = 0, frames_pose_used = 0;
  std::map<std::string, int> frame_checks;        ///< frames per frame-guard verdict
  std::map<std::string, double> time_in_state_s;  ///< control periods per docking state, s
};

/// The summary's figures that need no truth, accumulated frame by frame (a live camera
/// run keeps no rows): frames, checks, detections, estimator load, lost marker time, docking
/// attempts, stale-pose thrust, time per state.
class FrameTally {
 public:
  /// `max_pose_age_s`: the oldest pose the controller may use (docking.max_pose_age_s).
  explicit FrameTally(double max_pose_age_s) : max_pose_age_s_(max_pose_age_s) {}
  /// One frame, lasting `period_s` (its control period); `first_detection_s` the state
  /// machine's first detection so far (< 0: none).
  /// A simulator period skipped because the estimator was busy counts as a frame, not as a
  /// lost marker or a decision.
  void Add(const pipeline::FrameRow& row, double period_s, double first_detection_s, bool skipped = false);
  /// Writes the tally into `summary` (frames ... time_in_state_s).
  void WriteTo(RunSummary* summary) const;

 private:
  double max_pose_age_s_;
  RunSummary s_;
  double generations_ = 0.0, estimator_ms_ = 0.0;
  docking::DockingState previous_ = docking::DockingState::kApproach;
};

/// What a camera run's summary needs besides its frames.
struct CameraRunInfo {
  std::string scenario;        ///< the configuration's name
  std::uint64_t seed = 0;
  std::string outcome;         ///< docked, aborted, ended, interrupted, no_frames
  std::string source;
  bool live = false;
  double first_detection_s = -1.0;
  double docked_at_s = -1.0;   ///< the state machine's entry into docked (< 0: never)
  std::string abort_cause;     ///< the cause of its entry into aborted, if any
  double first_t_s = 0.0, last_t_s = 0.0;  ///< capture times of the first and last frame
  double wall_time_s = 0.0;
  docking::DockingState final_state = docking::DockingState::kApproach;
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

/// The summary of a camera run from its tally (`stereodock run`): the truth fields unknown.
RunSummary Summarize(const CameraRunInfo& info, const FrameTally& tally);

/// summary.json (SI units, plus *_mm and *_deg copies of the errors for reading). The keys
/// are the same for both kinds of run, in the same order, the truth ones null for a camera
/// run, which adds its own (source ... time_in_state_s) at the end.
nlohmann::ordered_json ToJson(const RunSummary& s);

}  // namespace stereodock::report
