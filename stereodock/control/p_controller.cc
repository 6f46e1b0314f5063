// P controller, dead-band compensation and thruster mixing.
#include "stereodock/control/p_controller.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "stereodock/control/controller_fields.h"

namespace stereodock::control {

bool AxisVoltages::IsNeutral() const {
  return surge_v == kNeutralVolts && sway_v == kNeutralVolts && yaw_v == kNeutralVolts &&
         heave_v == kNeutralVolts;
}

namespace {
double Clamp(double v) { return std::clamp(v, kMinVolts, kMaxVolts); }
}  // namespace

ThrusterVoltages Mix(const AxisVoltages& v) {
  const double surge = v.surge_v - kNeutralVolts, yaw = v.yaw_v - kNeutralVolts;
  ThrusterVoltages t;
  t.horizontal_left_v = Clamp(kNeutralVolts + surge + yaw);
  t.horizontal_right_v = Clamp(kNeutralVolts + surge - yaw);
  t.vertical_v = Clamp(v.heave_v);
  t.lateral_v = Clamp(v.sway_v);
  return t;
}

PoseError ComputeError(const Setpoint& d, const geometry::Isometry3& H_T_M) {
  PoseError e;
  const geometry::Vec3 p = H_T_M.translation();
  e.x_m = d.x_m - p.x();
  e.y_m = d.y_m - p.y();
  e.z_m = d.z_m - p.z();
  const double yaw = geometry::RollPitchYaw(H_T_M.rotation()).z();
  e.yaw_rad = std::remainder(d.yaw_rad - yaw, 2.0 * M_PI);
  return e;
}

bool ControllerOptions::IsValid(std::string* why) const {
  // Every range is the field table's (controller_fields.cc).
  return params::CheckFields(ControllerFields(), *this, why);
}

PController::PController(const ControllerOptions& options) : options_(options) {
  std::string why;
  if (!options_.IsValid(&why)) throw std::invalid_argument("controller options: " + why);
}

double PController::Compensate(double u) const {
  if (!std::isfinite(u) || u == 0.0) return kNeutralVolts;
  const double db = options_.dead_band_v;
  const double span = kMaxVolts - kNeutralVolts;
  const double mag = std::min(span, db + std::abs(u) * (span - db) / span);
  return Clamp(kNeutralVolts + std::copysign(mag, u));
}

ThrusterVoltages PController::ToThrusters(const AxisVoltages& v) const {
  auto u = [](double volts) { return std::isfinite(volts) ? volts - kNeutralVolts : 0.0; };
  const double surge = u(v.surge_v), yaw = u(v.yaw_v);
  ThrusterVoltages t;
  t.horizontal_left_v = Compensate(surge + yaw);
  t.horizontal_right_v = Compensate(surge - yaw);
  t.vertical_v = Compensate(u(v.heave_v));
  t.lateral_v = Compensate(u(v.sway_v));
  return t;
}

AxisVoltages PController::Compute(const PoseError& e, const PoseErrorRate& rate) const {
  AxisVoltages v;
  // paper eq. (1), (3), (4): v = kp * e + 2.5, clamped to the 0..5 V interface. NaN -> 2.5.
  auto law = [](double kp, double err) {
    const double x = kp * err;
    return std::isfinite(x) ? Clamp(kNeutralVolts + x) : kNeutralVolts;
  };
  v.surge_v = law(options_.kp_surge_v_per_m, e.x_m);
  v.yaw_v = law(options_.kp_yaw_v_per_rad, e.yaw_rad);
  v.heave_v = law(options_.kp_heave_v_per_m, e.z_m);
  if (options_.sway_law == SwayLaw::kPd) {
    // e_y < 0 (marker to starboard) needs v2 > 2.5 (push to starboard): the minus sign.
    const double de = rate.valid && std::isfinite(rate.y_mps) ? rate.y_mps : 0.0;
    const bool at_rest = std::abs(e.y_m) <= options_.sway_band_m && std::abs(de) <= options_.sway_band_m;
    const double u = -(options_.kp_sway_v_per_m * e.y_m + options_.kd_sway_v_s_per_m * de);
    if (!at_rest && std::isfinite(u))
      v.sway_v = kNeutralVolts + std::clamp(u, -options_.sway_max_offset_v, options_.sway_max_offset_v);
    return v;
  }
  // paper eq. (2): on/off with a ±5 mm band.
  if (e.y_m < -options_.sway_band_m) {
    v.sway_v = kNeutralVolts + options_.sway_on_offset_v;
  } else if (e.y_m > options_.sway_band_m) {
    v.sway_v = kNeutralVolts - options_.sway_on_offset_v;
  }
  return v;
}

}  // namespace stereodock::control
