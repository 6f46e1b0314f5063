// Physical disturbances of the simulator (docs/vehicle.md, paper §6.4): the hand pushes of the
// paper's stability experiments, reproduced as a stiff spring-damper that drags the vehicle
// along a smooth displacement profile whatever its thrusters do, and the water current
// (steady, sinusoidal or a seeded first-order Gauss-Markov random walk), in W.
#pragma once

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "stereodock/sim/vehicle_model.h"

namespace stereodock::sim {

/// Direction of a push: a translation along x, y or z, or a turn about the vertical z_W.
enum class PushAxis { kX, kY, kZ, kYaw };
/// Axes a translational push is measured in: W, or V frozen at the push's start.
enum class PushFrame { kWorld, kVehicle };

/// One push (paper §6.4: "pushed the robot to move 150 to 200 mm between 1.5 and 2.0 s in
/// the x, y, and z directions and to rotate 15 deg per 1 s around the z-axis").
///
/// From `start_s` the push drives a target along the minimum-jerk profile
/// s(τ) = 10τ³ − 15τ⁴ + 6τ⁵, τ = (t − start)/duration ∈ [0, 1] (the smooth profile of a human
/// hand movement, Flash & Hogan 1985), target = start pose + s(τ)·displacement, and pulls
/// the CG towards it with F = k·(target − x) + c·(target' − x') along the push direction only
/// (the other axes stay free for the controller). At t = start + duration it lets go.
struct PushParams {
  double start_s = 20.0;       ///< s, simulation time the push begins
  double duration_s = 1.75;    ///< s (paper: 1.5–2.0 s for x, y, z; 1 s for yaw)
  PushAxis axis = PushAxis::kX;
  PushFrame frame = PushFrame::kWorld;  ///< translational pushes only
  double displacement_m = 0.175;        ///< signed, along the axis (paper: 150–200 mm)
  double yaw_rad = 0.2617993877991494;  ///< signed, kYaw only (paper: 15° in 1 s)
  /// Spring and damper of the hand, chosen so that 9.8 N of opposing thrust (all the surge
  /// thrust) costs only 2.5 mm and the push is near critically damped (ζ ≈ 0.9–1.05 over
  /// the surge, sway and heave masses incl. added mass).
  double stiffness_n_per_m = 4000.0;
  double damping_n_s_per_m = 600.0;
  /// Rotational spring and damper for kYaw: 0.98 N·m of opposing yaw torque costs 0.56°.
  double yaw_stiffness_n_m_per_rad = 100.0;
  double yaw_damping_n_m_s_per_rad = 12.0;

  /// A translational push of `displacement_m` along `axis` of `frame` over `duration_s`.
  static PushParams Linear(PushAxis axis, PushFrame frame, double start_s,
                           double displacement_m = 0.175, double duration_s = 1.75);
  /// A yaw push of `yaw_rad` (default 15°) over `duration_s` (default 1 s).
  static PushParams Yaw(double start_s, double yaw_rad = 0.2617993877991494,
                        double duration_s = 1.0);

  double end_s() const { return start_s + duration_s; }
  bool IsValid(std::string* why) const;
};

/// Minimum-jerk profile s(τ) and its derivative ds/dτ; τ clamped to [0, 1].
double MinimumJerk(double tau);
double MinimumJerkRate(double tau);

/// One push and its latched start pose.
class Push {
 public:
  /// Throws std::invalid_argument if `params` is not valid.
  explicit Push(const PushParams& params);

  /// The push's force and moment on the vehicle (N, N·m, in V about the CG) at time `t_s`
  /// with the vehicle in state `x`; zero outside [start, end). The first call inside the
  /// window latches the start pose (position, heading, and for PushFrame::kVehicle the push
  /// direction), so the push must be evaluated every step (e.g. inside a WrenchFunction).
  Vec6 Wrench_V(double t_s, const VehicleState& x);

  bool Active(double t_s) const { return t_s >= params_.start_s && t_s < params_.end_s(); }
  bool latched() const { return latched_; }
  /// The push direction in W (unit), valid once latched.
  const Vec3& direction_W() const { return direction_W_; }
  /// Target displacement (m, or rad for kYaw) from the start pose at time `t_s`.
  double TargetDisplacement(double t_s) const;
  /// Forgets the latched pose (the push can run again).
  void Reset() { latched_ = false; }

  const PushParams& params() const { return params_; }

 private:
  PushParams params_;
  bool latched_ = false;
  Vec3 start_p_W_ = Vec3::Zero();
  double start_yaw_rad_ = 0.0;
  Vec3 direction_W_ = Vec3::UnitX();
};

/// How the water current varies about its mean.
enum class CurrentVariation {
  kSteady,      ///< v_c = mean
  kSinusoid,    ///< v_c = mean + amplitude · sin(2π t / period + phase), per axis
  kRandomWalk,  ///< mean + first-order Gauss-Markov (Ornstein-Uhlenbeck) process per axis
};

/// Water current in W (Fossen 2011 §8.3 models current speed as a first-order Gauss-Markov
/// process). A tank has none by default.
struct CurrentParams {
  Vec3 mean_W_m_per_s = Vec3::Zero();       ///< m/s, in W
  CurrentVariation variation = CurrentVariation::kSteady;
  /// m/s per axis of W: sinusoid amplitude, or the random walk's stationary std-dev.
  Vec3 amplitude_W_m_per_s = Vec3::Zero();
  double period_s = 60.0;                   ///< s, kSinusoid
  double phase_rad = 0.0;                   ///< rad, kSinusoid
  double correlation_time_s = 30.0;         ///< s, kRandomWalk (exp(−Δt/T) autocorrelation)
  /// s, the random walk is drawn at this interval and linearly interpolated, so its value at
  /// a time does not depend on how often or in which order it is queried.
  double sample_interval_s = 0.1;
  std::uint64_t seed = 1;                   ///< kRandomWalk generator seed

  bool IsValid(std::string* why) const;
};

/// The current as a function of time.
class WaterCurrent {
 public:
  /// Throws std::invalid_argument if `params` is not valid.
  explicit WaterCurrent(const CurrentParams& params = CurrentParams());

  /// Current velocity in W, m/s, at `t_s` (times before 0 give the value at 0). Not const:
  /// the random walk extends its sample sequence on demand (deterministic per seed).
  Vec3 Velocity_W(double t_s);

  const CurrentParams& params() const { return params_; }

 private:
  CurrentParams params_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::vector<Vec3> samples_;  ///< deviation from the mean at k · sample_interval_s
};

/// All physical disturbances of a run.
struct DisturbanceParams {
  std::vector<PushParams> pushes;
  CurrentParams current;
  bool IsValid(std::string* why) const;
};

class Disturbances {
 public:
  /// Throws std::invalid_argument if `params` is not valid.
  explicit Disturbances(const DisturbanceParams& params = DisturbanceParams());

  /// Sum of the pushes' wrenches (N, N·m, in V about the CG) at `t_s` for state `x`.
  Vec6 PushWrench_V(double t_s, const VehicleState& x);
  /// Water current in W, m/s.
  Vec3 Current_W(double t_s) { return current_.Velocity_W(t_s); }
  /// True while any push acts (telemetry `push_active`).
  bool PushActive(double t_s) const;

  std::vector<Push>& pushes() { return pushes_; }
  const std::vector<Push>& pushes() const { return pushes_; }
  WaterCurrent& current() { return current_; }

 private:
  std::vector<Push> pushes_;
  WaterCurrent current_;
};

}  // namespace stereodock::sim
