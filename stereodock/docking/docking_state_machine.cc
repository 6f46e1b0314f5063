// Docking state machine (paper Fig. 9) with the marker-lost safety branch.
#include "stereodock/docking/docking_state_machine.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "stereodock/docking/docking_fields.h"

namespace stereodock::docking {

using control::AxisVoltages;

const char* DockingStateName(DockingState s) {
  switch (s) {
    case DockingState::kApproach: return "approach";
    case DockingState::kServoing: return "servoing";
    case DockingState::kDocking: return "docking";
    case DockingState::kDocked: return "docked";
    case DockingState::kSafe: return "safe";
    case DockingState::kBackOff: return "back_off";
    case DockingState::kSearch: return "search";
    case DockingState::kAborted: return "aborted";
  }
  return "unknown";
}

const char* DockingStateLetter(DockingState s) {
  switch (s) {
    case DockingState::kApproach: return "A";
    case DockingState::kServoing: return "B";
    case DockingState::kDocking: return "C";
    case DockingState::kDocked: return "D";
    case DockingState::kSafe: return "L";
    case DockingState::kBackOff: return "R";
    case DockingState::kSearch: return "S";
    case DockingState::kAborted: return "X";
  }
  return "?";
}

bool DockingOptions::IsValid(std::string* why) const {
  // Each field's range is the field table's (docking_fields.cc); here the relations.
  if (!params::CheckFields(DockingFields(), *this, why)) return false;
  if (!(docked_x_m < servo_x_m)) {
    if (why) *why = "need 0 < docked_x_m < servo_x_m";
    return false;
  }
  return true;
}

namespace {
DockingOptions Validated(const DockingOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) throw std::invalid_argument("docking options: " + why);
  return o;
}
}  // namespace

DockingStateMachine::DockingStateMachine(const DockingOptions& options,
                                         const control::PController& controller)
    : options_(Validated(options)), controller_(controller), x_d_m_(options.servo_x_m) {}

namespace {
/// The states that steer on the marker's pose (and need a fresh one every period).
bool UsesPose(DockingState s) {
  return s == DockingState::kServoing || s == DockingState::kDocking || s == DockingState::kDocked;
}
}  // namespace

void DockingStateMachine::Enter(DockingState s, double t, std::string cause) {
  transitions_.push_back({t, state_, s, std::move(cause)});
  const DockingState from = state_;
  if (!UsesPose(from) || !UsesPose(s)) sway_rate_.Reset();  // y_d is the same in all three
  state_ = s;
  state_entered_s_ = t;
  stable_count_ = 0;
  docked_count_ = 0;
  detect_count_ = 0;  // a re-approach needs detect_frames fresh detections again
  hold_periods_ = 0;
  if (s == DockingState::kServoing && from != DockingState::kDocking) {
    // A fresh start of the pose-using phase: the watchdog measures from here.
    progress_s_ = t;
    best_error_m_ = 1e9;
  }
  if (s == DockingState::kDocking) {
    ++docking_attempts_;
    progress_s_ = t;
  }
}

double DockingStateMachine::ExpectedBearing() const {
  const double rate = std::clamp(bearing_.rate(), -1.0, 1.0);
  return bearing_.last_value() + rate * options_.search_lookahead_s;
}

double DockingStateMachine::ExpectedMarkerYaw() const {
  const double rate = std::clamp(marker_yaw_.rate(), -1.0, 1.0);
  return marker_yaw_.last_value() + rate * options_.search_lookahead_s;
}

bool DockingStateMachine::LostWhileTurning() const {
  const double tb = bearing_.rate(), ty = marker_yaw_.rate(), r = options_.search_turning_rad_s;
  return r > 0.0 && bearing_.has_rate() && marker_yaw_.has_rate() && std::abs(tb) >= r && std::abs(ty) >= r &&
         (tb > 0.0) == (ty > 0.0);
}

DockingCommand DockingStateMachine::Neutral() const {
  DockingCommand cmd;
  cmd.voltages = AxisVoltages::Neutral();
  cmd.setpoint = {x_d_m_, options_.y_m, options_.z_m, options_.yaw_rad};
  cmd.thrusters = controller_.ToThrusters(cmd.voltages);
  cmd.state = state_;
  return cmd;
}

bool DockingStateMachine::FreshDetection(const Measurement& m) const {
  return m.valid && m.detected && m.age_s <= options_.max_pose_age_s &&
         m.H_T_M.matrix().allFinite() && std::isfinite(m.fitness);
}

bool DockingStateMachine::HoldPose(const Measurement& m) const {
  return m.valid && m.age_s <= options_.max_pose_age_s && m.H_T_M.matrix().allFinite() &&
         std::isfinite(m.fitness) && m.fitness >= options_.approach_hold_fitness &&
         std::isfinite(m.weakest_sphere_cover) && m.weakest_sphere_cover >= options_.approach_hold_min_cover;
}

void DockingStateMachine::RememberDetection(const Measurement& m, double t) {
  last_seen_s_ = t;
  bearing_.Update(t, std::atan2(m.H_T_M.translation().y(), m.H_T_M.translation().x()));
  marker_yaw_.Update(t, geometry::RollPitchYaw(m.H_T_M.rotation()).z());
  search_side_y_ = m.H_T_M.translation().y();
  if (first_detection_s_ < 0.0) first_detection_s_ = t;
}

void DockingStateMachine::AdvanceWithoutPose(const Measurement& m, bool fresh, double t) {
  switch (state_) {
    case DockingState::kApproach:
      detect_count_ = fresh && m.fitness >= options_.detect_fitness ? detect_count_ + 1 : 0;
      if (detect_count_ >= options_.detect_frames) {
        std::ostringstream os;
        os << "marker detected in " << options_.detect_frames << " consecutive frames (F = " << m.fitness << ")";
        if (options_.approach_hold) os << "; approach hold steered " << hold_periods_ << " periods";
        x_d_m_ = options_.servo_x_m;
        Enter(DockingState::kServoing, t, os.str());
      } else if (options_.approach_timeout_s > 0.0 && t - state_entered_s_ >= options_.approach_timeout_s) {
        std::ostringstream os;
        os << "no detection in " << options_.approach_timeout_s << " s of approach: aborted";
        Enter(DockingState::kAborted, t, os.str());
      }
      break;
    case DockingState::kSafe:
      if (fresh) {
        Enter(DockingState::kServoing, t, "marker detected again");
      } else if (t - state_entered_s_ >= options_.safe_hold_s) {
        SearchOrBackOff(t);
      }
      break;
    case DockingState::kSearch:
      if (fresh) {
        Enter(DockingState::kServoing, t, "marker found by the search");
      } else if (t - state_entered_s_ >= options_.search_s) {
        Enter(DockingState::kBackOff, t, "search found nothing, backing off");
      }
      break;
    case DockingState::kBackOff:
      if (t - state_entered_s_ >= options_.back_off_s) Enter(DockingState::kApproach, t, "back-off done, re-approaching");
      break;
    default:
      break;
  }
}

void DockingStateMachine::SearchOrBackOff(double t) {
  const bool turning = LostWhileTurning();
  if (!(options_.search_s > 0.0 && (turning || std::abs(ExpectedBearing()) >= options_.search_bearing_rad))) {
    Enter(DockingState::kBackOff, t, "safe hold elapsed, backing off");
    return;
  }
  const double yaw = ExpectedMarkerYaw(), bearing = ExpectedBearing();
  const bool can_sway = options_.search_sway_offset_v > 0.0;
  if (turning)
    search_mode_ = SearchMode::kYaw;  // undo the turn that lost it
  else if (can_sway && std::abs(yaw) < options_.search_turned_rad)
    search_mode_ = SearchMode::kSway;
  else if (!can_sway || std::abs(yaw - bearing) < options_.search_yaw_band_rad)
    search_mode_ = SearchMode::kYaw;
  else
    search_mode_ = SearchMode::kFaceAndSway;
  std::ostringstream os;
  os << "safe hold elapsed; marker last seen at bearing " << bearing_.last_value() * 180.0 / M_PI
     << " deg moving " << bearing_.rate() * 180.0 / M_PI << " deg/s";
  if (turning) {
    os << ", its yaw moving " << marker_yaw_.rate() * 180.0 / M_PI
       << " deg/s: lost while turning, yawing back towards " << bearing * 180.0 / M_PI << " deg";
  } else if (search_mode_ == SearchMode::kSway) {
    os << ", turned by " << yaw * 180.0 / M_PI << " deg: swaying towards it";
  } else if (search_mode_ == SearchMode::kYaw) {
    os << ": searching towards " << bearing * 180.0 / M_PI << " deg";
  } else {
    // Turning by the marker's yaw faces it and moves its bearing to bearing - yaw.
    search_turn_rad_ = yaw;
    search_sway_sign_ = bearing - yaw > 0.0 ? 1.0 : -1.0;
    os << ", turned by " << yaw * 180.0 / M_PI << " deg: turning by " << yaw * 180.0 / M_PI
       << " deg to face it (" << std::abs(yaw) / options_.search_yaw_rate_rad_s
       << " s) while swaying towards " << (search_sway_sign_ > 0.0 ? "+" : "-") << "y";
  }
  Enter(DockingState::kSearch, t, os.str());
}

void DockingStateMachine::AdvanceOnPose(const control::PoseError& e, double t, double dt) {
  const bool aligned = std::abs(e.y_m) <= options_.tolerance_m && std::abs(e.z_m) <= options_.tolerance_m;
  if (state_ == DockingState::kServoing) {
    const bool settled = aligned && std::abs(e.x_m) <= options_.start_x_tolerance_m;
    stable_count_ = settled ? stable_count_ + 1 : 0;
    if (options_.dock_enabled && stable_count_ >= options_.stable_periods) {
      Enter(DockingState::kDocking, t, "|e_y|, |e_z| <= tolerance (and |e_x| <= " +
                                           std::to_string(static_cast<int>(1000 * options_.start_x_tolerance_m)) +
                                           " mm) for " + std::to_string(options_.stable_periods) + " periods");
    } else {
      // retreat towards the servoing pose after a suspended docking
      x_d_m_ = std::min(options_.servo_x_m, x_d_m_ + options_.x_rate_mps * dt);
    }
  } else if (state_ == DockingState::kDocking) {
    if (!aligned) {
      std::ostringstream os;
      os << "tolerance left (e_y = " << 1000 * e.y_m << " mm, e_z = " << 1000 * e.z_m << " mm): docking suspended";
      Enter(DockingState::kServoing, t, os.str());
    } else {
      const double before = x_d_m_;
      x_d_m_ = std::max(options_.docked_x_m, x_d_m_ - options_.x_rate_mps * dt);
      if (x_d_m_ < before) progress_s_ = t;
      if (x_d_m_ <= options_.docked_x_m && std::abs(e.x_m) <= options_.docked_x_tolerance_m) {
        if (++docked_count_ >= options_.docked_periods) Enter(DockingState::kDocked, t, "x_d = docked pose reached and held");
      } else {
        docked_count_ = 0;
      }
    }
  }
}

std::string DockingStateMachine::AbortCause(double misalignment_m, double t) const {
  if (!options_.dock_enabled || state_ == DockingState::kDocked) return {};
  std::ostringstream os;
  if (t - progress_s_ > options_.no_progress_s) {
    os << "no progress towards docking for " << options_.no_progress_s << " s (alignment error "
       << 1000 * misalignment_m << " mm): aborted";
  } else if (docking_attempts_ > options_.max_docking_attempts) {
    os << "docking suspended " << docking_attempts_ - 1 << " times: aborted";
  }
  return os.str();
}

DockingCommand DockingStateMachine::SteerOnPose(const Measurement& m, double t, double dt) {
  control::Setpoint sp{x_d_m_, options_.y_m, options_.z_m, options_.yaw_rad};
  const control::PoseError e = control::ComputeError(sp, m.H_T_M);
  const double misalignment =
      std::max({std::abs(e.y_m), std::abs(e.z_m), std::abs(e.x_m) - options_.start_x_tolerance_m});
  if (misalignment < best_error_m_ - options_.progress_step_m) {
    best_error_m_ = misalignment;
    progress_s_ = t;
  }
  AdvanceOnPose(e, t, dt);
  const std::string abort = AbortCause(misalignment, t);
  if (!abort.empty()) {
    Enter(DockingState::kAborted, t, abort);
    DockingCommand stop = Neutral();
    stop.setpoint = sp;  // the setpoint of the period that aborted
    return stop;
  }
  DockingCommand cmd;
  sp.x_m = x_d_m_;
  cmd.setpoint = sp;
  cmd.error = control::ComputeError(sp, m.H_T_M);
  sway_rate_.Update(t, cmd.error.y_m);
  cmd.voltages = controller_.Compute(cmd.error, {sway_rate_.rate(), sway_rate_.has_rate()});
  cmd.pose_used = true;
  return cmd;
}

DockingCommand DockingStateMachine::ApproachCommand(const Measurement& m, bool fresh, double t) {
  DockingCommand cmd;
  cmd.voltages = AxisVoltages::Neutral();
  if (options_.approach_hold && HoldPose(m)) {
    // Sway from this period's pose, yaw only from a detection (the servoing laws, towards
    // y_d and yaw_d): below detect_fitness the pose's side is right but its orientation is
    // not (docs/control.md). Surge stays the approach's: x_d means nothing before detection.
    const control::Setpoint sp{x_d_m_, options_.y_m, options_.z_m, options_.yaw_rad};
    const control::PoseError e = control::ComputeError(sp, m.H_T_M);
    sway_rate_.Update(t, e.y_m);
    const AxisVoltages v = controller_.Compute(e, {sway_rate_.rate(), sway_rate_.has_rate()});
    cmd.voltages.sway_v = v.sway_v;
    const bool detection = fresh && m.fitness >= options_.detect_fitness;
    if (detection) cmd.voltages.yaw_v = v.yaw_v;
    cmd.setpoint = sp;
    cmd.error = e;
    cmd.pose_used = true;
    cmd.approach_hold = true;
    if (hold_periods_++ == 0) {
      std::ostringstream os;
      os << "approach hold: sway from the pose" << (detection ? " and yaw" : "") << " (F = " << m.fitness
         << ", e_y = " << 1000 * e.y_m << " mm)";
      notes_.push_back({t, os.str()});
    }
  }
  cmd.voltages.surge_v = options_.approach_surge_v;
  return cmd;
}

AxisVoltages DockingStateMachine::SearchVoltages(double t) const {
  // Towards the side where the marker was last seen, without a pose: by swaying when it
  // left the view facing the cameras (drift), else by turning. A marker at +y_H
  // (starboard) needs a positive yaw about z_H (down); the controller's yaw loop turns the
  // vehicle by -sign(e_yaw) (e_yaw = yaw_d - yaw of M in H, docs/control.md), so ask it
  // for the direction (of either axis) and scale to the search voltage.
  AxisVoltages v = AxisVoltages::Neutral();
  // Sway towards a marker at +y_H (sign > 0) or -y_H, as the servoing sway would move:
  // e_y = y_d - y of M in H, so a marker at -y_H asks for e_y > 0.
  auto sway_towards = [&](double sign) {
    control::PoseError side;
    side.y_m = sign > 0.0 ? -1.0 : 1.0;
    const double dir = controller_.Compute(side).sway_v - control::kNeutralVolts;
    if (dir != 0.0) v.sway_v = control::kNeutralVolts + std::copysign(options_.search_sway_offset_v, dir);
  };
  // Turn so that the marker's bearing (or yaw) in H decreases (sign > 0) or increases.
  auto turn_to_reduce = [&](double sign) {
    control::PoseError turn;
    turn.yaw_rad = sign > 0.0 ? -1.0 : 1.0;
    const double dir = controller_.Compute(turn).yaw_v - control::kNeutralVolts;
    if (dir != 0.0) v.yaw_v = control::kNeutralVolts + std::copysign(options_.search_yaw_offset_v, dir);
  };
  switch (search_mode_) {
    case SearchMode::kSway:
      sway_towards(search_side_y_ - options_.y_m);
      break;
    case SearchMode::kYaw:
      turn_to_reduce(ExpectedBearing());
      break;
    case SearchMode::kFaceAndSway:
      if (t - state_entered_s_ < std::abs(search_turn_rad_) / options_.search_yaw_rate_rad_s)
        turn_to_reduce(search_turn_rad_);
      sway_towards(search_sway_sign_);
      break;
  }
  return v;
}

DockingCommand DockingStateMachine::Update(const Measurement& m, double dt) {
  const double t = m.time_s;
  if (!started_) {
    // The clock need not start at 0 (a recording from a later frame, a live camera's steady
    // clock): the first approach starts with the first period.
    started_ = true;
    state_entered_s_ = t;
  }
  const bool fresh = FreshDetection(m);
  if (fresh) RememberDetection(m, t);
  if (state_ == DockingState::kAborted) return Neutral();

  // Marker lost while using it: the safety branch (beyond the paper).
  if (UsesPose(state_) && !fresh && t - last_seen_s_ > options_.lost_timeout_s) {
    std::ostringstream os;
    os << "marker not detected for " << options_.lost_timeout_s << " s";
    Enter(DockingState::kSafe, t, os.str());
  }
  AdvanceWithoutPose(m, fresh, t);
  if (state_ == DockingState::kAborted) return Neutral();  // the approach timed out

  DockingCommand cmd;
  if (UsesPose(state_) && fresh) {
    cmd = SteerOnPose(m, t, dt);
    if (state_ == DockingState::kAborted) return cmd;  // the watchdog's stop
  } else if (UsesPose(state_)) {
    // No fresh pose this period: coast with zero thrust rather than act on a stale one.
    cmd.setpoint = {x_d_m_, options_.y_m, options_.z_m, options_.yaw_rad};
    cmd.voltages = AxisVoltages::Neutral();
  } else if (state_ == DockingState::kApproach) {
    cmd = ApproachCommand(m, fresh, t);
  } else if (state_ == DockingState::kBackOff) {
    cmd.voltages = AxisVoltages::Neutral();
    cmd.voltages.surge_v = options_.back_off_surge_v;
  } else if (state_ == DockingState::kSearch) {
    cmd.voltages = SearchVoltages(t);
  } else {
    cmd.voltages = AxisVoltages::Neutral();  // safe
  }
  cmd.thrusters = controller_.ToThrusters(cmd.voltages);
  cmd.state = state_;
  return cmd;
}

}  // namespace stereodock::docking
