// The docking strategy of paper §5.1/§6.5 and Fig. 9 (docs/docking.md), one control period at a
// time: approach -> visual servoing -> docking -> docked, with the paper's retry (leaving
// the ±20 mm tolerance suspends docking) and, beyond the paper, a marker-lost branch:
// lost for longer than a timeout -> safe (zero thrust) -> back off -> approach again.
// No thrust is ever computed from a pose that is not from the current frame.
#pragma once

#include <string>
#include <vector>

#include "stereodock/control/p_controller.h"
#include "stereodock/control/rate_filter.h"

namespace stereodock::docking {

enum class DockingState {
  kApproach,  ///< A: slow constant forward thrust until the marker is detected
  kServoing,  ///< B: regulate to the servoing pose (x_d -> 0.600 m)
  kDocking,   ///< C: x_d falls at 30 mm/s towards 0.350 m while servoing continues
  kDocked,    ///< D: x_d = 0.350 m reached and held
  kSafe,      ///< marker lost too long: zero thrust for safe_hold_s
  kBackOff,   ///< then reverse slowly for back_off_s, then approach again
  kSearch,    ///< after the safe hold, when the marker left the view near its edge: sway,
              ///< yaw, or turn to face it while swaying, towards the side it left, for up
              ///< to search_s, then back off (DockingOptions::search_*)
  kAborted,   ///< no progress towards docking (e.g. a failed thruster), or an approach that
              ///< detects nothing for approach_timeout_s: zero thrust, terminal
};
const char* DockingStateName(DockingState s);
/// The paper's letters A-D for the first four states; "L" (safe), "R" (back off), "S"
/// (search), "X" (aborted).
const char* DockingStateLetter(DockingState s);

struct DockingOptions {
  double servo_x_m = 0.600;        ///< x_d while servoing (paper §5.4.2)
  double docked_x_m = 0.350;       ///< x_d when docked
  double y_m = 0.0, z_m = -0.067;  ///< y_d, z_d
  double yaw_rad = 0.0;            ///< yaw_d
  double tolerance_m = 0.020;      ///< |e_y|, |e_z| within this to dock (paper §6.5)
  int stable_periods = 5;          ///< consecutive periods within tolerance (165 ms)
  /// |e_x| must also be within this to start docking (beyond the paper, which checks y and z
  /// only: without it a marker detected at 1 m with y, z aligned would start the x_d ramp
  /// from 0.6 m while the vehicle is still far away).
  double start_x_tolerance_m = 0.030;
  double x_rate_mps = 0.030;       ///< rate of x_d while docking (and while retreating)
  double docked_x_tolerance_m = 0.010;  ///< |e_x| within this at x_d = docked_x_m
  int docked_periods = 5;          ///< consecutive periods to declare docked
  double detect_fitness = 0.5;     ///< F needed to leave approach (paper §6.5)
  int detect_frames = 3;           ///< consecutive detections needed to leave approach (100 ms)
  double approach_surge_v = 2.1;   ///< v1 during approach (slow forward), V
  double lost_timeout_s = 1.0;     ///< marker not seen this long -> safe state
  double safe_hold_s = 2.0;        ///< zero thrust this long
  double back_off_s = 3.0;         ///< then reverse for this long
  double back_off_surge_v = 2.9;   ///< v1 while backing off (slow reverse), V
  double max_pose_age_s = 0.050;   ///< a pose older than this (> one 33 ms frame) is stale
  /// Search: when the marker's bearing atan2(y, x) in H, extrapolated from its last
  /// detections by search_lookahead_s, is at least this (rad; the cameras' half field of
  /// view is ~0.67 rad, a marker hidden while servoing sits within ~0.03 rad), it most
  /// likely left the view sideways, and after the safe hold the vehicle yaws towards it.
  double search_bearing_rad = 0.15;
  double search_lookahead_s = 0.3;
  double search_s = 8.0;           ///< longest search before backing off, s
  double search_yaw_offset_v = 0.6;  ///< |v3 - 2.5| (yaw) while searching, V
  /// Beyond the search by yawing: when the marker was last seen turned by less than
  /// search_turned_rad (its yaw in H, extrapolated like the bearing), it did not leave the
  /// view by the vehicle turning but by the vehicle drifting sideways (a current, a push):
  /// yawing towards it would turn the marker's face further from the cameras (the estimator
  /// searches ±17°), so the search sways towards it instead, at |v2 - 2.5| =
  /// search_sway_offset_v, heading kept. 0 V: always yaw (before 2026-12-15).
  double search_turned_rad = 0.15;
  double search_sway_offset_v = 1.2;
  /// A marker last seen turned (beyond search_turned_rad) is searched by yawing towards its
  /// bearing only when that leaves it turned by less than this: the marker's yaw in H minus
  /// its bearing does not change when the vehicle yaws, and the estimator finds yaws within
  /// ±0.30 rad (the search box's ε of ±0.15), so 0.25 rad keeps a margin. Beyond it (turned
  /// one way and off to the other side, e.g. after a yaw search overshot) the search turns
  /// the vehicle to face the marker (by its expected yaw, for |yaw| / search_yaw_rate_rad_s)
  /// while swaying towards the side where that turn puts it. Used only when
  /// search_sway_offset_v > 0.
  double search_yaw_band_rad = 0.25;
  /// The vehicle's yaw rate at |v3 - 2.5| = search_yaw_offset_v, rad/s, for the time of the
  /// facing turn above (0.2 rad/s: the default vehicle turned 70° in 6 s of search,
  /// docs/docking.md).
  double search_yaw_rate_rad_s = 0.2;
  /// A marker lost while the vehicle was turning (a yaw push): its bearing and its yaw in H
  /// both changing faster than this, in the same direction (a turn of the vehicle moves both
  /// alike; a sideways drift moves only the bearing), is searched by yawing back towards its
  /// bearing even when it was last seen mid-view (|bearing| < search_bearing_rad): it was
  /// lost by turning away (a push of 30° in 1 s loses it at a bearing of 3°, with the
  /// estimator's tracking behind the image motion), and swaying or backing off does not
  /// bring a turned marker back (docs/docking.md). 0 rad/s: off.
  double search_turning_rad_s = 0.15;
  /// Watchdog (dock mode only): servoing or docking without progress for this long aborts
  /// the run with zero thrust. Progress: the alignment error max(|e_y|, |e_z|, |e_x| beyond
  /// start_x_tolerance_m) reaching a new low by progress_step_m, docking starting, or x_d
  /// falling while docking. Catches what the vehicle cannot correct, e.g. a dead thruster.
  double no_progress_s = 30.0;
  double progress_step_m = 0.005;
  /// More docking attempts than this abort the run. The sway loop's on/off limit cycle is
  /// about ±20 mm, so a calm docking from the front already suspends 3-6 times.
  int max_docking_attempts = 20;
  /// An approach (the first or one after a back-off) that has not detected the marker after
  /// this long aborts the run with zero thrust (beyond the paper, whose approach has no
  /// limit); 0 = no limit. At approach_surge_v the default vehicle covers ~2.7 m in 30 s, most
  /// of the 3 m pool: an approach that long is heading past the marker, e.g. into a pool wall
  /// after a failed search (docs/docking.md). In every mode.
  double approach_timeout_s = 30.0;
  bool dock_enabled = true;        ///< false: regulate at the servoing pose only (paper §6.3)
  /// Beyond the paper, off by default (docs/control.md "Sway and yaw hold during the
  /// approach"): in a period of the approach with a fresh pose of F >= approach_hold_fitness,
  /// the sway loop steers towards y_d from that pose, and the yaw loop towards yaw_d when the
  /// pose is also a fresh detection (F >= detect_fitness), while the approach's forward thrust
  /// (approach_surge_v) continues, so that a side current does not carry the marker out of
  /// view. A period without such a pose is the paper's approach (sway and yaw at 2.5 V);
  /// surge and heave are never taken from the pose here.
  bool approach_hold = false;
  /// F a pose needs to drive the approach hold's sway. Below detect_fitness on purpose: with
  /// the marker still beyond the search box (x > 1 m) the estimator's best pose sits at its
  /// far edge with F ~ 0.1-0.3, on the marker's side (its y within ~40 mm) but with a wrong
  /// orientation (yaw off by 7 deg median), hence no yaw from it; turned away from the marker
  /// (clean pool) F stayed <= 0.107 in 450 frames, and <= 0.094 in 10 800 frames under bubbles,
  /// noise, turbidity and dim light, so 0.2 is about twice that; but balls of the spheres'
  /// colours in view reach F 0.32, and the hold would steer on them; hence the second test
  /// below. Opt-in all the same (the paper's approach has no steering).
  double approach_hold_fitness = 0.2;
  /// The hold's second test (docs/control.md "A second test for the hold"): every sphere of
  /// the pose must have at least this fraction of its silhouette's sample points on its own
  /// colour in both cameras (Measurement::weakest_sphere_cover). A marker beyond the search
  /// box, seen through a pose clamped to the box, had it >= 0.03 in 94 % of such periods (939
  /// periods of 20 hold runs, median 0.27); three balls of the spheres' colours, not in the
  /// marker's layout, had it 0 in every frame (F up to 0.32). 0.03 = 2 of the 64 points,
  /// above one noisy pixel.
  double approach_hold_min_cover = 0.03;

  bool IsValid(std::string* why) const;
};

/// What the estimator delivered for this control period.
struct Measurement {
  double time_s = 0.0;      ///< control time
  bool valid = false;       ///< a fresh, valid frame was processed this period
  double age_s = 0.0;       ///< time since the frame was captured
  bool detected = false;    ///< F >= detection threshold
  double fitness = 0.0;
  /// FrameEstimate::weakest_sphere_cover: the smallest fraction of any sphere's silhouette
  /// that shows its colour, in the weaker camera (the approach hold's second test,
  /// DockingOptions::approach_hold_min_cover).
  double weakest_sphere_cover = 0.0;
  geometry::Isometry3 H_T_M = geometry::Isometry3::Identity();
};

/// One period's output.
struct DockingCommand {
  DockingState state = DockingState::kApproach;
  control::AxisVoltages voltages;  ///< the paper's v1..v4 (neutral when no fresh pose)
  control::ThrusterVoltages thrusters;  ///< what to send: mixed and dead-band compensated
  control::Setpoint setpoint;      ///< current desired pose
  bool pose_used = false;          ///< voltages were computed from this period's pose
  bool approach_hold = false;      ///< approach: sway (and yaw) came from this period's pose
  control::PoseError error;        ///< e, when pose_used
};

/// A logged state change.
struct Transition {
  double time_s = 0.0;
  DockingState from = DockingState::kApproach, to = DockingState::kApproach;
  std::string cause;
};

/// A logged event that is not a state change (the approach hold starting).
struct Note {
  double time_s = 0.0;
  std::string text;
};

class DockingStateMachine {
 public:
  /// Throws std::invalid_argument on invalid options.
  DockingStateMachine(const DockingOptions& options, const control::PController& controller);

  /// Advance one control period of length `dt_s`.
  DockingCommand Update(const Measurement& m, double dt_s);

  DockingState state() const { return state_; }
  const std::vector<Transition>& transitions() const { return transitions_; }
  /// Events that are not transitions: the start of each approach's hold (approach_hold).
  const std::vector<Note>& notes() const { return notes_; }
  /// Time of the first detection, s (negative before it).
  double first_detection_time_s() const { return first_detection_s_; }
  const DockingOptions& options() const { return options_; }
  /// Dockings started so far (1 + the number of retries).
  int docking_attempts() const { return docking_attempts_; }
  /// Where the marker is expected to be now that it is lost: the last bearing extrapolated
  /// by search_lookahead_s (rad, atan2(y, x) in H).
  double ExpectedBearing() const;
  /// The marker's yaw in H expected now, extrapolated as the bearing (rad).
  double ExpectedMarkerYaw() const;
  /// Whether the marker was lost while the vehicle turned (search_turning_rad_s): its
  /// bearing and yaw rates at the last detections both beyond that, with the same sign.
  bool LostWhileTurning() const;

 private:
  void Enter(DockingState s, double t, std::string cause);
  bool FreshDetection(const Measurement& m) const;
  /// All axes neutral in the current state, with the current setpoint (aborted).
  DockingCommand Neutral() const;
  /// A pose the approach hold's sway may steer on: fresh and finite, F >= approach_hold_fitness
  /// and every sphere partly on its colour in both cameras (approach_hold_min_cover).
  bool HoldPose(const Measurement& m) const;
  // The steps of Update, in its order.
  /// A fresh detection's bearing, yaw and side, for the search after a loss.
  void RememberDetection(const Measurement& m, double t);
  /// The transitions that need no pose: approach (detected, timed out), safe, search, back-off.
  void AdvanceWithoutPose(const Measurement& m, bool fresh, double t);
  /// The safe hold has elapsed: search towards where the marker went, or back off.
  void SearchOrBackOff(double t);
  /// A pose-using state's command from a fresh pose, after its transitions and the watchdog
  /// (aborted: neutral thrust with this period's setpoint).
  DockingCommand SteerOnPose(const Measurement& m, double t, double dt);
  /// Servoing and docking on the pose error `e`: settle, dock, suspend, advance x_d, docked.
  void AdvanceOnPose(const control::PoseError& e, double t, double dt);
  /// Why the watchdog aborts now (no progress, too many suspensions), empty if it does not.
  std::string AbortCause(double misalignment_m, double t) const;
  /// The approach's surge, with the approach hold's sway (and yaw) when it steers.
  DockingCommand ApproachCommand(const Measurement& m, bool fresh, double t);
  /// The search's sway or yaw towards the side where the marker was last seen.
  control::AxisVoltages SearchVoltages(double t) const;

  DockingOptions options_;
  control::PController controller_;
  DockingState state_ = DockingState::kApproach;
  double state_entered_s_ = 0.0;
  bool started_ = false;            ///< the first Update has set state_entered_s_
  double x_d_m_;
  int stable_count_ = 0;
  int docked_count_ = 0;
  int detect_count_ = 0;
  int hold_periods_ = 0;            ///< periods of this approach steered by the hold
  double last_seen_s_ = -1e9;
  /// atan2(y, x) of the marker in H at its detections, and its rate (low-passed), rad/s.
  control::RateFilter bearing_{0.1, 0.2};
  /// The marker's yaw in H at its detections, and its rate, rad/s (the search's choice).
  control::RateFilter marker_yaw_{0.1, 0.2};
  /// How this search moves: sway towards the marker, yaw towards its bearing, or turn to
  /// face it while swaying (DockingOptions::search_yaw_band_rad).
  enum class SearchMode { kSway, kYaw, kFaceAndSway };
  SearchMode search_mode_ = SearchMode::kYaw;
  double search_side_y_ = 0.0;      ///< y of the marker in H at its last detection, m
  double search_turn_rad_ = 0.0;    ///< kFaceAndSway: the turn that faces the marker, rad
  double search_sway_sign_ = 0.0;   ///< kFaceAndSway: +1 sway towards +y_H, -1 towards -y_H
  /// d e_y / dt over the fresh poses of the pose-using states (the kPd sway law's damping);
  /// restarted when a pose-using state is entered from another state or left.
  control::RateFilter sway_rate_{0.1, 0.2};
  double progress_s_ = 0.0;         ///< time of the last progress (watchdog)
  double best_error_m_ = 1e9;       ///< lowest alignment error since entering servoing
  int docking_attempts_ = 0;
  double first_detection_s_ = -1.0;
  std::vector<Transition> transitions_;
  std::vector<Note> notes_;
};

}  // namespace stereodock::docking
