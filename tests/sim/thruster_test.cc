// Thrusters: dead band, linear range, saturation, lag, sanitising of voltages, failure; the
// layout's sign convention against control/p_controller.h (sim/thruster.h).
#include "stereodock/sim/thruster.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace stereodock::sim {
namespace {

using control::AxisVoltages;
using control::ThrusterVoltages;

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

Thruster Forward() { return Thruster(ThrusterParams()); }  // v < 2.5 V → +axis

TEST(ThrusterTest, NeutralVoltageGivesZeroThrust) {
  const Thruster t = Forward();
  EXPECT_EQ(t.SteadyThrust(2.5), 0.0);
  ThrusterSet set;
  EXPECT_TRUE(set.SteadyWrench_V(ThrusterVoltages{}).isZero(0.0));
  EXPECT_TRUE(set.SteadyWrench_V(control::Mix(AxisVoltages::Neutral())).isZero(0.0));
}

TEST(ThrusterTest, DeadBandGivesZeroThrust) {
  const Thruster t = Forward();
  for (double v = 2.2; v <= 2.8 + 1e-12; v += 0.01) EXPECT_EQ(t.SteadyThrust(v), 0.0) << v;
  EXPECT_GT(t.SteadyThrust(2.5 - 0.31), 0.0);
  EXPECT_LT(t.SteadyThrust(2.5 + 0.31), 0.0);
}

TEST(ThrusterTest, LinearBetweenDeadBandAndSaturation) {
  const ThrusterParams p;
  const Thruster t(p);
  const double db = p.dead_band_v, sat = p.saturation_v;
  // Halfway through the linear range gives half the maximum; equal steps give equal thrust.
  EXPECT_NEAR(t.SteadyThrust(2.5 - 0.5 * (db + sat)), 0.5 * p.max_thrust_n, 1e-12);
  const double f1 = t.SteadyThrust(2.5 - db - 0.4), f2 = t.SteadyThrust(2.5 - db - 0.8);
  EXPECT_NEAR(f2, 2.0 * f1, 1e-12);
  EXPECT_NEAR(t.SteadyThrust(2.5 + 0.5 * (db + sat)), -0.5 * p.max_thrust_n, 1e-12);
}

TEST(ThrusterTest, SaturatesAtThePapersMaximumThrust) {
  const Thruster t = Forward();
  EXPECT_DOUBLE_EQ(t.SteadyThrust(0.0), 4.9);   // paper Table 1
  EXPECT_DOUBLE_EQ(t.SteadyThrust(0.2), 4.9);   // the saturated fringe (paper §6.1)
  EXPECT_DOUBLE_EQ(t.SteadyThrust(5.0), -4.9);
  for (double v = 0.0; v <= 5.0; v += 0.05) EXPECT_LE(std::abs(t.SteadyThrust(v)), 4.9 + 1e-12);
  // Monotone: a lower voltage never pushes less along +x.
  for (double v = 0.0; v < 5.0; v += 0.05) EXPECT_GE(t.SteadyThrust(v), t.SteadyThrust(v + 0.05));
}

TEST(ThrusterTest, FirstOrderStepResponseReaches63PercentAtTheTimeConstant) {
  const ThrusterParams p;
  for (double dt : {0.001, 0.005, 1.0 / 30.0}) {
    Thruster t(p);
    const int n = static_cast<int>(std::round(p.time_constant_s / dt));
    for (int i = 0; i < n; ++i) t.Update(0.0, dt);
    const double expected = 4.9 * (1.0 - std::exp(-n * dt / p.time_constant_s));
    EXPECT_NEAR(t.thrust_n(), expected, 1e-12) << dt;  // exact for any step
  }
  Thruster t(p);
  t.Update(0.0, p.time_constant_s);
  EXPECT_NEAR(t.thrust_n() / 4.9, 1.0 - std::exp(-1.0), 1e-12);  // 63.2 %
  for (int i = 0; i < 100; ++i) t.Update(0.0, 0.01);
  EXPECT_NEAR(t.thrust_n(), 4.9, 1e-2);
}

TEST(ThrusterTest, NanVoltageIsNeutralAndOutOfRangeIsClamped) {
  const Thruster t = Forward();
  EXPECT_EQ(t.SteadyThrust(kNan), 0.0);
  EXPECT_EQ(t.SteadyThrust(-3.0), t.SteadyThrust(0.0));
  EXPECT_EQ(t.SteadyThrust(9.0), t.SteadyThrust(5.0));
  EXPECT_EQ(t.SteadyThrust(-kInf), t.SteadyThrust(0.0));
  EXPECT_EQ(t.SteadyThrust(kInf), t.SteadyThrust(5.0));
  ThrusterSet set;
  for (int i = 0; i < 50; ++i) set.Update(ThrusterVoltages{kNan, kNan, kNan, kNan}, 0.01);
  EXPECT_TRUE(set.Wrench_V().isZero(0.0));
  for (double f : set.thrusts_n()) EXPECT_TRUE(std::isfinite(f));
  // After a real command, NaN decays the thrust back to zero instead of poisoning it.
  set.Update(ThrusterVoltages{0.0, 0.0, 0.0, 5.0}, 1.0);
  for (int i = 0; i < 200; ++i) set.Update(ThrusterVoltages{kNan, kNan, kNan, kNan}, 0.01);
  EXPECT_LT(set.Wrench_V().norm(), 1e-4);
}

TEST(ThrusterTest, ReverseRatioWeakensOnlyReverseThrust) {
  ThrusterParams p;
  p.reverse_ratio = 0.6;
  const Thruster t(p);
  EXPECT_DOUBLE_EQ(t.SteadyThrust(0.0), 4.9);
  EXPECT_NEAR(t.SteadyThrust(5.0), -0.6 * 4.9, 1e-12);
}

TEST(ThrusterTest, FailedThrusterGivesNoThrust) {
  Thruster t = Forward();
  t.Update(0.0, 1.0);
  ASSERT_GT(t.thrust_n(), 4.0);
  t.set_failed(true);
  EXPECT_EQ(t.thrust_n(), 0.0);
  t.Update(0.0, 1.0);
  EXPECT_EQ(t.thrust_n(), 0.0);
  t.set_failed(false);
  t.Update(0.0, 1.0);
  EXPECT_GT(t.thrust_n(), 4.0);
  ThrusterSet set;
  set.set_failed(ThrusterId::kLateral, true);
  EXPECT_TRUE(set.SteadyWrench_V(ThrusterVoltages{2.5, 2.5, 2.5, 5.0}).isZero(0.0));
}

TEST(ThrusterTest, InvalidParamsAreRejected) {
  std::string why;
  ThrusterParams p;
  EXPECT_TRUE(p.IsValid(&why)) << why;
  p.saturation_v = 0.2;  // below the dead band
  EXPECT_FALSE(p.IsValid(&why));
  EXPECT_THROW(Thruster{p}, std::invalid_argument);
  p = ThrusterParams();
  p.reverse_ratio = 0.0;
  EXPECT_FALSE(p.IsValid(&why));
  p = ThrusterParams();
  p.time_constant_s = -0.1;
  EXPECT_FALSE(p.IsValid(&why));
  ThrusterLayout l = ThrusterLayout::Default();
  l.mounts[2].axis_V = Vec3(0, 0, 2);
  EXPECT_FALSE(l.IsValid(&why));
  EXPECT_NE(why.find("vertical"), std::string::npos);
  EXPECT_THROW(ThrusterSet{l}, std::invalid_argument);
}

TEST(ThrusterSetTest, SignConventionMatchesTheController) {
  const ThrusterSet set;
  AxisVoltages a;
  a.surge_v = 0.0;  // paper eq. (1): 0 V = +9.8 N along x_H
  Vec6 w = set.SteadyWrench_V(control::Mix(a));
  EXPECT_NEAR(w(0), 9.8, 1e-12);
  EXPECT_NEAR(w(5), 0.0, 1e-12);
  a.surge_v = 5.0;
  EXPECT_NEAR(set.SteadyWrench_V(control::Mix(a))(0), -9.8, 1e-12);
  a = AxisVoltages();
  a.heave_v = 0.0;  // below 2.5 V pushes down (+z_H)
  EXPECT_NEAR(set.SteadyWrench_V(control::Mix(a))(2), 4.9, 1e-12);
  a = AxisVoltages();
  a.sway_v = 5.0;  // 5 V pushes to starboard (+y_H)
  EXPECT_NEAR(set.SteadyWrench_V(control::Mix(a))(1), 4.9, 1e-12);
  a = AxisVoltages();
  a.yaw_v = 1.0;  // below 2.5 V turns about +z_H
  w = set.SteadyWrench_V(control::Mix(a));
  EXPECT_GT(w(5), 0.0);
  EXPECT_NEAR(w(0), 0.0, 1e-12);
  // The port thruster alone pushing forward: +yaw (p_controller.h, Mix).
  w = set.SteadyWrench_V(ThrusterVoltages{0.0, 2.5, 2.5, 2.5});
  EXPECT_NEAR(w(0), 4.9, 1e-12);
  EXPECT_NEAR(w(5), 4.9 * 0.10, 1e-12);
  // Neither horizontal nor lateral thrust pitches or rolls the default layout.
  w = set.SteadyWrench_V(ThrusterVoltages{0.0, 5.0, 0.0, 5.0});
  EXPECT_NEAR(w(3), 0.0, 1e-12);
  EXPECT_NEAR(w(4), 0.0, 1e-12);
}

TEST(ThrusterSetTest, DifferentialThrustGivesTheFullYawTorque) {
  const ThrusterSet set;
  const Vec6 w = set.SteadyWrench_V(ThrusterVoltages{0.0, 5.0, 2.5, 2.5});
  EXPECT_NEAR(w(0), 0.0, 1e-12);
  EXPECT_NEAR(w(5), 2.0 * 4.9 * 0.10, 1e-12);  // 0.98 N·m
}

TEST(ThrusterSetTest, EveryControllerLoopPushesToReduceItsError) {
  // For each axis alone, the P controller's command, through mixing and the thrusters, must
  // produce a force that drives the relative pose towards the setpoint (docs/control.md "Sign convention"):
  // e_x < 0 (marker too far) → +x; e_y < 0 → +y; e_z < 0 → +z; e_yaw < 0 → +yaw.
  // Errors large enough that kp·e clears the 0.3 V dead band even without compensation,
  // so the check holds whether or not the controller compensates before mixing.
  const control::ControllerOptions options;
  const control::PController pc{options};
  const ThrusterSet set;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> mag(0.4 / options.kp_yaw_v_per_rad, 0.3);
  for (int trial = 0; trial < 200; ++trial) {
    const double e = (trial % 2 ? 1.0 : -1.0) * mag(rng);
    for (int axis = 0; axis < 4; ++axis) {
      control::PoseError err;
      if (axis == 0) err.x_m = e;
      if (axis == 1) err.y_m = e;
      if (axis == 2) err.z_m = e;
      if (axis == 3) err.yaw_rad = e;
      const Vec6 w = set.SteadyWrench_V(control::Mix(pc.Compute(err)));
      const double f = axis == 0 ? w(0) : axis == 1 ? w(1) : axis == 2 ? w(2) : w(5);
      EXPECT_LT(f * e, 0.0) << "axis " << axis << " error " << e;
    }
  }
}

TEST(ThrusterSetTest, AllocationUsesEachThrustersMomentArm) {
  const ThrusterLayout l = ThrusterLayout::Default();
  const ThrusterSet set(l);
  const ThrustVector t{1.0, -2.0, 0.5, 3.0};
  Vec6 expected = Vec6::Zero();
  for (int i = 0; i < kThrusterCount; ++i) {
    const Vec3 f = t[i] * l.mounts[i].axis_V;
    expected.head<3>() += f;
    expected.tail<3>() += l.mounts[i].position_V.cross(f);
  }
  EXPECT_TRUE(set.WrenchFor(t).isApprox(expected, 1e-12));
  // An offset lateral thruster rolls the vehicle (positions are configurable).
  ThrusterLayout off = l;
  off.mounts[static_cast<int>(ThrusterId::kLateral)].position_V = Vec3(0, 0, -0.05);
  const Vec6 w = ThrusterSet(off).SteadyWrench_V(ThrusterVoltages{2.5, 2.5, 2.5, 5.0});
  EXPECT_NEAR(w(3), 0.05 * 4.9, 1e-12);
}

TEST(ThrusterSetTest, TelemetryReadoutFollowsTheVoltageOrder) {
  ThrusterSet set;
  set.Update(ThrusterVoltages{0.0, 5.0, 0.0, 5.0}, 10.0);
  const ThrustVector t = set.thrusts_n();
  EXPECT_NEAR(t[0], 4.9, 1e-9);
  EXPECT_NEAR(t[1], -4.9, 1e-9);
  EXPECT_NEAR(t[2], 4.9, 1e-9);
  EXPECT_NEAR(t[3], 4.9, 1e-9);
  EXPECT_STREQ(ThrusterName(ThrusterId::kVertical), "vertical");
  set.Reset();
  EXPECT_TRUE(set.Wrench_V().isZero(0.0));
}

}  // namespace
}  // namespace stereodock::sim
