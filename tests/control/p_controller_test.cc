// P controller: the paper's equations, the sign of every loop, dead-band compensation,
// saturation, and the mixing onto the physical thrusters.
#include "stereodock/control/p_controller.h"

#include <cmath>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

namespace stereodock::control {
namespace {

using geometry::Isometry3;
using geometry::Vec3;

ControllerOptions NoDeadBand() {
  ControllerOptions o;
  o.dead_band_v = 0.0;
  return o;
}

TEST(PControllerTest, ZeroErrorIsNeutral) {
  const PController c(ControllerOptions{});
  EXPECT_TRUE(c.Compute(PoseError{}).IsNeutral());
}

TEST(PControllerTest, AxisVoltagesAreThePapersLinearLaw) {
  const PController c(ControllerOptions{});
  PoseError e;
  e.x_m = -0.05;
  e.z_m = 0.02;
  e.yaw_rad = 0.1;
  const AxisVoltages v = c.Compute(e);
  const ControllerOptions o;
  EXPECT_NEAR(v.surge_v, o.kp_surge_v_per_m * -0.05 + 2.5, 1e-12);  // eq. (1)
  EXPECT_NEAR(v.heave_v, o.kp_heave_v_per_m * 0.02 + 2.5, 1e-12);   // eq. (4)
  EXPECT_NEAR(v.yaw_v, o.kp_yaw_v_per_rad * 0.1 + 2.5, 1e-12);
}

TEST(PControllerTest, SwayIsOnOffWithFiveMillimetreBand) {
  ControllerOptions o;
  o.sway_on_offset_v = 2.5;  // the paper's 0 V / 5 V
  const PController c(o);
  PoseError e;
  e.y_m = -0.006;
  EXPECT_DOUBLE_EQ(c.Compute(e).sway_v, 5.0);
  e.y_m = 0.006;
  EXPECT_DOUBLE_EQ(c.Compute(e).sway_v, 0.0);
  e.y_m = 0.004;
  EXPECT_DOUBLE_EQ(c.Compute(e).sway_v, 2.5);
  e.y_m = -0.005;
  EXPECT_DOUBLE_EQ(c.Compute(e).sway_v, 2.5);
}

ControllerOptions SwayPd() {
  ControllerOptions o;
  o.sway_law = SwayLaw::kPd;
  return o;
}

TEST(PControllerTest, SwayPdIsProportionalDerivativeWithTheSwayPolarity) {
  const ControllerOptions o = SwayPd();
  const PController c(o);
  PoseError e;
  e.y_m = -0.01;  // marker 10 mm to starboard: push to starboard, v2 > 2.5
  EXPECT_NEAR(c.Compute(e).sway_v, 2.5 + o.kp_sway_v_per_m * 0.01, 1e-12);
  const PoseErrorRate closing{0.02, true};  // e_y rising towards 0 at 20 mm/s: brake
  EXPECT_NEAR(c.Compute(e, closing).sway_v,
              2.5 - (o.kp_sway_v_per_m * -0.01 + o.kd_sway_v_s_per_m * 0.02), 1e-12);
  EXPECT_LT(c.Compute(e, closing).sway_v, c.Compute(e).sway_v);
  const PoseErrorRate unknown{0.02, false};  // no rate yet: the P term alone
  EXPECT_DOUBLE_EQ(c.Compute(e, unknown).sway_v, c.Compute(e).sway_v);
  const PoseErrorRate nan{std::nan(""), true};
  EXPECT_DOUBLE_EQ(c.Compute(e, nan).sway_v, c.Compute(e).sway_v);
}

TEST(PControllerTest, SwayPdIsLimitedAndRestsInsideItsBand) {
  const ControllerOptions o = SwayPd();
  const PController c(o);
  PoseError e;
  e.y_m = -0.5;
  EXPECT_DOUBLE_EQ(c.Compute(e).sway_v, 2.5 + o.sway_max_offset_v);
  e.y_m = 0.5;
  EXPECT_DOUBLE_EQ(c.Compute(e).sway_v, 2.5 - o.sway_max_offset_v);
  e.y_m = 0.004;  // inside the band and at rest: neutral, no dithering through the dead band
  EXPECT_DOUBLE_EQ(c.Compute(e, {0.001, true}).sway_v, 2.5);
  EXPECT_NE(c.Compute(e, {0.02, true}).sway_v, 2.5);  // inside the band but moving: damp
  e.y_m = std::nan("");
  EXPECT_DOUBLE_EQ(c.Compute(e).sway_v, 2.5);
}

// Property: for any error and rate, the PD sway command pushes against kp e + kd de/dt (the
// sway polarity: above 2.5 V pushes along +y_H, which lowers e_y = y_d - y).
TEST(PControllerTest, SwayPdOpposesTheDampedErrorForRandomStates) {
  const ControllerOptions o = SwayPd();
  const PController c(o);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ey(-0.1, 0.1), rate(-0.2, 0.2);
  for (int i = 0; i < 1000; ++i) {
    PoseError e;
    e.y_m = ey(rng);
    const PoseErrorRate r{rate(rng), true};
    const double s = o.kp_sway_v_per_m * e.y_m + o.kd_sway_v_s_per_m * r.y_mps;
    const double u = c.Compute(e, r).sway_v - 2.5;
    if (std::abs(e.y_m) > o.sway_band_m || std::abs(r.y_mps) > o.sway_band_m) {
      EXPECT_LE(u * s, 0.0) << e.y_m << " " << r.y_mps;
      EXPECT_LE(std::abs(u), o.sway_max_offset_v + 1e-12);
    }
  }
}

TEST(PControllerTest, InvalidSwayOptionsAreRejected) {
  ControllerOptions o = SwayPd();
  o.kd_sway_v_s_per_m = -1.0;
  EXPECT_THROW(PController{o}, std::invalid_argument);
  o = SwayPd();
  o.sway_max_offset_v = 0.0;
  EXPECT_THROW(PController{o}, std::invalid_argument);
}

TEST(PControllerTest, DeadBandCompensationSkipsTheBandAndKeepsSaturation) {
  ControllerOptions o;
  o.dead_band_v = 0.3;
  const PController c(o);
  EXPECT_DOUBLE_EQ(c.Compensate(0.0), 2.5);
  EXPECT_NEAR(c.Compensate(1e-6), 2.8, 1e-5);    // just past the band
  EXPECT_NEAR(c.Compensate(-1e-6), 2.2, 1e-5);
  EXPECT_DOUBLE_EQ(c.Compensate(2.5), 5.0);      // full command still saturates at 5 V
  EXPECT_DOUBLE_EQ(c.Compensate(-10.0), 0.0);
  EXPECT_DOUBLE_EQ(c.Compensate(NAN), 2.5);      // never thrust on NaN
  // monotone
  double prev = 0.0;
  for (double u = -3; u <= 3; u += 0.01) {
    EXPECT_GE(c.Compensate(u), prev);
    prev = c.Compensate(u);
  }
}

TEST(PControllerTest, VoltagesStayInZeroToFive) {
  const PController c(ControllerOptions{});
  std::mt19937_64 rng(40);
  std::uniform_real_distribution<double> u(-10, 10);
  for (int k = 0; k < 1000; ++k) {
    const AxisVoltages v = c.Compute(PoseError{u(rng), u(rng), u(rng), u(rng)});
    for (double x : {v.surge_v, v.sway_v, v.yaw_v, v.heave_v}) {
      EXPECT_GE(x, 0.0);
      EXPECT_LE(x, 5.0);
    }
  }
}

// The sign convention of p_controller.h: below 2.5 V pushes along +x_H / +z_H / +yaw,
// sway 5 V along +y_H. Check that each loop's command moves the vehicle so that the
// error shrinks, using the relative pose of a static marker.
TEST(PControllerTest, EveryLoopReducesItsError) {
  const PController c(NoDeadBand());
  const Setpoint sp;
  // Marker too far ahead: vehicle must move +x (v1 < 2.5).
  Isometry3 far = geometry::MakeIsometry(geometry::Mat3::Identity(), Vec3(0.7, 0, -0.067));
  EXPECT_LT(c.Compute(ComputeError(sp, far)).surge_v, 2.5);
  // Marker to starboard (y > 0): vehicle must move +y (sway above 2.5 V).
  Isometry3 right = geometry::MakeIsometry(geometry::Mat3::Identity(), Vec3(0.6, 0.03, -0.067));
  EXPECT_GT(c.Compute(ComputeError(sp, right)).sway_v, 2.5);
  // Marker lower than desired (z = 0 > -0.067 would mean: marker lower): vehicle must go
  // down (+z), which makes the marker's z smaller.
  Isometry3 low = geometry::MakeIsometry(geometry::Mat3::Identity(), Vec3(0.6, 0, 0.0));
  EXPECT_LT(c.Compute(ComputeError(sp, low)).heave_v, 2.5);
  // Marker turned +yaw relative to the vehicle: the vehicle must turn +yaw.
  Isometry3 turned = geometry::MakeIsometry(geometry::RotationFromRollPitchYaw(0, 0, 0.1), Vec3(0.6, 0, -0.067));
  EXPECT_LT(c.Compute(ComputeError(sp, turned)).yaw_v, 2.5);
}

TEST(PControllerTest, CompensationActsPerThrusterAfterMixing) {
  ControllerOptions o;
  o.dead_band_v = 0.3;
  const PController c(o);
  AxisVoltages v;
  v.yaw_v = 2.4;  // a small yaw command, no surge
  const ThrusterVoltages t = c.ToThrusters(v);
  // both horizontal thrusters are pushed past their dead bands, in opposite directions
  EXPECT_LT(t.horizontal_left_v, 2.2);
  EXPECT_GT(t.horizontal_right_v, 2.8);
  EXPECT_DOUBLE_EQ(t.vertical_v, 2.5);
  // the paper's on/off sway passes unchanged
  v.sway_v = 5.0;
  EXPECT_DOUBLE_EQ(c.ToThrusters(v).lateral_v, 5.0);
  EXPECT_DOUBLE_EQ(c.ToThrusters(AxisVoltages::Neutral()).horizontal_left_v, 2.5);
}

TEST(PControllerTest, MixTurnsWithOpposedHorizontalThrusters) {
  AxisVoltages v;
  v.yaw_v = 2.0;  // +yaw: port pushes forward (lower voltage), starboard backward
  ThrusterVoltages t = Mix(v);
  EXPECT_DOUBLE_EQ(t.horizontal_left_v, 2.0);
  EXPECT_DOUBLE_EQ(t.horizontal_right_v, 3.0);
  v.surge_v = 0.5;  // saturates the port thruster
  t = Mix(v);
  EXPECT_DOUBLE_EQ(t.horizontal_left_v, 0.0);
  EXPECT_DOUBLE_EQ(t.horizontal_right_v, 1.0);
}

TEST(PControllerTest, YawErrorWraps) {
  Setpoint sp;
  sp.yaw_rad = M_PI - 0.05;
  const Isometry3 T = geometry::MakeIsometry(geometry::RotationFromRollPitchYaw(0, 0, -M_PI + 0.05), Vec3(0.6, 0, 0));
  EXPECT_NEAR(ComputeError(sp, T).yaw_rad, -0.1, 1e-9);
}

TEST(PControllerTest, InvalidOptionsThrow) {
  ControllerOptions o;
  o.kp_surge_v_per_m = -1;
  EXPECT_THROW(PController{o}, std::invalid_argument);
  o = ControllerOptions{};
  o.dead_band_v = 3.0;
  EXPECT_THROW(PController{o}, std::invalid_argument);
}

}  // namespace
}  // namespace stereodock::control
