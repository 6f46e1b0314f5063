// Rigid poses and the paper's (ε1, ε2, ε3) orientation parameters.
#include "stereodock/geometry/pose.h"

#include <algorithm>
#include <cmath>

namespace stereodock::geometry {

Eigen::Quaterniond QuaternionFromEpsilon(const Vec3& epsilon) {
  const double n2 = epsilon.squaredNorm();
  if (n2 >= 1.0) {
    const Vec3 e = epsilon / std::sqrt(n2);
    return Eigen::Quaterniond(0.0, e.x(), e.y(), e.z());
  }
  return Eigen::Quaterniond(std::sqrt(1.0 - n2), epsilon.x(), epsilon.y(), epsilon.z());
}

Isometry3 ToIsometry(const PoseParams& p) {
  Isometry3 T = Isometry3::Identity();
  T.linear() = QuaternionFromEpsilon(p.epsilon).toRotationMatrix();
  T.translation() = p.position_m;
  return T;
}

PoseParams FromIsometry(const Isometry3& T) {
  Eigen::Quaterniond q(T.rotation());
  q.normalize();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  PoseParams p;
  p.position_m = T.translation();
  p.epsilon = q.vec();
  return p;
}

Mat3 RotationFromRollPitchYaw(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(pitch, Vec3::UnitY()) *
          Eigen::AngleAxisd(roll, Vec3::UnitX()))
      .toRotationMatrix();
}

Vec3 RollPitchYaw(const Mat3& R) {
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  const double roll = std::atan2(R(2, 1), R(2, 2));
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  return Vec3(roll, pitch, yaw);
}

double RotationAngleBetween(const Mat3& a, const Mat3& b) {
  const Eigen::AngleAxisd aa(a.transpose() * b);
  return std::abs(aa.angle());
}

Isometry3 MakeIsometry(const Mat3& R, const Vec3& t) {
  Isometry3 T = Isometry3::Identity();
  T.linear() = R;
  T.translation() = t;
  return T;
}

namespace {
// V(θ) of the SE(3) exponential for a unit axis with cross-product matrix K:
// I + (1 − cos θ)/θ · K + (θ − sin θ)/θ · K², by its series near 0.
Mat3 ScrewV(const Mat3& K, double th) {
  double a, b;
  if (std::abs(th) < 1e-4) {
    a = th / 2.0 - th * th * th / 24.0;
    b = th * th / 6.0;
  } else {
    a = (1.0 - std::cos(th)) / th;
    b = (th - std::sin(th)) / th;
  }
  return Mat3::Identity() + a * K + b * K * K;
}
}  // namespace

Isometry3 PowerOfMotion(const Isometry3& D, double s) {
  const Eigen::AngleAxisd aa(D.rotation());
  const double th = aa.angle();
  const Vec3 k = aa.axis();
  Mat3 K;
  K << 0.0, -k.z(), k.y(), k.z(), 0.0, -k.x(), -k.y(), k.x(), 0.0;
  // D = exp(θk, u) with t = V(θ) u; D^s = exp(sθk, s u), translation V(sθ) s u.
  const Vec3 u = ScrewV(K, th).inverse() * D.translation();
  Isometry3 out = Isometry3::Identity();
  out.linear() = Eigen::AngleAxisd(s * th, k).toRotationMatrix();
  out.translation() = ScrewV(K, s * th) * (s * u);
  return out;
}

}  // namespace stereodock::geometry
