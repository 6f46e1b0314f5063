// Proportional visual-servo controller with the paper's voltage interface (paper §5.5,
// docs/control.md): 0..5 V per axis, 2.5 V = zero thrust, on/off sway with a ±5 mm band, yaw by
// the two horizontal thrusters turning in opposite directions, and compensation of the
// thrusters' dead band around 2.5 V (paper Fig. 15).
//
// Sign convention (chosen so that every loop reduces its error; the paper's labels are
// inconsistent, docs/control.md): errors e = desired - estimated pose of M in H. A
// voltage BELOW 2.5 V pushes the vehicle along +x_H (surge), +z_H (heave, down) and turns
// it about +z_H (yaw); for sway 5 V pushes along +y_H (starboard). With positive gains:
//   marker too far     (e_x < 0) -> v1 < 2.5 -> forward  -> x falls;
//   marker too low     (e_z < 0) -> v4 < 2.5 -> down     -> z rises to z_d;
//   marker to starboard(e_y < 0) -> v2 = 5 V -> starboard -> y falls;
//   marker turned +yaw (e_yaw<0) -> v3 < 2.5 -> turn +yaw -> relative yaw falls.
#pragma once

#include <string>

#include "stereodock/geometry/pose.h"

namespace stereodock::control {

inline constexpr double kNeutralVolts = 2.5;
inline constexpr double kMinVolts = 0.0;
inline constexpr double kMaxVolts = 5.0;

/// The paper's four command voltages v1..v4, V.
struct AxisVoltages {
  double surge_v = kNeutralVolts;  ///< v1, both horizontal thrusters
  double sway_v = kNeutralVolts;   ///< v2, lateral thruster (on/off)
  double yaw_v = kNeutralVolts;    ///< v3, horizontal thrusters in opposite directions
  double heave_v = kNeutralVolts;  ///< v4, vertical thruster

  static AxisVoltages Neutral() { return {}; }
  bool IsNeutral() const;
};

/// Voltages of the four physical thrusters, V.
struct ThrusterVoltages {
  double horizontal_left_v = kNeutralVolts;   ///< port horizontal thruster
  double horizontal_right_v = kNeutralVolts;  ///< starboard horizontal thruster
  double vertical_v = kNeutralVolts;
  double lateral_v = kNeutralVolts;
};

/// Mixes surge and yaw onto the two horizontal thrusters, without dead-band compensation:
/// left = 2.5 + (v1 - 2.5) + (v3 - 2.5), right = 2.5 + (v1 - 2.5) - (v3 - 2.5), clamped to
/// 0..5 V. (A port thruster pushing forward turns the vehicle about +z_H.)
ThrusterVoltages Mix(const AxisVoltages& v);

/// Desired pose of the marker in H (the controlled set: x, y, z, yaw).
struct Setpoint {
  double x_m = 0.600;
  double y_m = 0.0;
  double z_m = -0.067;
  double yaw_rad = 0.0;
};

/// e = desired - estimated, in H; yaw error wrapped to (-π, π].
struct PoseError {
  double x_m = 0.0, y_m = 0.0, z_m = 0.0, yaw_rad = 0.0;
};
PoseError ComputeError(const Setpoint& desired, const geometry::Isometry3& H_T_M);

/// Rates of the errors the control laws may use (only sway's, for its damping term).
struct PoseErrorRate {
  double y_mps = 0.0;   ///< d e_y / dt, m/s
  bool valid = false;   ///< false: no rate known (first frames after a start or a gap)
};

/// The sway law. kOnOff is the paper's eq. (2). kPd (beyond the paper, docs/control.md
/// "Sway with damping") is proportional-derivative on e_y, limited to ±sway_max_offset_v:
/// the on/off law limit-cycles at about ±20 mm against the docking tolerance of ±20 mm.
enum class SwayLaw { kOnOff, kPd };

/// Defaults are tuned for the simulated vehicle (docs/control.md); the paper gives no gains.
struct ControllerOptions {
  double kp_surge_v_per_m = 4.0;    ///< kp1
  double kp_yaw_v_per_rad = 1.5;    ///< kp2
  double kp_heave_v_per_m = 8.0;    ///< kp3
  double sway_band_m = 0.005;       ///< on/off band of the sway loop (paper eq. 2)
  /// Sway command is 2.5 ± this when on. The paper's eq. (2) uses 0 V / 5 V (offset 2.5 V,
  /// the thruster's full 4.9 N); in simulation that full on/off thrust, with one frame of
  /// latency and the thruster lag, limit-cycles at ±35–50 mm, beyond the ±20 mm docking
  /// tolerance, so the default on-level is 0.8 V past neutral (≈ 1.3 N), docs/control.md.
  double sway_on_offset_v = 0.8;
  /// Dead band of the thrusters around 2.5 V as the controller knows it (half-width, V);
  /// each physical thruster's command is moved past it (paper Fig. 15). 0 disables it.
  double dead_band_v = 0.3;
  SwayLaw sway_law = SwayLaw::kOnOff;
  /// kPd only: sway command 2.5 + clamp(-(kp e_y + kd d e_y/dt), ±sway_max_offset_v), V
  /// (the sway voltage's polarity is the opposite of the other axes', header comment).
  /// Inside ±sway_band_m with |d e_y/dt| below sway_band_m per second, the command is 2.5 V
  /// (no dithering through the compensated dead band at rest).
  double kp_sway_v_per_m = 30.0;
  double kd_sway_v_s_per_m = 25.0;
  double sway_max_offset_v = 1.2;

  bool IsValid(std::string* why) const;
};

/// The P controller. Stateless: the same error (and rate) always gives the same voltages.
class PController {
 public:
  explicit PController(const ControllerOptions& options);

  /// The paper's voltages v1..v4 (eqs. 1-4), clamped to 0..5 V: the linear laws, before
  /// the dead-band compensation.
  AxisVoltages Compute(const PoseError& e) const { return Compute(e, PoseErrorRate{}); }
  /// The same with the errors' rates; the kPd sway law uses `rate.y_mps` when
  /// `rate.valid` (else its P term alone).
  AxisVoltages Compute(const PoseError& e, const PoseErrorRate& rate) const;

  /// The four thruster voltages for `v`: surge and yaw mixed onto the horizontal pair in the
  /// linear domain, then each thruster's command moved past its dead band. Compensating
  /// after the mix matters: a small yaw command on a pair with no surge would otherwise
  /// sit inside both thrusters' dead bands.
  ThrusterVoltages ToThrusters(const AxisVoltages& v) const;

  /// Voltage for a linear command u (V away from neutral, before compensation): moves a
  /// non-zero command past the dead band, keeps saturation at 0 and 5 V.
  double Compensate(double u_v) const;

  const ControllerOptions& options() const { return options_; }

 private:
  ControllerOptions options_;
};

}  // namespace stereodock::control
