// Docking state machine (paper Fig. 9) with the marker-lost safety branch.
#include "stereodock/docking/docking_state_machine.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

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
  }
  return "?";
}

bool DockingOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  for (double v : {servo_x_m, docked_x_m, y_m, z_m, yaw_rad, tolerance_m, start_x_tolerance_m, x_rate_mps,
                   docked_x_tolerance_m, detect_fitness, approach_surge_v, lost_timeout_s,
                   safe_hold_s, back_off_s, back_off_surge_v, max_pose_age_s})
    if (!std::isfinite(v)) return fail("docking options must be finite");
  if (!(docked_x_m > 0.0 && docked_x_m < servo_x_m)) return fail("need 0 < docked_x_m < servo_x_m");
  if (!(tolerance_m > 0.0)) return fail("tolerance_m must be positive");
  if (!(start_x_tolerance_m > 0.0)) return fail("start_x_tolerance_m must be positive");
  if (stable_periods < 1 || docked_periods < 1 || detect_frames < 1) return fail("period and frame counts must be >= 1");
  if (!(x_rate_mps > 0.0)) return fail("x_rate_mps must be positive");
  if (!(lost_timeout_s > 0.0 && safe_hold_s >= 0.0 && back_off_s >= 0.0))
    return fail("lost_timeout_s must be positive, hold and back-off times >= 0");
  for (double v : {approach_surge_v, back_off_surge_v})
    if (v < control::kMinVolts || v > control::kMaxVolts) return fail("voltages must be in 0..5 V");
  if (!(max_pose_age_s > 0.0)) return fail("max_pose_age_s must be positive");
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

void DockingStateMachine::Enter(DockingState s, double t, std::string cause) {
  transitions_.push_back({t, state_, s, std::move(cause)});
  state_ = s;
  state_entered_s_ = t;
  stable_count_ = 0;
  docked_count_ = 0;
}

bool DockingStateMachine::FreshDetection(const Measurement& m) const {
  return m.valid && m.detected && m.age_s <= options_.max_pose_age_s &&
         m.H_T_M.matrix().allFinite() && std::isfinite(m.fitness);
}

DockingCommand DockingStateMachine::Update(const Measurement& m, double dt) {
  const double t = m.time_s;
  const bool fresh = FreshDetection(m);
  if (fresh) {
    last_seen_s_ = t;
    if (first_detection_s_ < 0.0) first_detection_s_ = t;
  }
  DockingCommand cmd;

  // Marker lost while using it: the safety branch (beyond the paper).
  const bool uses_pose = state_ == DockingState::kServoing || state_ == DockingState::kDocking ||
                         state_ == DockingState::kDocked;
  if (uses_pose && !fresh && t - last_seen_s_ > options_.lost_timeout_s) {
    std::ostringstream os;
    os << "marker not detected for " << options_.lost_timeout_s << " s";
    Enter(DockingState::kSafe, t, os.str());
  }

  switch (state_) {
    case DockingState::kApproach:
      detect_count_ = fresh && m.fitness >= options_.detect_fitness ? detect_count_ + 1 : 0;
      if (detect_count_ >= options_.detect_frames) {
        std::ostringstream os;
        os << "marker detected in " << options_.detect_frames << " consecutive frames (F = " << m.fitness << ")";
        x_d_m_ = options_.servo_x_m;
        Enter(DockingState::kServoing, t, os.str());
      }
      break;
    case DockingState::kSafe:
      if (fresh) {
        Enter(DockingState::kServoing, t, "marker detected again");
      } else if (t - state_entered_s_ >= options_.safe_hold_s) {
        Enter(DockingState::kBackOff, t, "safe hold elapsed, backing off");
      }
      break;
    case DockingState::kBackOff:
      if (t - state_entered_s_ >= options_.back_off_s) Enter(DockingState::kApproach, t, "back-off done, re-approaching");
      break;
    default:
      break;
  }

  // Setpoint and the tolerance logic of the pose-using states.
  if (state_ == DockingState::kServoing || state_ == DockingState::kDocking ||
      state_ == DockingState::kDocked) {
    if (fresh) {
      control::Setpoint sp{x_d_m_, options_.y_m, options_.z_m, options_.yaw_rad};
      const control::PoseError e = control::ComputeError(sp, m.H_T_M);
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
          os << "tolerance left (e_y = " << 1000 * e.y_m << " mm, e_z = " << 1000 * e.z_m
             << " mm): docking suspended";
          Enter(DockingState::kServoing, t, os.str());
        } else {
          x_d_m_ = std::max(options_.docked_x_m, x_d_m_ - options_.x_rate_mps * dt);
          if (x_d_m_ <= options_.docked_x_m && std::abs(e.x_m) <= options_.docked_x_tolerance_m) {
            if (++docked_count_ >= options_.docked_periods) Enter(DockingState::kDocked, t, "x_d = docked pose reached and held");
          } else {
            docked_count_ = 0;
          }
        }
      }
      sp.x_m = x_d_m_;
      cmd.setpoint = sp;
      cmd.error = control::ComputeError(sp, m.H_T_M);
      cmd.voltages = controller_.Compute(cmd.error);
      cmd.pose_used = true;
    } else {
      // No fresh pose this period: coast with zero thrust rather than act on a stale one.
      cmd.setpoint = {x_d_m_, options_.y_m, options_.z_m, options_.yaw_rad};
      cmd.voltages = AxisVoltages::Neutral();
    }
  } else if (state_ == DockingState::kApproach) {
    cmd.voltages = AxisVoltages::Neutral();
    cmd.voltages.surge_v = options_.approach_surge_v;
  } else if (state_ == DockingState::kBackOff) {
    cmd.voltages = AxisVoltages::Neutral();
    cmd.voltages.surge_v = options_.back_off_surge_v;
  } else {
    cmd.voltages = AxisVoltages::Neutral();  // safe
  }
  cmd.thrusters = controller_.ToThrusters(cmd.voltages);
  cmd.state = state_;
  return cmd;
}

}  // namespace stereodock::docking
