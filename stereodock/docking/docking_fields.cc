// The field table of DockingOptions (docs/docking.md has the state machine these enter).
#include "stereodock/docking/docking_fields.h"

namespace stereodock::docking {

const params::Table<DockingOptions>& DockingFields() {
  using params::Range;
  using O = DockingOptions;
  const Range count = Range::Closed(1, 1000);
  const Range volts = Range::Closed(0, 5);
  const Range offset = Range::Closed(0, 2.5);
  static const params::Table<O> table = {
      params::Number<O>("servo_x_m", &O::servo_x_m, "m", Range::Above(0), "x_d while servoing (paper §5.4.2)"),
      params::Number<O>("docked_x_m", &O::docked_x_m, "m", Range::Above(0),
                        "x_d when docked; 0 < `docked_x_m` < `servo_x_m`"),
      params::Number<O>("y_m", &O::y_m, "m", Range::Any(), "y_d"),
      params::Number<O>("z_m", &O::z_m, "m", Range::Any(), "z_d"),
      params::Number<O>("yaw_deg", &O::yaw_rad, "deg", Range::Any(), "yaw_d (member `yaw_rad`)")
          .Scaled(params::kDegrees),
      params::Number<O>("tolerance_m", &O::tolerance_m, "m", Range::Above(0),
                        "\\|e_y\\|, \\|e_z\\| within this to start and keep docking (paper §6.5)"),
      params::Number<O>("start_x_tolerance_m", &O::start_x_tolerance_m, "m", Range::Above(0),
                        "\\|e_x\\| within this too, to start docking (beyond the paper)"),
      params::Integer<O>("stable_periods", &O::stable_periods, "periods", count,
                         "consecutive aligned periods to start docking (165 ms)"),
      params::Number<O>("x_rate_mps", &O::x_rate_mps, "m/s", Range::Above(0),
                        "rate of x_d while docking and while climbing back after a suspension"),
      params::Number<O>("docked_x_tolerance_m", &O::docked_x_tolerance_m, "m", Range::Above(0),
                        "\\|e_x\\| within this at x_d = `docked_x_m`"),
      params::Integer<O>("docked_periods", &O::docked_periods, "periods", count,
                         "consecutive periods to declare docked"),
      params::Number<O>("detect_fitness", &O::detect_fitness, "F", Range::Closed(-1, 1),
                        "F needed to leave approach (paper §6.5)"),
      params::Integer<O>("detect_frames", &O::detect_frames, "frames", count,
                         "consecutive detections needed to leave approach (100 ms)"),
      params::Number<O>("approach_surge_v", &O::approach_surge_v, "V", volts, "v1 during approach (slow forward)"),
      params::Number<O>("lost_timeout_s", &O::lost_timeout_s, "s", Range::Above(0),
                        "marker not seen this long in servoing/docking/docked → safe"),
      params::Number<O>("safe_hold_s", &O::safe_hold_s, "s", Range::AtLeast(0), "zero thrust this long"),
      params::Number<O>("back_off_s", &O::back_off_s, "s", Range::AtLeast(0),
                        "then reverse this long, then approach again"),
      params::Number<O>("back_off_surge_v", &O::back_off_surge_v, "V", volts, "v1 while backing off (slow reverse)"),
      params::Number<O>("max_pose_age_ms", &O::max_pose_age_s, "ms", Range::Closed(1, 1000),
                        "a pose older than this (more than one 33 ms frame) is stale: no thrust from it "
                        "(member `max_pose_age_s`)")
          .Scaled(params::kMillis),
      params::Number<O>("search_bearing_deg", &O::search_bearing_rad, "deg", Range::Closed(0, 90),
                        "expected bearing of a lost marker (extrapolated by `search_lookahead_s`) from which "
                        "the vehicle searches by yawing towards it (docs/docking.md); the cameras' half field "
                        "of view is ~38°")
          .Scaled(params::kDegrees),
      params::Number<O>("search_lookahead_s", &O::search_lookahead_s, "s", Range::AtLeast(0),
                        "the bearing and yaw of a lost marker are extrapolated this far")
          .NotInFile(),
      params::Number<O>("search_s", &O::search_s, "s", Range::AtLeast(0),
                        "longest search before backing off; 0: never search"),
      params::Number<O>("search_yaw_offset_v", &O::search_yaw_offset_v, "V", offset,
                        "\\|v3 − 2.5\\| while searching by yawing"),
      params::Number<O>("search_turned_deg", &O::search_turned_rad, "deg", Range::Closed(0, 90),
                        "the search sways (heading kept) towards a marker last seen turned by less than "
                        "this, i.e. carried out of view by a drift (docs/docking.md)")
          .Scaled(params::kDegrees),
      params::Number<O>("search_sway_offset_v", &O::search_sway_offset_v, "V", offset,
                        "\\|v2 − 2.5\\| while searching by swaying; 0: always yaw (as before 2026-12-15)"),
      params::Number<O>("search_yaw_band_deg", &O::search_yaw_band_rad, "deg", Range::Closed(0, 180),
                        "a turned marker whose expected yaw minus bearing is within this is searched by "
                        "yawing towards it; beyond, by turning to face it while swaying towards it")
          .Scaled(params::kDegrees),
      params::Number<O>("search_yaw_rate_deg_s", &O::search_yaw_rate_rad_s, "deg/s", Range::Above(0),
                        "the vehicle's yaw rate at `search_yaw_offset_v`: the facing turn lasts \\|yaw\\| / this")
          .Scaled(params::kDegrees),
      params::Number<O>("search_turning_deg_s", &O::search_turning_rad_s, "deg/s", Range::AtLeast(0),
                        "a marker lost while its bearing and yaw in H both moved faster than this, the same "
                        "way (the vehicle turning), is searched by yawing back even mid-view; 0: off")
          .Scaled(params::kDegrees),
      params::Number<O>("no_progress_s", &O::no_progress_s, "s", Range::Above(0),
                        "the no-progress watchdog: servoing or docking this long without progress aborts "
                        "(docs/faults.md)"),
      params::Number<O>("progress_step_m", &O::progress_step_m, "m", Range::Above(0),
                        "progress: the alignment error reaching a new low by this")
          .NotInFile(),
      params::Integer<O>("max_docking_attempts", &O::max_docking_attempts, "–", count,
                         "more dockings started than this abort the run"),
      params::Number<O>("approach_timeout_s", &O::approach_timeout_s, "s", Range::AtLeast(0),
                        "an approach without a detection this long aborts with zero thrust; 0: no limit (the "
                        "paper's)"),
      params::Flag<O>("dock_enabled", &O::dock_enabled,
                      "false: regulate at the servoing pose only (set from the scenario's `mode`)")
          .NotInFile(),
      params::Flag<O>("approach_hold", &O::approach_hold,
                      "beyond the paper: in the approach, sway from every fresh pose with F ≥ "
                      "`approach_hold_fitness` and every sphere partly on its colour, yaw from fresh detections "
                      "(docs/control.md)"),
      params::Number<O>("approach_hold_fitness", &O::approach_hold_fitness, "F", Range::Closed(-1, 1),
                        "the F a pose needs to drive the approach hold's sway"),
      params::Number<O>("approach_hold_min_cover", &O::approach_hold_min_cover, "fraction", Range::Closed(0, 1),
                        "the hold's second test: every sphere has at least this fraction of its silhouette "
                        "on its colour in both cameras; 0: F alone decides"),
  };
  return table;
}

}  // namespace stereodock::docking
