// The ROV's thrusters (docs/vehicle.md "Thrusters", paper Table 1 and Fig. 15): command voltage 0..5 V in, thrust
// out, with a dead band around 2.5 V, linear range, saturation and a first-order lag; and the
// four-thruster layout that turns control::ThrusterVoltages into a generalised force τ in V.
//
// Sign convention (control/p_controller.h): a voltage BELOW 2.5 V pushes along +x_H for the
// horizontal thrusters and along +z_H (down) for the vertical one; the lateral thruster pushes
// along +y_H at 5 V. The port (left) thruster pushing forward turns the vehicle about +z.
#pragma once

#include <array>
#include <string>

#include <Eigen/Core>

#include "stereodock/control/p_controller.h"
#include "stereodock/sim/vehicle_model.h"

namespace stereodock::sim {

/// Which side of 2.5 V makes a thruster push along its +axis.
enum class VoltageSense {
  kPositiveBelowNeutral,  ///< v < 2.5 V → +axis (horizontal and vertical thrusters)
  kPositiveAboveNeutral,  ///< v > 2.5 V → +axis (lateral thruster: 5 V → +y_H)
};

/// One thruster's voltage-to-thrust characteristic. The static map (paper Fig. 15a):
///   c = ±(v − 2.5) (sign from `sense`),
///   thrust = 0 for |c| ≤ dead_band_v, else sign(c) · F · min(1, (|c| − db)/(sat − db)),
/// with F = max_thrust_n along +axis and reverse_ratio · max_thrust_n along −axis;
/// then a first-order lag τ_T ṫ = t_static − t.
struct ThrusterParams {
  double max_thrust_n = 4.9;      ///< N, along +axis at full command (paper Table 1)
  /// Reverse (−axis) maximum as a fraction of max_thrust_n, (0, 1]. 1 = symmetric.
  double reverse_ratio = 1.0;
  double dead_band_v = 0.3;       ///< V, half-width of the zero-thrust band (paper Fig. 15a)
  /// V, |v − 2.5| at which thrust saturates. 2.2 V leaves the 0.3 V "fringe areas" near 0 and
  /// 5 V that the paper (§6.1) says are saturated and not compensated.
  double saturation_v = 2.2;
  /// s, first-order lag of thrust (small DC thruster spin-up, docs/vehicle.md). 0 = no lag.
  double time_constant_s = 0.15;
  VoltageSense sense = VoltageSense::kPositiveBelowNeutral;

  bool IsValid(std::string* why) const;
};

/// One thruster: the static map and the lag state.
class Thruster {
 public:
  /// Throws std::invalid_argument if `params` is not valid.
  explicit Thruster(const ThrusterParams& params);

  /// A command voltage made safe: NaN → 2.5 V (neutral), ±inf and out-of-range values
  /// clamped to 0..5 V.
  static double SanitizeVoltage(double volts);

  /// Static (steady-state) thrust, N along +axis, for command `volts` (sanitised).
  double SteadyThrust(double volts) const;

  /// Moves the thrust towards SteadyThrust(volts) over `dt_s` ≥ 0 s. Exact for a command held
  /// constant over dt: t ← t_s + (t − t_s)·exp(−dt/τ_T). A failed thruster stays at 0.
  void Update(double volts, double dt_s);

  double thrust_n() const { return thrust_n_; }  ///< current thrust, N along +axis
  /// Sets the lag state (N, clamped to the thruster's range); 0 by default.
  void Reset(double thrust_n = 0.0);

  /// A failed ("stuck") thruster produces no thrust until cleared.
  void set_failed(bool failed);
  bool failed() const { return failed_; }

  const ThrusterParams& params() const { return params_; }

 private:
  ThrusterParams params_;
  double thrust_n_ = 0.0;
  bool failed_ = false;
};

/// The four thrusters, in the order of control::ThrusterVoltages and telemetry.
enum class ThrusterId : int { kHorizontalLeft = 0, kHorizontalRight = 1, kVertical = 2, kLateral = 3 };
inline constexpr int kThrusterCount = 4;
const char* ThrusterName(ThrusterId id);  ///< "horizontal_left", …

/// Where a thruster sits and which way it pushes.
struct ThrusterMount {
  ThrusterParams params;
  Vec3 position_V = Vec3::Zero();  ///< point of action relative to the CG, in V, m
  Vec3 axis_V = Vec3::UnitX();     ///< unit direction of positive thrust, in V
};

/// Thrust of each thruster, N along its +axis, indexed by ThrusterId.
using ThrustVector = std::array<double, kThrusterCount>;

/// The thruster layout of the vehicle (docs/vehicle.md has the sketch). Default, in V:
///   horizontal left  (−0.12, −0.10, 0) axis +x, v < 2.5 V → +x
///   horizontal right (−0.12, +0.10, 0) axis +x, v < 2.5 V → +x
///   vertical         ( 0,     0, −0.10) axis +z, v < 2.5 V → +z (down)
///   lateral          ( 0,     0,  0  ) axis +y, v > 2.5 V → +y
/// All 4.9 N (paper Table 1, §5.2). The horizontal pair and the lateral thruster sit at the
/// CG's height, the vertical one on the CG's vertical, so no thruster pitches or rolls the
/// vehicle (the paper's controller treats the axes as independent); moving them is allowed.
struct ThrusterLayout {
  std::array<ThrusterMount, kThrusterCount> mounts;

  static ThrusterLayout Default();
  /// The 6×4 allocation matrix B (τ = B·t): column i is (axis_i, position_i × axis_i).
  Eigen::Matrix<double, 6, kThrusterCount> Allocation() const;
  bool IsValid(std::string* why) const;
};

/// The vehicle's thrusters with their lag states.
class ThrusterSet {
 public:
  /// Throws std::invalid_argument if `layout` is not valid.
  explicit ThrusterSet(const ThrusterLayout& layout = ThrusterLayout::Default());

  /// Advances every thruster's lag by `dt_s` with the physical voltages `v` (V; NaN is
  /// neutral, out of range is clamped).
  void Update(const control::ThrusterVoltages& v, double dt_s);

  /// τ (N, N·m, in V about the CG) of the current thrusts.
  Vec6 Wrench_V() const { return WrenchFor(thrusts_n()); }
  /// τ of given thrusts.
  Vec6 WrenchFor(const ThrustVector& thrusts_n) const;
  /// Steady-state (no lag) thrusts and τ for voltages `v`; failed thrusters give 0.
  ThrustVector SteadyThrusts(const control::ThrusterVoltages& v) const;
  Vec6 SteadyWrench_V(const control::ThrusterVoltages& v) const {
    return WrenchFor(SteadyThrusts(v));
  }

  ThrustVector thrusts_n() const;  ///< per-thruster thrust for telemetry, N
  Thruster& thruster(ThrusterId id) { return thrusters_[static_cast<int>(id)]; }
  const Thruster& thruster(ThrusterId id) const { return thrusters_[static_cast<int>(id)]; }
  void set_failed(ThrusterId id, bool failed) { thruster(id).set_failed(failed); }
  /// All thrusts back to 0 (failures kept).
  void Reset();

  const ThrusterLayout& layout() const { return layout_; }

 private:
  ThrusterLayout layout_;
  Eigen::Matrix<double, 6, kThrusterCount> allocation_;
  std::array<Thruster, kThrusterCount> thrusters_;
};

}  // namespace stereodock::sim
