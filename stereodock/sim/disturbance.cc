// Push springs along minimum-jerk profiles and the water current models (docs/vehicle.md).
#include "stereodock/sim/disturbance.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "stereodock/common/check.h"

namespace stereodock::sim {

namespace {
bool Finite(double x) { return std::isfinite(x); }
bool Positive(double x) { return std::isfinite(x) && x > 0.0; }
}  // namespace

PushParams PushParams::Linear(PushAxis axis, PushFrame frame, double start_s,
                              double displacement_m, double duration_s) {
  PushParams p;
  p.axis = axis;
  p.frame = frame;
  p.start_s = start_s;
  p.displacement_m = displacement_m;
  p.duration_s = duration_s;
  return p;
}

PushParams PushParams::Yaw(double start_s, double yaw_rad, double duration_s) {
  PushParams p;
  p.axis = PushAxis::kYaw;
  p.start_s = start_s;
  p.yaw_rad = yaw_rad;
  p.duration_s = duration_s;
  return p;
}

bool PushParams::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!Finite(start_s)) return fail("push start_s must be finite");
  if (!Positive(duration_s)) return fail("push duration_s must be > 0");
  if (axis == PushAxis::kYaw) {
    if (!Finite(yaw_rad) || yaw_rad == 0.0) return fail("yaw push yaw_rad must be finite, non-zero");
    if (!(std::abs(yaw_rad) < M_PI)) return fail("yaw push |yaw_rad| must be < pi");
    if (!Positive(yaw_stiffness_n_m_per_rad)) return fail("yaw_stiffness_n_m_per_rad must be > 0");
    if (!Finite(yaw_damping_n_m_s_per_rad) || yaw_damping_n_m_s_per_rad < 0.0)
      return fail("yaw_damping_n_m_s_per_rad must be >= 0");
  } else {
    if (!Finite(displacement_m) || displacement_m == 0.0)
      return fail("push displacement_m must be finite, non-zero");
    if (!Positive(stiffness_n_per_m)) return fail("push stiffness_n_per_m must be > 0");
    if (!Finite(damping_n_s_per_m) || damping_n_s_per_m < 0.0)
      return fail("push damping_n_s_per_m must be >= 0");
  }
  return true;
}

double MinimumJerk(double tau) {
  const double t = std::clamp(tau, 0.0, 1.0);
  return t * t * t * (10.0 + t * (-15.0 + 6.0 * t));
}

double MinimumJerkRate(double tau) {
  if (tau <= 0.0 || tau >= 1.0) return 0.0;
  return 30.0 * tau * tau * (1.0 - tau) * (1.0 - tau);
}

Push::Push(const PushParams& params) : params_(params) {
  std::string why;
  if (!params_.IsValid(&why)) throw std::invalid_argument("push: " + why);
}

double Push::TargetDisplacement(double t_s) const {
  const double amount = params_.axis == PushAxis::kYaw ? params_.yaw_rad : params_.displacement_m;
  return amount * MinimumJerk((t_s - params_.start_s) / params_.duration_s);
}

Vec6 Push::Wrench_V(double t_s, const VehicleState& x) {
  Vec6 w = Vec6::Zero();
  if (!Active(t_s)) return w;
  const Mat3 R = x.R_W_V();
  if (!latched_) {
    latched_ = true;
    start_p_W_ = x.p_W;
    start_yaw_rad_ = x.RollPitchYaw().z();
    Vec3 axis = Vec3::UnitZ();
    if (params_.axis == PushAxis::kX) axis = Vec3::UnitX();
    if (params_.axis == PushAxis::kY) axis = Vec3::UnitY();
    direction_W_ = params_.frame == PushFrame::kVehicle && params_.axis != PushAxis::kYaw
                       ? Vec3(R * axis)
                       : axis;
  }
  const double tau = (t_s - params_.start_s) / params_.duration_s;
  const double rate = MinimumJerkRate(tau) / params_.duration_s;  // ds/dt, 1/s
  if (params_.axis == PushAxis::kYaw) {
    // About the vertical z_W: heading error wrapped to (−π, π], rate from ω in W.
    const double yaw = std::remainder(x.RollPitchYaw().z() - start_yaw_rad_, 2.0 * M_PI);
    const double yaw_rate = (R * Vec3(x.nu_V.tail<3>())).z();
    const double n = params_.yaw_stiffness_n_m_per_rad * (TargetDisplacement(t_s) - yaw) +
                     params_.yaw_damping_n_m_s_per_rad * (params_.yaw_rad * rate - yaw_rate);
    w.tail<3>() = R.transpose() * Vec3(0.0, 0.0, n);
    return w;
  }
  // Along the push direction only, applied at the CG (a hand on the hull near the CG; no
  // moment, so the push does not by itself tilt or turn the vehicle).
  const double along = direction_W_.dot(x.p_W - start_p_W_);
  const double along_rate = direction_W_.dot(x.v_W());
  const double f = params_.stiffness_n_per_m * (TargetDisplacement(t_s) - along) +
                   params_.damping_n_s_per_m * (params_.displacement_m * rate - along_rate);
  w.head<3>() = R.transpose() * (f * direction_W_);
  return w;
}

bool CurrentParams::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!mean_W_m_per_s.allFinite()) return fail("current mean_W_m_per_s must be finite");
  if (!amplitude_W_m_per_s.allFinite() || (amplitude_W_m_per_s.array() < 0.0).any())
    return fail("current amplitude_W_m_per_s must be finite and >= 0");
  if (variation == CurrentVariation::kSinusoid) {
    if (!Positive(period_s)) return fail("current period_s must be > 0");
    if (!Finite(phase_rad)) return fail("current phase_rad must be finite");
  }
  if (variation == CurrentVariation::kRandomWalk) {
    if (!Positive(correlation_time_s)) return fail("current correlation_time_s must be > 0");
    if (!Positive(sample_interval_s)) return fail("current sample_interval_s must be > 0");
  }
  return true;
}

WaterCurrent::WaterCurrent(const CurrentParams& params) : params_(params), rng_(params.seed) {
  std::string why;
  if (!params_.IsValid(&why)) throw std::invalid_argument("current: " + why);
}

Vec3 WaterCurrent::Velocity_W(double t_s) {
  const Vec3& mean = params_.mean_W_m_per_s;
  const Vec3& amp = params_.amplitude_W_m_per_s;
  const double t = std::isfinite(t_s) ? std::max(0.0, t_s) : 0.0;
  switch (params_.variation) {
    case CurrentVariation::kSteady:
      return mean;
    case CurrentVariation::kSinusoid:
      return mean + amp * std::sin(2.0 * M_PI * t / params_.period_s + params_.phase_rad);
    case CurrentVariation::kRandomWalk: {
      const double dt = params_.sample_interval_s;
      const std::size_t k = static_cast<std::size_t>(std::floor(t / dt));
      // Exact discretisation of the Ornstein-Uhlenbeck process: x_{k+1} = a x_k + √(1−a²) σ n,
      // started from its stationary distribution.
      const double a = std::exp(-dt / params_.correlation_time_s);
      const double b = std::sqrt(1.0 - a * a);
      while (samples_.size() < k + 2) {
        // One draw at a time, z first: as GCC evaluated the former one-expression draw on
        // x86-64, and the same on aarch64 (a call's argument order is unspecified).
        const double nz = normal_(rng_), ny = normal_(rng_), nx = normal_(rng_);
        const Vec3 n(nx, ny, nz);
        samples_.push_back(samples_.empty() ? Vec3(amp.cwiseProduct(n))
                                            : Vec3(a * samples_.back() + b * amp.cwiseProduct(n)));
      }
      const double f = t / dt - static_cast<double>(k);
      return mean + (1.0 - f) * samples_[k] + f * samples_[k + 1];
    }
  }
  return mean;
}

bool DisturbanceParams::IsValid(std::string* why) const {
  for (std::size_t i = 0; i < pushes.size(); ++i) {
    std::string sub;
    if (!pushes[i].IsValid(&sub)) {
      if (why) *why = "pushes[" + std::to_string(i) + "]: " + sub;
      return false;
    }
  }
  return current.IsValid(why);
}

namespace {
std::vector<Push> MakePushes(const DisturbanceParams& p) {
  std::string why;
  if (!p.IsValid(&why)) throw std::invalid_argument("disturbances: " + why);
  std::vector<Push> out;
  out.reserve(p.pushes.size());
  for (const PushParams& q : p.pushes) out.emplace_back(q);
  return out;
}
}  // namespace

Disturbances::Disturbances(const DisturbanceParams& params)
    : pushes_(MakePushes(params)), current_(params.current) {}

Vec6 Disturbances::PushWrench_V(double t_s, const VehicleState& x) {
  Vec6 w = Vec6::Zero();
  for (Push& p : pushes_) w += p.Wrench_V(t_s, x);
  return w;
}

bool Disturbances::PushActive(double t_s) const {
  return std::any_of(pushes_.begin(), pushes_.end(), [&](const Push& p) { return p.Active(t_s); });
}

}  // namespace stereodock::sim
