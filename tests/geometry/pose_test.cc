// Property tests of poses and the (ε1, ε2, ε3) parameterisation over many random poses.
#include "stereodock/geometry/pose.h"

#include <random>

#include <gtest/gtest.h>

namespace stereodock::geometry {
namespace {

Isometry3 RandomPose(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::Quaterniond q(u(rng), u(rng), u(rng), u(rng));
  q.normalize();
  return MakeIsometry(q.toRotationMatrix(), Vec3(u(rng), u(rng), u(rng)));
}

TEST(PoseTest, ParamsRoundTripOverRandomPoses) {
  std::mt19937_64 rng(1);
  for (int k = 0; k < 1000; ++k) {
    const Isometry3 T = RandomPose(rng);
    const PoseParams p = FromIsometry(T);
    EXPECT_LE(p.epsilon.norm(), 1.0 + 1e-12);
    const Isometry3 back = ToIsometry(p);
    EXPECT_LT((back.matrix() - T.matrix()).norm(), 1e-9);
  }
}

TEST(PoseTest, ScalarPartIsNonNegative) {
  std::mt19937_64 rng(2);
  for (int k = 0; k < 1000; ++k) {
    const PoseParams p = FromIsometry(RandomPose(rng));
    const Eigen::Quaterniond q = QuaternionFromEpsilon(p.epsilon);
    EXPECT_GE(q.w(), 0.0);
    EXPECT_NEAR(q.norm(), 1.0, 1e-12);
  }
}

TEST(PoseTest, EpsilonThreeIsHalfAngleSineOfYaw) {
  // A pure yaw ψ has ε = (0, 0, sin(ψ/2)): the paper's ±0.15 bound is ±17.25°.
  for (double yaw_deg : {-17.25, -5.0, 0.0, 3.0, 17.25}) {
    const double yaw = yaw_deg * M_PI / 180.0;
    const PoseParams p =
        FromIsometry(MakeIsometry(RotationFromRollPitchYaw(0, 0, yaw), Vec3::Zero()));
    EXPECT_NEAR(p.epsilon.z(), std::sin(yaw / 2), 1e-12);
    EXPECT_NEAR(p.epsilon.x(), 0.0, 1e-12);
  }
  EXPECT_NEAR(2 * std::asin(0.15) * 180 / M_PI, 17.25, 0.01);
}

TEST(PoseTest, RollPitchYawRoundTrip) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> a(-1.5, 1.5);
  for (int k = 0; k < 1000; ++k) {
    const Vec3 rpy(a(rng), a(rng), 2.0 * a(rng));
    const Vec3 back = RollPitchYaw(RotationFromRollPitchYaw(rpy.x(), rpy.y(), rpy.z()));
    EXPECT_LT((back - rpy).norm(), 1e-9);
  }
}

TEST(PoseTest, RollPitchYawOrderIsZyx) {
  // Yaw 90° maps x to y; then roll 90° (applied first) maps y to z.
  const Mat3 R = RotationFromRollPitchYaw(M_PI / 2, 0.0, M_PI / 2);
  EXPECT_LT((R * Vec3::UnitX() - Vec3::UnitY()).norm(), 1e-12);
  EXPECT_LT((R * Vec3::UnitY() - Vec3::UnitZ()).norm(), 1e-12);
}

TEST(PoseTest, RotationAngleBetweenIsTheRelativeAngle) {
  const Mat3 a = RotationFromRollPitchYaw(0.1, -0.2, 0.3);
  const Mat3 b = a * Eigen::AngleAxisd(0.25, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  EXPECT_NEAR(RotationAngleBetween(a, b), 0.25, 1e-12);
  EXPECT_NEAR(RotationAngleBetween(a, a), 0.0, 1e-7);
}

TEST(PoseTest, PowerOfMotionIsAOneParameterGroupOverRandomMotions) {
  // D^0 = I, D^1 = D, D^a D^b = D^(a+b), (D^(1/2))² = D, for rotations up to 170° and tiny ones.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0), s(-2.0, 3.0);
  for (int k = 0; k < 1000; ++k) {
    const Vec3 axis = Vec3(u(rng), u(rng), u(rng)).normalized();
    const double angle = k % 4 == 0 ? 1e-6 * u(rng) : 2.96 * u(rng);
    const Isometry3 D = MakeIsometry(Eigen::AngleAxisd(angle, axis).toRotationMatrix(), Vec3(u(rng), u(rng), u(rng)));
    EXPECT_LT((PowerOfMotion(D, 0.0).matrix() - Isometry3::Identity().matrix()).norm(), 1e-12);
    EXPECT_LT((PowerOfMotion(D, 1.0).matrix() - D.matrix()).norm(), 1e-9);
    const Isometry3 h = PowerOfMotion(D, 0.5);
    EXPECT_LT(((h * h).matrix() - D.matrix()).norm(), 1e-9);
    const double a = s(rng) / 3.0, b = s(rng) / 3.0;  // |a + b| < 2: total angle below 2π
    EXPECT_LT(((PowerOfMotion(D, a) * PowerOfMotion(D, b)).matrix() - PowerOfMotion(D, a + b).matrix()).norm(), 1e-9)
        << "angle " << angle << ", a " << a << ", b " << b;
  }
}

TEST(PoseTest, PowerOfMotionOfAPureTurnKeepsTheCentreOfRotation) {
  // A yaw of 10° about the point c: any power of it still leaves c where it is, and moves
  // a point 0.6 m ahead of c along the circle (not along the chord).
  const Vec3 c(0.2, -0.1, 0.3);
  Isometry3 D = Isometry3::Identity();
  D.linear() = RotationFromRollPitchYaw(0, 0, 10.0 * M_PI / 180);
  D.translation() = c - D.linear() * c;
  for (const double s : {0.25, 0.5, 2.0, -1.0, 3.5}) {
    const Isometry3 P = PowerOfMotion(D, s);
    EXPECT_LT((P * c - c).norm(), 1e-12) << s;
    const Vec3 p = c + Vec3(0.6, 0, 0);
    EXPECT_NEAR((P * p - c).norm(), 0.6, 1e-12) << s;
    EXPECT_NEAR(RollPitchYaw(P.rotation()).z(), s * 10.0 * M_PI / 180, 1e-12) << s;
  }
}

}  // namespace
}  // namespace stereodock::geometry
