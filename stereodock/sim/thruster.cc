// Thruster static map, first-order lag and the four-thruster allocation (docs/vehicle.md).
#include "stereodock/sim/thruster.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "stereodock/common/check.h"
#include "stereodock/sim/thruster_fields.h"

namespace stereodock::sim {

bool ThrusterParams::IsValid(std::string* why) const {
  // Each field's range is the field table's (thruster_fields.cc); here the relation.
  if (!params::CheckFields(ThrusterFields(), *this, why)) return false;
  if (!(saturation_v > dead_band_v)) {
    if (why) *why = "dead_band_v must be below saturation_v (" + params::FormatNumber(saturation_v) + " V)";
    return false;
  }
  return true;
}

Thruster::Thruster(const ThrusterParams& params) : params_(params) {
  std::string why;
  if (!params_.IsValid(&why)) throw std::invalid_argument("thruster params: " + why);
}

double Thruster::SanitizeVoltage(double v) {
  if (std::isnan(v)) return control::kNeutralVolts;
  return std::clamp(v, control::kMinVolts, control::kMaxVolts);
}

double Thruster::SteadyThrust(double volts) const {
  const double u = SanitizeVoltage(volts) - control::kNeutralVolts;
  const double c = params_.sense == VoltageSense::kPositiveBelowNeutral ? -u : u;
  const double mag = std::abs(c);
  if (mag <= params_.dead_band_v) return 0.0;  // paper Fig. 15a: no thrust near 2.5 V
  const double level =
      std::min(1.0, (mag - params_.dead_band_v) / (params_.saturation_v - params_.dead_band_v));
  const double f_max = c > 0.0 ? params_.max_thrust_n : params_.reverse_ratio * params_.max_thrust_n;
  return std::copysign(level * f_max, c);
}

void Thruster::Update(double volts, double dt_s) {
  STEREODOCK_CHECK_MSG(std::isfinite(dt_s) && dt_s >= 0.0, "thruster dt " << dt_s << " s");
  if (failed_) {
    thrust_n_ = 0.0;
    return;
  }
  const double target = SteadyThrust(volts);
  if (params_.time_constant_s == 0.0) {
    thrust_n_ = target;
    return;
  }
  // Exact solution of τ_T ṫ = t_s − t over dt for a held command: no step-size dependence.
  thrust_n_ = target + (thrust_n_ - target) * std::exp(-dt_s / params_.time_constant_s);
}

void Thruster::Reset(double thrust_n) {
  const double lo = -params_.reverse_ratio * params_.max_thrust_n, hi = params_.max_thrust_n;
  thrust_n_ = std::isfinite(thrust_n) ? std::clamp(thrust_n, lo, hi) : 0.0;
  if (failed_) thrust_n_ = 0.0;
}

void Thruster::set_failed(bool failed) {
  failed_ = failed;
  if (failed_) thrust_n_ = 0.0;
}

const char* ThrusterName(ThrusterId id) {
  switch (id) {
    case ThrusterId::kHorizontalLeft: return "horizontal_left";
    case ThrusterId::kHorizontalRight: return "horizontal_right";
    case ThrusterId::kVertical: return "vertical";
    case ThrusterId::kLateral: return "lateral";
  }
  return "?";
}

ThrusterLayout ThrusterLayout::Default() {
  ThrusterLayout l;
  auto& hl = l.mounts[static_cast<int>(ThrusterId::kHorizontalLeft)];
  auto& hr = l.mounts[static_cast<int>(ThrusterId::kHorizontalRight)];
  auto& vt = l.mounts[static_cast<int>(ThrusterId::kVertical)];
  auto& lt = l.mounts[static_cast<int>(ThrusterId::kLateral)];
  // y = ±0.10 m: the pair's differential thrust gives ±0.98 N·m of yaw at saturation.
  hl.position_V = Vec3(-0.12, -0.10, 0.0);
  hr.position_V = Vec3(-0.12, 0.10, 0.0);
  hl.axis_V = hr.axis_V = Vec3::UnitX();
  vt.position_V = Vec3(0.0, 0.0, -0.10);
  vt.axis_V = Vec3::UnitZ();
  lt.position_V = Vec3(0.0, 0.0, 0.0);
  lt.axis_V = Vec3::UnitY();
  hl.params.sense = hr.params.sense = vt.params.sense = VoltageSense::kPositiveBelowNeutral;
  lt.params.sense = VoltageSense::kPositiveAboveNeutral;
  return l;
}

Eigen::Matrix<double, 6, kThrusterCount> ThrusterLayout::Allocation() const {
  Eigen::Matrix<double, 6, kThrusterCount> b;
  for (int i = 0; i < kThrusterCount; ++i) {
    const Vec3 a = mounts[i].axis_V.normalized();
    b.col(i) << a, mounts[i].position_V.cross(a);
  }
  return b;
}

bool ThrusterLayout::IsValid(std::string* why) const {
  for (int i = 0; i < kThrusterCount; ++i) {
    const auto& m = mounts[i];
    const std::string name = ThrusterName(static_cast<ThrusterId>(i));
    std::string sub;
    if (!m.params.IsValid(&sub)) {
      if (why) *why = name + ": " + sub;
      return false;
    }
    if (!m.position_V.allFinite() || !m.axis_V.allFinite() || std::abs(m.axis_V.norm() - 1.0) > 1e-6) {
      if (why) *why = name + ": position_V must be finite and axis_V a unit vector";
      return false;
    }
  }
  return true;
}

namespace {
std::array<Thruster, kThrusterCount> MakeThrusters(const ThrusterLayout& l) {
  std::string why;
  if (!l.IsValid(&why)) throw std::invalid_argument("thruster layout: " + why);
  return {Thruster(l.mounts[0].params), Thruster(l.mounts[1].params), Thruster(l.mounts[2].params),
          Thruster(l.mounts[3].params)};
}

ThrustVector VoltagesInOrder(const control::ThrusterVoltages& v) {
  return {v.horizontal_left_v, v.horizontal_right_v, v.vertical_v, v.lateral_v};
}
}  // namespace

ThrusterSet::ThrusterSet(const ThrusterLayout& layout)
    : layout_(layout), allocation_(), thrusters_(MakeThrusters(layout)) {
  allocation_ = layout_.Allocation();
}

void ThrusterSet::Update(const control::ThrusterVoltages& v, double dt_s) {
  const ThrustVector volts = VoltagesInOrder(v);
  for (int i = 0; i < kThrusterCount; ++i) thrusters_[i].Update(volts[i], dt_s);
}

Vec6 ThrusterSet::WrenchFor(const ThrustVector& t) const {
  return allocation_ * Eigen::Map<const Eigen::Matrix<double, kThrusterCount, 1>>(t.data());
}

ThrustVector ThrusterSet::SteadyThrusts(const control::ThrusterVoltages& v) const {
  const ThrustVector volts = VoltagesInOrder(v);
  ThrustVector t{};
  for (int i = 0; i < kThrusterCount; ++i)
    t[i] = thrusters_[i].failed() ? 0.0 : thrusters_[i].SteadyThrust(volts[i]);
  return t;
}

ThrustVector ThrusterSet::thrusts_n() const {
  ThrustVector t{};
  for (int i = 0; i < kThrusterCount; ++i) t[i] = thrusters_[i].thrust_n();
  return t;
}

void ThrusterSet::Reset() {
  for (auto& t : thrusters_) t.Reset(0.0);
}

}  // namespace stereodock::sim
