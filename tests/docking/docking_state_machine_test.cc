// Docking state machine: every transition of paper Fig. 9 and of the lost-marker branch,
// the x_d ramp, and that no thrust ever comes from a stale or missing pose.
#include "stereodock/docking/docking_state_machine.h"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <random>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

namespace stereodock::docking {
namespace {

using geometry::Isometry3;
using geometry::Vec3;

constexpr double kDt = 1.0 / 30.0;

Measurement Seen(double t, const Vec3& p, double fitness = 0.9) {
  Measurement m;
  m.time_s = t;
  m.valid = true;
  m.detected = fitness >= 0.5;
  m.fitness = fitness;
  m.weakest_sphere_cover = 1.0;  // every sphere on its colour
  m.age_s = 0.01;
  m.H_T_M = geometry::MakeIsometry(geometry::Mat3::Identity(), p);
  return m;
}

// Seen with the marker turned by `yaw` about z_H (its yaw in H).
Measurement SeenTurned(double t, const Vec3& p, double yaw) {
  Measurement m = Seen(t, p);
  m.H_T_M = geometry::MakeIsometry(Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix(), p);
  return m;
}

Measurement Unseen(double t) {
  Measurement m;
  m.time_s = t;
  m.valid = true;
  m.detected = false;
  m.fitness = 0.1;
  return m;
}

DockingOptions SingleFrameDetection() {
  DockingOptions o;
  o.detect_frames = 1;  // most tests enter servoing with one detection
  return o;
}

// The sign of v3 - 2.5 with which the controller turns the vehicle to +yaw (starboard): its
// yaw loop's command for the error it sees then (e_yaw = yaw_d - yaw of M in H < 0).
double RightTurnSign(const control::PController& ctl) {
  control::PoseError turn_right;
  turn_right.yaw_rad = -0.2;
  return ctl.Compute(turn_right).yaw_v - 2.5;
}

// A state machine of its own with its clock: Step() advances one period past m.time_s.
struct Driver {
  DockingStateMachine sm;
  double t = 0.0;
  DockingCommand Step(const Measurement& m) {
    t = m.time_s + kDt;
    return sm.Update(m, kDt);
  }
};

class DockingTest : public ::testing::Test {
 protected:
  DockingStateMachine sm_{SingleFrameDetection(), control::PController(control::ControllerOptions{})};
  double t_ = 0.0;
  DockingCommand Step(const Measurement& m) {
    t_ = m.time_s + kDt;
    return sm_.Update(m, kDt);
  }
};

TEST_F(DockingTest, ApproachThrustsSlowlyForwardUntilDetected) {
  DockingCommand c = Step(Unseen(t_));
  EXPECT_EQ(c.state, DockingState::kApproach);
  EXPECT_LT(c.voltages.surge_v, 2.5);  // forward
  EXPECT_GT(c.voltages.surge_v, 1.5);  // slowly
  EXPECT_FALSE(c.pose_used);
  c = Step(Seen(t_, Vec3(0.9, 0.05, 0.0), 0.45));  // below the detection threshold
  EXPECT_EQ(c.state, DockingState::kApproach);
  c = Step(Seen(t_, Vec3(0.9, 0.05, 0.0), 0.6));
  EXPECT_EQ(c.state, DockingState::kServoing);
  EXPECT_TRUE(c.pose_used);
  EXPECT_DOUBLE_EQ(c.setpoint.x_m, 0.6);
  ASSERT_EQ(sm_.transitions().size(), 1u);
  EXPECT_NE(sm_.transitions()[0].cause.find("detected"), std::string::npos);
  EXPECT_GE(sm_.first_detection_time_s(), 0.0);
}

TEST_F(DockingTest, DocksAfterFiveAlignedPeriodsAndRampsAtThirtyMmPerSecond) {
  // The detecting period counts as the first of the five when it is already aligned.
  Step(Seen(t_, Vec3(0.6, 0.0, -0.067)));  // -> servoing, 1 aligned period
  for (int i = 0; i < 3; ++i) EXPECT_EQ(Step(Seen(t_, Vec3(0.6, 0.01, -0.05))).state, DockingState::kServoing);
  DockingCommand c = Step(Seen(t_, Vec3(0.6, 0.01, -0.05)));
  EXPECT_EQ(c.state, DockingState::kDocking);
  // x_d falls by 30 mm/s
  const double x0 = c.setpoint.x_m;
  for (int i = 0; i < 30; ++i) c = Step(Seen(t_, Vec3(c.setpoint.x_m, 0.0, -0.067)));
  EXPECT_NEAR(x0 - c.setpoint.x_m, 0.030, 0.0015);
  // ... down to 0.350 m, then docked after 5 periods there
  for (int i = 0; i < 400 && c.state != DockingState::kDocked; ++i)
    c = Step(Seen(t_, Vec3(c.setpoint.x_m, 0.0, -0.067)));
  EXPECT_EQ(c.state, DockingState::kDocked);
  EXPECT_DOUBLE_EQ(c.setpoint.x_m, 0.35);
}

TEST_F(DockingTest, MisalignedServoingNeverDocks) {
  Step(Seen(t_, Vec3(0.6, 0.025, -0.067)));
  for (int i = 0; i < 100; ++i) {
    // alternate: aligned 4 periods, then one 25 mm off
    const double y = (i % 5 == 4) ? 0.025 : 0.0;
    EXPECT_EQ(Step(Seen(t_, Vec3(0.6, y, -0.067))).state, DockingState::kServoing);
  }
}

TEST_F(DockingTest, LeavingToleranceSuspendsDockingAndRetries) {
  DockingCommand c = Step(Seen(t_, Vec3(0.6, 0.0, -0.067)));
  for (int i = 0; i < 4; ++i) c = Step(Seen(t_, Vec3(0.6, 0.0, -0.067)));
  ASSERT_EQ(c.state, DockingState::kDocking);
  for (int i = 0; i < 60; ++i) c = Step(Seen(t_, Vec3(c.setpoint.x_m, 0.0, -0.067)));
  const double x_suspended = c.setpoint.x_m;
  EXPECT_LT(x_suspended, 0.6);
  c = Step(Seen(t_, Vec3(x_suspended, 0.0, -0.067 + 0.03)));  // z error 30 mm
  EXPECT_EQ(c.state, DockingState::kServoing);
  EXPECT_NE(sm_.transitions().back().cause.find("suspended"), std::string::npos);
  // while misaligned x_d retreats towards 0.6
  for (int i = 0; i < 10; ++i) c = Step(Seen(t_, Vec3(x_suspended, 0.0, -0.067 + 0.03)));
  EXPECT_GT(c.setpoint.x_m, x_suspended);
  // aligned again for 5 periods: docking resumes from where x_d is
  for (int i = 0; i < 5; ++i) c = Step(Seen(t_, Vec3(c.setpoint.x_m, 0.0, -0.067)));
  EXPECT_EQ(c.state, DockingState::kDocking);
}

TEST_F(DockingTest, NoThrustFromMissingOrStalePose) {
  Step(Seen(t_, Vec3(0.6, 0.0, -0.067)));
  Measurement stale = Seen(t_, Vec3(0.8, 0.1, 0.1));
  stale.age_s = 0.2;  // older than one frame
  DockingCommand c = Step(stale);
  EXPECT_FALSE(c.pose_used);
  EXPECT_TRUE(c.voltages.IsNeutral());
  Measurement invalid = Seen(t_, Vec3(0.8, 0.1, 0.1));
  invalid.valid = false;  // dropped frame
  c = Step(invalid);
  EXPECT_TRUE(c.voltages.IsNeutral());
  Measurement nan = Seen(t_, Vec3(NAN, 0.1, 0.1));
  c = Step(nan);
  EXPECT_TRUE(c.voltages.IsNeutral());
  c = Step(Unseen(t_));
  EXPECT_TRUE(c.voltages.IsNeutral());
  EXPECT_EQ(c.state, DockingState::kServoing);  // short loss: keep the state
}

TEST_F(DockingTest, LostMarkerGoesSafeThenBacksOffThenReapproaches) {
  Step(Seen(t_, Vec3(0.6, 0.0, -0.067)));
  DockingCommand c;
  double lost_at = t_;
  while (t_ - lost_at < 1.2) c = Step(Unseen(t_));
  EXPECT_EQ(c.state, DockingState::kSafe);
  EXPECT_TRUE(c.voltages.IsNeutral());
  while (c.state == DockingState::kSafe) c = Step(Unseen(t_));
  EXPECT_EQ(c.state, DockingState::kBackOff);
  EXPECT_GT(c.voltages.surge_v, 2.5);  // reverse
  EXPECT_GT(t_ - lost_at, 1.0 + 2.0);
  while (c.state == DockingState::kBackOff) c = Step(Unseen(t_));
  EXPECT_EQ(c.state, DockingState::kApproach);
  c = Step(Seen(t_, Vec3(0.8, 0.0, -0.067)));
  EXPECT_EQ(c.state, DockingState::kServoing);
  // every transition logged with a time and a cause
  for (const auto& tr : sm_.transitions()) {
    EXPECT_FALSE(tr.cause.empty());
    EXPECT_GE(tr.time_s, 0.0);
  }
  EXPECT_EQ(sm_.transitions().size(), 5u);
}

TEST_F(DockingTest, SafeStateRecoversWhenTheMarkerReturns) {
  Step(Seen(t_, Vec3(0.6, 0.0, -0.067)));
  DockingCommand c;
  const double lost_at = t_;
  while (t_ - lost_at < 1.2) c = Step(Unseen(t_));
  ASSERT_EQ(c.state, DockingState::kSafe);
  c = Step(Seen(t_, Vec3(0.6, 0.0, -0.067)));
  EXPECT_EQ(c.state, DockingState::kServoing);
}

TEST(DockingDebounceTest, ApproachNeedsConsecutiveDetections) {
  DockingStateMachine sm(DockingOptions{}, control::PController(control::ControllerOptions{}));
  double t = 0.0;
  auto step = [&](const Measurement& m) {
    t = m.time_s + kDt;
    return sm.Update(m, kDt);
  };
  EXPECT_EQ(step(Seen(t, Vec3(0.9, 0, 0))).state, DockingState::kApproach);
  EXPECT_EQ(step(Seen(t, Vec3(0.9, 0, 0))).state, DockingState::kApproach);
  EXPECT_EQ(step(Unseen(t)).state, DockingState::kApproach);  // the count restarts
  EXPECT_EQ(step(Seen(t, Vec3(0.9, 0, 0))).state, DockingState::kApproach);
  EXPECT_EQ(step(Seen(t, Vec3(0.9, 0, 0))).state, DockingState::kApproach);
  EXPECT_EQ(step(Seen(t, Vec3(0.9, 0, 0))).state, DockingState::kServoing);
}

TEST(DockingDebounceTest, ReapproachNeedsConsecutiveDetectionsAgain) {
  DockingOptions o;
  o.safe_hold_s = 0.1;
  o.back_off_s = 0.1;
  o.search_s = 0.0;  // straight to back-off
  DockingStateMachine sm(o, control::PController(control::ControllerOptions{}));
  double t = 0.0;
  auto step = [&](const Measurement& m) {
    t = m.time_s + kDt;
    return sm.Update(m, kDt);
  };
  for (int k = 0; k < 3; ++k) step(Seen(t, Vec3(0.6, 0, -0.067)));
  ASSERT_EQ(sm.state(), DockingState::kServoing);
  while (sm.state() != DockingState::kApproach) step(Unseen(t));
  EXPECT_EQ(step(Seen(t, Vec3(0.9, 0, 0))).state, DockingState::kApproach);  // one is not enough
  EXPECT_EQ(step(Seen(t, Vec3(0.9, 0, 0))).state, DockingState::kApproach);
  EXPECT_EQ(step(Seen(t, Vec3(0.9, 0, 0))).state, DockingState::kServoing);
}

// The search turns the vehicle towards the side where the marker was last seen, with the
// sign the controller itself uses: a marker at +y_H needs a positive yaw rate, which the
// yaw loop produces for a negative yaw error (e_yaw = yaw_d - yaw of M in H).
// The vehicle turned (the marker's yaw in H beyond search_turned_rad): the search yaws.
TEST_F(DockingTest, MarkerTurnedOutOfViewIsSearchedByYawingTowardsThatSide) {
  const control::PController ctl{control::ControllerOptions{}};
  const double right_sign = RightTurnSign(ctl);
  ASSERT_NE(right_sign, 0.0);
  for (const double side : {+1.0, -1.0}) {
    Driver d{DockingStateMachine(SingleFrameDetection(), ctl)};
    // bearing 30 deg, near the edge, and turned by 20 deg the same way, as the vehicle's own
    // turn does it (a yaw push)
    d.Step(SeenTurned(d.t, Vec3(0.6, side * 0.35, -0.067), side * 0.35));
    DockingCommand c;
    while (d.sm.state() != DockingState::kSearch && d.t < 10.0) c = d.Step(Unseen(d.t));
    ASSERT_EQ(d.sm.state(), DockingState::kSearch) << side;
    EXPECT_NE(d.sm.transitions().back().cause.find("searching towards"), std::string::npos);
    c = d.Step(Unseen(d.t));
    EXPECT_NEAR(std::abs(c.voltages.yaw_v - 2.5), d.sm.options().search_yaw_offset_v, 1e-12);
    EXPECT_GT((c.voltages.yaw_v - 2.5) * right_sign * side, 0.0) << "turns away from the marker, side " << side;
    EXPECT_DOUBLE_EQ(c.voltages.sway_v, 2.5);
    EXPECT_DOUBLE_EQ(c.voltages.surge_v, 2.5);
    EXPECT_DOUBLE_EQ(c.voltages.heave_v, 2.5);
    c = d.Step(Seen(d.t, Vec3(0.6, side * 0.2, -0.067)));
    EXPECT_EQ(c.state, DockingState::kServoing);
  }
}

// The marker left the view facing the cameras (turned by less than search_turned_rad): the
// vehicle drifted sideways, and the search sways towards the marker's side, heading kept.
TEST_F(DockingTest, MarkerThatDriftedOutOfViewIsSearchedBySwayingTowardsIt) {
  const control::PController ctl{control::ControllerOptions{}};
  for (const double turned : {0.0, 0.1, -0.1}) {
    for (const double side : {+1.0, -1.0}) {
      Driver d{DockingStateMachine(SingleFrameDetection(), ctl)};
      for (int k = 0; k < 5; ++k) d.Step(SeenTurned(d.t, Vec3(0.6, side * (0.30 + 0.01 * k), -0.067), turned));
      DockingCommand c;
      while (d.sm.state() != DockingState::kSearch && d.t < 10.0) c = d.Step(Unseen(d.t));
      ASSERT_EQ(d.sm.state(), DockingState::kSearch) << side << " " << turned;
      EXPECT_NE(d.sm.transitions().back().cause.find("swaying towards it"), std::string::npos)
          << d.sm.transitions().back().cause;
      const double search_from = d.t;
      while (d.sm.state() == DockingState::kSearch && d.t < 30.0) {
        c = d.Step(Unseen(d.t));
        if (c.state != DockingState::kSearch) break;
        // 5 V pushes along +y_H: towards a marker at +y_H means v2 > 2.5 (docs/control.md)
        EXPECT_NEAR(c.voltages.sway_v - 2.5, side * d.sm.options().search_sway_offset_v, 1e-12) << d.t;
        EXPECT_DOUBLE_EQ(c.voltages.yaw_v, 2.5);
        EXPECT_DOUBLE_EQ(c.voltages.surge_v, 2.5);
        EXPECT_DOUBLE_EQ(c.voltages.heave_v, 2.5);
        EXPECT_FALSE(c.pose_used);
      }
      EXPECT_EQ(d.sm.state(), DockingState::kBackOff);  // nothing found: as the yaw search
      EXPECT_NEAR(d.t - search_from, d.sm.options().search_s, 2 * kDt);
    }
  }
  // With search_sway_offset_v = 0 the search yaws, as before the sway search.
  DockingOptions o = SingleFrameDetection();
  o.search_sway_offset_v = 0.0;
  DockingStateMachine sm(o, ctl);
  double t = 0.0;
  sm.Update(Seen(t, Vec3(0.6, 0.35, -0.067)), kDt);
  DockingCommand c;
  while (sm.state() != DockingState::kSearch && t < 10.0) c = sm.Update(Unseen(t += kDt), kDt);
  c = sm.Update(Unseen(t += kDt), kDt);
  EXPECT_DOUBLE_EQ(c.voltages.sway_v, 2.5);
  EXPECT_NEAR(std::abs(c.voltages.yaw_v - 2.5), o.search_yaw_offset_v, 1e-12);
}

// Turned one way and off to the other side (a yaw search that overshot): yawing towards the
// bearing would turn the marker's face further away, and swaying alone leaves it turned
// beyond what the estimator finds. The search turns the vehicle by the marker's yaw to face
// it, for |yaw| / search_yaw_rate_rad_s, while swaying towards the side where that turn puts
// it (bearing - yaw), and then sways only.
TEST_F(DockingTest, MarkerTurnedAndOffToTheOtherSideIsFacedWhileSwayingTowardsIt) {
  const control::PController ctl{control::ControllerOptions{}};
  const double right_sign = RightTurnSign(ctl);
  ASSERT_NE(right_sign, 0.0);
  for (const double side : {+1.0, -1.0}) {
    Driver d{DockingStateMachine(SingleFrameDetection(), ctl)};
    // bearing 11 deg to `side`, turned 23 deg the other way: yaw - bearing = 34 deg
    const double yaw = -side * 0.40;
    for (int k = 0; k < 5; ++k) d.Step(SeenTurned(d.t, Vec3(0.6, side * 0.12, -0.067), yaw));
    DockingCommand c;
    while (d.sm.state() != DockingState::kSearch && d.t < 10.0) c = d.Step(Unseen(d.t));
    ASSERT_EQ(d.sm.state(), DockingState::kSearch) << side;
    EXPECT_NE(d.sm.transitions().back().cause.find("to face it"), std::string::npos)
        << d.sm.transitions().back().cause;
    const double search_from = d.t;
    const double turn_s = std::abs(yaw) / d.sm.options().search_yaw_rate_rad_s;
    int turning = 0, swaying_only = 0;
    while (d.t < search_from + d.sm.options().search_s - 2 * kDt) {
      c = d.Step(Unseen(d.t));
      ASSERT_EQ(c.state, DockingState::kSearch) << d.t;
      // The marker is at `side` after the turn: sway towards it throughout (docs/control.md:
      // v2 > 2.5 pushes along +y_H).
      EXPECT_NEAR(c.voltages.sway_v - 2.5, side * d.sm.options().search_sway_offset_v, 1e-12) << d.t;
      if (c.voltages.yaw_v != 2.5) {
        ++turning;
        EXPECT_LT(d.t - search_from, turn_s + 2 * kDt);
        EXPECT_NEAR(std::abs(c.voltages.yaw_v - 2.5), d.sm.options().search_yaw_offset_v, 1e-12);
        // Facing it cancels its yaw: a marker turned to -yaw (side +1) needs the vehicle to
        // turn to -yaw, i.e. away from the side where it is seen.
        EXPECT_LT((c.voltages.yaw_v - 2.5) * right_sign * side, 0.0) << "turns the wrong way, side " << side;
      } else {
        ++swaying_only;
        EXPECT_GT(d.t - search_from, turn_s - 2 * kDt);
      }
      EXPECT_DOUBLE_EQ(c.voltages.surge_v, 2.5);
      EXPECT_DOUBLE_EQ(c.voltages.heave_v, 2.5);
      EXPECT_FALSE(c.pose_used);
    }
    EXPECT_NEAR(turning * kDt, turn_s, 2 * kDt);
    EXPECT_GT(swaying_only, 0);
    c = d.Step(Seen(d.t, Vec3(0.6, side * 0.2, -0.067)));
    EXPECT_EQ(c.state, DockingState::kServoing);
  }
  // With search_sway_offset_v = 0 the same marker is searched by yawing towards its bearing.
  DockingOptions o = SingleFrameDetection();
  o.search_sway_offset_v = 0.0;
  Driver d{DockingStateMachine(o, ctl)};
  for (int k = 0; k < 5; ++k) d.Step(SeenTurned(d.t, Vec3(0.6, 0.12, -0.067), -0.40));
  while (d.sm.state() != DockingState::kSearch && d.t < 10.0) d.Step(Unseen(d.t));
  const DockingCommand c = d.Step(Unseen(d.t));
  EXPECT_DOUBLE_EQ(c.voltages.sway_v, 2.5);
  EXPECT_GT((c.voltages.yaw_v - 2.5) * right_sign, 0.0);
}

// A marker lost mid-view while the vehicle turns (a yaw push): its bearing and its yaw in H
// both moving at 30 deg/s. The search yaws back, towards where its bearing went, although it
// was last seen at a bearing of 4 deg, below search_bearing_rad. A bearing moving as fast with
// the marker's yaw constant (a sideways drift) is not a turn; with search_turning_rad_s = 0
// the turn is not searched (mid-view: back-off).
TEST_F(DockingTest, MarkerLostMidViewWhileTheVehicleTurnsIsSearchedByYawingBack) {
  const control::PController ctl{control::ControllerOptions{}};
  const double right_sign = RightTurnSign(ctl);
  ASSERT_NE(right_sign, 0.0);
  const double rate = 30.0 * M_PI / 180.0;
  // Five detections with bearing and yaw moving at `b_rate`, `y_rate` from 0, then none.
  auto lose = [&](Driver* d, double b_rate, double y_rate) {
    for (int k = 0; k < 5; ++k) {
      const double b = b_rate * k * kDt, yaw = y_rate * k * kDt;
      d->Step(SeenTurned(d->t, Vec3(0.6 * std::cos(b), 0.6 * std::sin(b), -0.067), yaw));
    }
    while (d->sm.state() != DockingState::kSearch && d->sm.state() != DockingState::kBackOff && d->t < 10.0)
      d->Step(Unseen(d->t));
  };
  for (const double side : {+1.0, -1.0}) {
    Driver d{DockingStateMachine(SingleFrameDetection(), ctl)};
    // The vehicle turning to -side: the marker's bearing and yaw move to +side.
    lose(&d, side * rate, side * rate);
    ASSERT_EQ(d.sm.state(), DockingState::kSearch) << side;
    EXPECT_LT(std::abs(d.sm.ExpectedBearing()), d.sm.options().search_bearing_rad + 0.1);
    EXPECT_NE(d.sm.transitions().back().cause.find("lost while turning"), std::string::npos)
        << d.sm.transitions().back().cause;
    for (int k = 0; k < 30; ++k) {
      const DockingCommand c = d.Step(Unseen(d.t));
      ASSERT_EQ(c.state, DockingState::kSearch);
      EXPECT_DOUBLE_EQ(c.voltages.sway_v, 2.5);
      EXPECT_NEAR(std::abs(c.voltages.yaw_v - 2.5), d.sm.options().search_yaw_offset_v, 1e-12);
      // Back towards it: a marker gone to +y_H (side +1) needs a right turn.
      EXPECT_GT((c.voltages.yaw_v - 2.5) * right_sign * side, 0.0) << "turns the wrong way, side " << side;
      EXPECT_FALSE(c.pose_used);
    }
  }
  {
    Driver d{DockingStateMachine(SingleFrameDetection(), ctl)};
    lose(&d, rate, 0.0);  // drifting sideways, not turning: swayed after, as before
    ASSERT_EQ(d.sm.state(), DockingState::kSearch);
    EXPECT_EQ(d.sm.transitions().back().cause.find("lost while turning"), std::string::npos);
    const DockingCommand c = d.Step(Unseen(d.t));
    EXPECT_DOUBLE_EQ(c.voltages.yaw_v, 2.5);
    EXPECT_NE(c.voltages.sway_v, 2.5);
  }
  DockingOptions off = SingleFrameDetection();
  off.search_turning_rad_s = 0.0;
  Driver d{DockingStateMachine(off, ctl)};
  lose(&d, 0.5 * rate, 0.5 * rate);  // 15 deg/s: expected bearing 4.5 deg, mid-view
  EXPECT_EQ(d.sm.state(), DockingState::kBackOff);
  DockingOptions bad = SingleFrameDetection();
  bad.search_turning_rad_s = -0.1;
  EXPECT_THROW(DockingStateMachine(bad, ctl), std::invalid_argument);
}

TEST_F(DockingTest, MarkerLostMidViewIsNotSearchedAndSearchTimesOut) {
  Step(Seen(t_, Vec3(0.6, 0.02, -0.067)));  // bearing 2 deg: lost in view (occluded)
  DockingCommand c;
  while (sm_.state() != DockingState::kBackOff && t_ < 10.0) {
    c = Step(Unseen(t_));
    EXPECT_NE(c.state, DockingState::kSearch);
  }
  EXPECT_EQ(sm_.state(), DockingState::kBackOff);

  DockingStateMachine sm(SingleFrameDetection(), control::PController(control::ControllerOptions{}));
  double t = 0.0;
  sm.Update(Seen(t, Vec3(0.6, -0.4, -0.067)), kDt);
  while (sm.state() != DockingState::kSearch && t < 10.0) sm.Update(Unseen(t += kDt), kDt);
  const double search_from = t;
  while (sm.state() == DockingState::kSearch && t < 30.0) sm.Update(Unseen(t += kDt), kDt);
  EXPECT_EQ(sm.state(), DockingState::kBackOff);
  EXPECT_NEAR(t - search_from, sm.options().search_s, 2 * kDt);
}

TEST_F(DockingTest, NoProgressAbortsWithZeroThrustForGood) {
  // A constant 40 mm heave error (a dead vertical thruster) never improves.
  DockingCommand c = Step(Seen(t_, Vec3(0.6, 0.0, -0.027)));
  ASSERT_EQ(c.state, DockingState::kServoing);
  const double from = t_;
  while (sm_.state() == DockingState::kServoing && t_ < 60.0) {
    c = Step(Seen(t_, Vec3(0.6, 0.0, -0.027)));
    if (c.state == DockingState::kServoing) {
      EXPECT_TRUE(c.pose_used);
    }
  }
  EXPECT_EQ(c.state, DockingState::kAborted);
  EXPECT_NEAR(t_ - from, sm_.options().no_progress_s, 0.1);
  EXPECT_TRUE(c.voltages.IsNeutral());
  EXPECT_NE(sm_.transitions().back().cause.find("no progress"), std::string::npos);
  for (int k = 0; k < 100; ++k) {  // terminal: a good pose does not restart it
    c = Step(Seen(t_, Vec3(0.6, 0.0, -0.067)));
    EXPECT_EQ(c.state, DockingState::kAborted);
    EXPECT_TRUE(c.voltages.IsNeutral());
    EXPECT_FALSE(c.pose_used);
  }
}

TEST_F(DockingTest, SlowSteadyProgressIsNotAborted) {
  // The error falls by 1 mm per second from 100 mm: progress every 5 s, never aborted.
  double e = 0.100;
  for (int k = 0; k < 30 * 60; ++k) {
    const DockingCommand c = Step(Seen(t_, Vec3(0.6, 0.0, -0.067 + e)));
    ASSERT_NE(c.state, DockingState::kAborted) << t_;
    e = std::max(0.025, e - 0.001 * kDt);
  }
}

TEST_F(DockingTest, RegulationNeverAborts) {
  DockingOptions o = SingleFrameDetection();
  o.dock_enabled = false;
  DockingStateMachine sm(o, control::PController(control::ControllerOptions{}));
  double t = 0.0;
  for (int k = 0; k < 30 * 120; ++k) {
    ASSERT_NE(sm.Update(Seen(t, Vec3(0.6, 0.0, -0.027)), kDt).state, DockingState::kAborted);
    t += kDt;
  }
}

// Property: whatever sequence of good, missing, stale, NaN and inf measurements arrives,
// a command is only ever computed from a fresh, finite pose; otherwise the voltages
// are neutral except for the fixed approach/back-off/search levels, and they are always
// finite and within 0..5 V.
TEST(DockingPropertyTest, OnlyFreshFinitePosesEverDriveTheController) {
  std::mt19937_64 rng(11);
  for (int run = 0; run < 20; ++run) {
    DockingStateMachine sm(DockingOptions{}, control::PController(control::ControllerOptions{}));
    double t = 0.0;
    for (int k = 0; k < 3000; ++k) {
      Measurement m = Seen(t, Vec3(0.6 + 0.05 * std::sin(0.01 * k), 0.01 * std::cos(0.02 * k), -0.067));
      const int kind = static_cast<int>(rng() % 8);
      bool usable = true;
      switch (kind) {
        case 0: m.valid = false; usable = false; break;
        case 1: m.age_s = 0.2; usable = false; break;
        case 2: m.H_T_M.translation().x() = NAN; usable = false; break;
        case 3: m.H_T_M.translation().y() = INFINITY; usable = false; break;
        case 4: m.fitness = NAN; usable = false; break;
        case 5: m.H_T_M.linear()(0, 1) = NAN; usable = false; break;
        default: break;
      }
      const DockingCommand c = sm.Update(m, kDt);
      t += kDt;
      if (!usable) {
        EXPECT_FALSE(c.pose_used) << "kind " << kind;
      }
      for (double v : {c.voltages.surge_v, c.voltages.sway_v, c.voltages.yaw_v, c.voltages.heave_v}) {
        EXPECT_TRUE(std::isfinite(v));
        EXPECT_GE(v, 0.0);
        EXPECT_LE(v, 5.0);
      }
      if (!c.pose_used && c.state != DockingState::kApproach && c.state != DockingState::kBackOff &&
          c.state != DockingState::kSearch) {
        EXPECT_TRUE(c.voltages.IsNeutral()) << DockingStateName(c.state);
      }
    }
  }
}

// A fixed input sequence that visits approach, servoing, docking, docked, safe, search and
// back-off, with fresh, stale, invalid and NaN poses and F on both sides of every threshold,
// and a digest of every bit of every command and transition. kGoldenDigest was printed by
// this test at dd4b403, before the approach hold and the sway search existed: with the
// default options but the sway search off (search_sway_offset_v = 0) the state machine still
// behaves bit for bit as it did then. (The inputs come from std::mt19937's
// raw, standardised output; the digest covers libm results, so it is this platform's.)
struct GoldenRun {
  std::uint64_t digest = 1469598103934665603ull;  // FNV-1a
  int periods_in[8] = {};
  std::vector<DockingCommand> commands;  // every period's
  void Add(const void* p, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) digest = (digest ^ b[i]) * 1099511628211ull;
  }
  void Add(double v) { Add(&v, sizeof v); }
};

GoldenRun RunGoldenSequence(const DockingOptions& o) {
  DockingStateMachine sm(o, control::PController(control::ControllerOptions{}));
  std::mt19937 rng(20261215);
  auto u = [&] { return rng() / 4294967296.0; };  // [0, 1), from the raw output only
  GoldenRun g;
  double t = 0.0;
  DockingCommand last;
  Vec3 p(0.95, 0.08, -0.02);  // the marker in H, drifting
  int segment_left = 0, kind = 0;
  for (int k = 0; k < 30 * 240; ++k) {
    if (segment_left-- <= 0) {
      // segments: 0 seen near the setpoint, 1 seen far off to a side (search), 2 hidden,
      // 3 low fitness (0.2-0.5), 4 mixed stale/invalid/NaN, 5 seen near the setpoint
      kind = static_cast<int>(rng() % 6);
      segment_left = 10 + static_cast<int>(rng() % 400);
      if (kind == 1) p = Vec3(0.7 + 0.2 * u(), (u() < 0.5 ? -1 : 1) * (0.25 + 0.1 * u()), -0.067);
    }
    const Vec3 target(last.setpoint.x_m, last.setpoint.y_m, last.setpoint.z_m);
    if (kind == 0 || kind == 5) p += 0.05 * (target - p) + 0.002 * Vec3(u() - 0.5, u() - 0.5, u() - 0.5);
    Measurement m;
    if (kind == 2) {
      m = Unseen(t);
    } else {
      const double yaw = 0.1 * (u() - 0.5);
      m.time_s = t;
      m.valid = true;
      m.age_s = 0.01 + 0.03 * u();
      m.fitness = kind == 3 ? 0.2 + 0.3 * u() : 0.45 + 0.5 * u();
      m.detected = m.fitness >= 0.5;
      m.H_T_M = geometry::MakeIsometry(Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix(), p);
      if (kind == 4) {
        const int fault = static_cast<int>(rng() % 4);
        if (fault == 0) m.valid = false;
        if (fault == 1) m.age_s = 0.06 + 0.2 * u();
        if (fault == 2) m.H_T_M.translation().y() = NAN;
      }
    }
    const DockingCommand c = sm.Update(m, kDt);
    g.commands.push_back(c);
    last = c;
    t += kDt;
    ++g.periods_in[static_cast<int>(c.state)];
    const int state = static_cast<int>(c.state);
    const bool used = c.pose_used;
    g.Add(&state, sizeof state);
    g.Add(&used, sizeof used);
    for (double v : {c.voltages.surge_v, c.voltages.sway_v, c.voltages.yaw_v, c.voltages.heave_v,
                     c.thrusters.horizontal_left_v, c.thrusters.horizontal_right_v, c.thrusters.vertical_v,
                     c.thrusters.lateral_v, c.setpoint.x_m, c.setpoint.y_m, c.setpoint.z_m, c.setpoint.yaw_rad,
                     c.error.x_m, c.error.y_m, c.error.z_m, c.error.yaw_rad})
      g.Add(v);
  }
  for (const auto& tr : sm.transitions()) {
    g.Add(tr.time_s);
    const int ft[2] = {static_cast<int>(tr.from), static_cast<int>(tr.to)};
    g.Add(ft, sizeof ft);
    g.Add(tr.cause.data(), tr.cause.size());
  }
  return g;
}

constexpr std::uint64_t kGoldenDigest = 0xc0ffecb1c57d4fd6ull;  // printed at dd4b403

DockingOptions AsAtDd4b403() {
  DockingOptions o;
  o.search_sway_offset_v = 0.0;  // the search always yaws
  return o;
}

TEST(DockingGoldenTest, DefaultOptionsButTheSwaySearchBehaveBitForBitAsBeforeTheApproachHold) {
  const GoldenRun g = RunGoldenSequence(AsAtDd4b403());
  std::printf("golden digest 0x%016llxull; periods A %d B %d C %d D %d L %d R %d S %d X %d\n",
              static_cast<unsigned long long>(g.digest), g.periods_in[0], g.periods_in[1], g.periods_in[2],
              g.periods_in[3], g.periods_in[4], g.periods_in[5], g.periods_in[6], g.periods_in[7]);
  EXPECT_EQ(g.digest, kGoldenDigest);
  // the sequence exercises every state but the terminal abort
  for (const DockingState s : {DockingState::kApproach, DockingState::kServoing, DockingState::kDocking,
                               DockingState::kDocked, DockingState::kSafe, DockingState::kBackOff,
                               DockingState::kSearch}) {
    EXPECT_GT(g.periods_in[static_cast<int>(s)], 0) << DockingStateName(s);
  }
}

TEST(DockingGoldenTest, TheSequenceReachesTheApproachHoldWhenItIsOn) {
  DockingOptions o = AsAtDd4b403();
  o.approach_hold = true;
  EXPECT_NE(RunGoldenSequence(o).digest, kGoldenDigest);  // so the digest above would see it
  DockingOptions off = AsAtDd4b403();
  off.approach_hold_fitness = 0.1;  // the threshold alone changes nothing while the hold is off
  EXPECT_EQ(RunGoldenSequence(off).digest, kGoldenDigest);
}

// The sway search (on by default) changes the commands only from the first period in which a
// search sways: up to then every command is the same as without it, and it does happen.
TEST(DockingGoldenTest, TheSwaySearchChangesNothingBeforeTheFirstSearchThatSways) {
  const GoldenRun before = RunGoldenSequence(AsAtDd4b403());
  const GoldenRun now = RunGoldenSequence(DockingOptions{});
  ASSERT_EQ(before.commands.size(), now.commands.size());
  std::size_t k = 0;
  for (; k < now.commands.size(); ++k) {
    const DockingCommand& a = before.commands[k];
    const DockingCommand& b = now.commands[k];
    if (b.state == DockingState::kSearch && b.voltages.sway_v != 2.5) break;
    ASSERT_EQ(a.state, b.state) << k;
    ASSERT_EQ(a.pose_used, b.pose_used) << k;
    for (const auto& [va, vb] : {std::pair{a.voltages.surge_v, b.voltages.surge_v}, {a.voltages.sway_v, b.voltages.sway_v},
                                  {a.voltages.yaw_v, b.voltages.yaw_v}, {a.voltages.heave_v, b.voltages.heave_v},
                                  {a.setpoint.x_m, b.setpoint.x_m}})
      ASSERT_EQ(va, vb) << k;
  }
  ASSERT_LT(k, now.commands.size()) << "no search swayed in the sequence";
  EXPECT_EQ(before.commands[k].state, DockingState::kSearch);  // the same search, yawing
  EXPECT_NE(before.commands[k].voltages.yaw_v, 2.5);
  EXPECT_GT(now.periods_in[static_cast<int>(DockingState::kSearch)], 0);
}

// Approach hold (beyond the paper, docking.approach_hold, docs/control.md).
DockingOptions WithHold() {
  DockingOptions o;  // detect_frames = 3: the first two detections are still the approach
  o.approach_hold = true;
  return o;
}

TEST(ApproachHoldTest, IsOffByDefault) {
  EXPECT_FALSE(DockingOptions{}.approach_hold);
  DockingStateMachine sm(DockingOptions{}, control::PController(control::ControllerOptions{}));
  const DockingCommand c = sm.Update(Seen(0.0, Vec3(0.9, 0.2, 0.0), 0.9), kDt);
  EXPECT_EQ(c.state, DockingState::kApproach);
  EXPECT_FALSE(c.pose_used);
  EXPECT_FALSE(c.approach_hold);
  EXPECT_DOUBLE_EQ(c.voltages.sway_v, 2.5);
  EXPECT_DOUBLE_EQ(c.voltages.yaw_v, 2.5);
  EXPECT_TRUE(sm.notes().empty());
}

TEST(ApproachHoldTest, AFreshPoseSteersSwayWhileTheApproachThrustContinues) {
  const control::PController ctl{control::ControllerOptions{}};
  DockingStateMachine sm(WithHold(), ctl);
  // below the detection threshold, marker 0.2 m to starboard and turned 0.1 rad: sway only
  Measurement m = Seen(0.0, Vec3(0.95, 0.2, 0.0), 0.3);
  m.H_T_M.linear() = Eigen::AngleAxisd(0.1, Vec3::UnitZ()).toRotationMatrix();
  const DockingCommand c = sm.Update(m, kDt);
  EXPECT_EQ(c.state, DockingState::kApproach);
  EXPECT_TRUE(c.pose_used);
  EXPECT_TRUE(c.approach_hold);
  EXPECT_DOUBLE_EQ(c.voltages.surge_v, sm.options().approach_surge_v);
  EXPECT_DOUBLE_EQ(c.voltages.heave_v, 2.5);
  EXPECT_NEAR(c.error.y_m, -0.2, 1e-12);
  EXPECT_NEAR(c.error.yaw_rad, -0.1, 1e-12);
  EXPECT_DOUBLE_EQ(c.voltages.sway_v, ctl.Compute(c.error).sway_v);  // the servoing law's voltage
  EXPECT_GT(c.voltages.sway_v, 2.5);  // pushes to starboard, towards the marker's line
  EXPECT_DOUBLE_EQ(c.voltages.yaw_v, 2.5);  // a sub-detection pose's orientation is not trusted
  ASSERT_EQ(sm.notes().size(), 1u);
  EXPECT_NE(sm.notes()[0].text.find("approach hold: sway from the pose (F = 0.3"), std::string::npos)
      << sm.notes()[0].text;
}

TEST(ApproachHoldTest, AFreshDetectionSteersYawToo) {
  const control::PController ctl{control::ControllerOptions{}};
  DockingStateMachine sm(WithHold(), ctl);  // detect_frames = 3: this detection is still the approach
  Measurement m = Seen(0.0, Vec3(0.95, 0.2, 0.0), 0.9);
  m.H_T_M.linear() = Eigen::AngleAxisd(0.1, Vec3::UnitZ()).toRotationMatrix();
  const DockingCommand c = sm.Update(m, kDt);
  EXPECT_EQ(c.state, DockingState::kApproach);
  EXPECT_TRUE(c.approach_hold);
  const control::AxisVoltages v = ctl.Compute(c.error);
  EXPECT_DOUBLE_EQ(c.voltages.surge_v, sm.options().approach_surge_v);
  EXPECT_DOUBLE_EQ(c.voltages.sway_v, v.sway_v);
  EXPECT_DOUBLE_EQ(c.voltages.yaw_v, v.yaw_v);
  EXPECT_LT(c.voltages.yaw_v, 2.5);  // turns +yaw, as servoing would
  EXPECT_DOUBLE_EQ(c.voltages.heave_v, 2.5);
  ASSERT_EQ(sm.notes().size(), 1u);
  EXPECT_NE(sm.notes()[0].text.find("sway from the pose and yaw"), std::string::npos) << sm.notes()[0].text;
  // the estimator's verdict counts: F >= 0.5 but not detected (e.g. on the search box's edge)
  DockingStateMachine sm2(WithHold(), ctl);
  m.detected = false;
  EXPECT_DOUBLE_EQ(sm2.Update(m, kDt).voltages.yaw_v, 2.5);
}

TEST(ApproachHoldTest, NeverSteersOnAStaleMissingOrNonFinitePose) {
  DockingStateMachine sm(WithHold(), control::PController(control::ControllerOptions{}));
  double t = 0.0;
  Measurement stale = Seen(t, Vec3(0.95, 0.2, 0.0), 0.9);
  stale.age_s = 0.06;  // older than one frame
  Measurement invalid = Seen(t, Vec3(0.95, 0.2, 0.0), 0.9);
  invalid.valid = false;
  Measurement nan_pose = Seen(t, Vec3(0.95, NAN, 0.0), 0.9);
  Measurement nan_fitness = Seen(t, Vec3(0.95, 0.2, 0.0), 0.9);
  nan_fitness.fitness = NAN;
  for (Measurement m : {stale, invalid, nan_pose, nan_fitness, Measurement{}}) {
    m.time_s = t;
    const DockingCommand c = sm.Update(m, kDt);
    t += kDt;
    EXPECT_EQ(c.state, DockingState::kApproach);
    EXPECT_FALSE(c.pose_used);
    EXPECT_FALSE(c.approach_hold);
    EXPECT_DOUBLE_EQ(c.voltages.surge_v, sm.options().approach_surge_v);  // the paper's approach
    EXPECT_DOUBLE_EQ(c.voltages.sway_v, 2.5);
    EXPECT_DOUBLE_EQ(c.voltages.yaw_v, 2.5);
    EXPECT_DOUBLE_EQ(c.voltages.heave_v, 2.5);
  }
  EXPECT_TRUE(sm.notes().empty());
  // a fresh pose after them steers; the next stale one does not
  EXPECT_TRUE(sm.Update(Seen(t, Vec3(0.95, 0.2, 0.0), 0.4), kDt).approach_hold);
  stale.time_s = t + kDt;
  EXPECT_DOUBLE_EQ(sm.Update(stale, kDt).voltages.sway_v, 2.5);
}

TEST(ApproachHoldTest, SteersOnlyFromApproachHoldFitnessOn) {
  DockingOptions o = WithHold();
  o.approach_hold_fitness = 0.2;
  DockingStateMachine sm(o, control::PController(control::ControllerOptions{}));
  EXPECT_FALSE(sm.Update(Seen(0.0, Vec3(1.0, 0.2, 0.0), 0.19), kDt).approach_hold);
  EXPECT_TRUE(sm.Update(Seen(kDt, Vec3(1.0, 0.2, 0.0), 0.2), kDt).approach_hold);
  EXPECT_TRUE(sm.Update(Seen(2 * kDt, Vec3(1.0, 0.2, 0.0), 0.45), kDt).approach_hold);  // not detected, still held
  EXPECT_EQ(sm.state(), DockingState::kApproach);
}

// The second test: F alone is not enough when a sphere of the pose has no colour under it in
// one camera (coloured objects that the pose lays only some spheres on).
TEST(ApproachHoldTest, SteersOnlyWhenEverySphereIsPartlyOnItsColourInBothCameras) {
  DockingOptions o = WithHold();
  ASSERT_DOUBLE_EQ(o.approach_hold_min_cover, 0.03);
  DockingStateMachine sm(o, control::PController(control::ControllerOptions{}));
  double t = 0.0;
  auto held = [&](double fitness, double cover) {
    Measurement m = Seen(t, Vec3(1.0, 0.2, 0.0), fitness);
    m.weakest_sphere_cover = cover;
    t += kDt;
    const DockingCommand c = sm.Update(m, kDt);
    EXPECT_EQ(c.state, DockingState::kApproach);
    if (!c.approach_hold) {
      EXPECT_FALSE(c.pose_used);
      EXPECT_DOUBLE_EQ(c.voltages.sway_v, 2.5);
      EXPECT_DOUBLE_EQ(c.voltages.yaw_v, 2.5);
    }
    return c.approach_hold;
  };
  EXPECT_FALSE(held(0.32, 0.0));  // the distractors' case: F high, one sphere on nothing
  EXPECT_FALSE(held(0.32, 0.02));
  EXPECT_FALSE(held(0.32, static_cast<double>(NAN)));
  EXPECT_TRUE(held(0.32, 0.03));
  EXPECT_TRUE(held(0.25, 0.3));
  EXPECT_FALSE(held(0.15, 1.0));  // the first test still holds
  // With the second test off (0), F alone decides, as before it existed.
  o.approach_hold_min_cover = 0.0;
  DockingStateMachine off(o, control::PController(control::ControllerOptions{}));
  Measurement m = Seen(0.0, Vec3(1.0, 0.2, 0.0), 0.32);
  m.weakest_sphere_cover = 0.0;
  EXPECT_TRUE(off.Update(m, kDt).approach_hold);
  for (const double v : {-0.01, 1.01, static_cast<double>(NAN)}) {
    DockingOptions bad = WithHold();
    bad.approach_hold_min_cover = v;
    EXPECT_THROW(DockingStateMachine(bad, control::PController({})), std::invalid_argument) << v;
  }
}

TEST(ApproachHoldTest, DetectionStillNeedsDetectFramesAndTheHoldStartIsLoggedOncePerApproach) {
  DockingOptions o = WithHold();
  o.safe_hold_s = 0.1;
  o.back_off_s = 0.1;
  o.search_s = 0.0;
  DockingStateMachine sm(o, control::PController(control::ControllerOptions{}));
  double t = 0.0;
  auto step = [&](const Measurement& m) {
    t = m.time_s + kDt;
    return sm.Update(m, kDt);
  };
  for (int k = 0; k < 10; ++k) EXPECT_EQ(step(Seen(t, Vec3(1.0, 0.1, 0), 0.3)).state, DockingState::kApproach);
  EXPECT_EQ(sm.notes().size(), 1u);
  EXPECT_EQ(step(Seen(t, Vec3(0.9, 0.05, 0))).state, DockingState::kApproach);
  EXPECT_EQ(step(Seen(t, Vec3(0.9, 0.05, 0))).state, DockingState::kApproach);
  const DockingCommand c = step(Seen(t, Vec3(0.9, 0.05, 0)));
  EXPECT_EQ(c.state, DockingState::kServoing);
  EXPECT_FALSE(c.approach_hold);
  EXPECT_NE(sm.transitions().back().cause.find("approach hold steered 12 periods"), std::string::npos)
      << sm.transitions().back().cause;
  while (sm.state() != DockingState::kApproach) step(Unseen(t));  // lost, safe, back off
  EXPECT_EQ(sm.notes().size(), 1u);
  step(Seen(t, Vec3(1.0, 0.1, 0), 0.3));
  EXPECT_EQ(sm.notes().size(), 2u);  // the re-approach's hold is logged again
}

// Approach timeout (beyond the paper): an approach that detects nothing stops for good.
TEST_F(DockingTest, AnApproachThatDetectsNothingAbortsAfterTheTimeoutWithZeroThrust) {
  const double limit = sm_.options().approach_timeout_s;
  ASSERT_EQ(limit, 30.0);
  DockingCommand c;
  while (t_ < limit - kDt) {
    c = Step(Unseen(t_));
    ASSERT_EQ(c.state, DockingState::kApproach) << t_;
    ASSERT_LT(c.voltages.surge_v, 2.5) << t_;  // still driving forward
  }
  while (sm_.state() == DockingState::kApproach && t_ < limit + 1.0) c = Step(Unseen(t_));
  EXPECT_EQ(c.state, DockingState::kAborted);
  EXPECT_NEAR(sm_.transitions().back().time_s, limit, kDt + 1e-9);
  EXPECT_TRUE(c.voltages.IsNeutral());
  EXPECT_FALSE(c.pose_used);
  EXPECT_NE(sm_.transitions().back().cause.find("no detection in 30 s of approach"), std::string::npos)
      << sm_.transitions().back().cause;
  for (int k = 0; k < 60; ++k) {  // terminal: the marker appearing does not restart it
    c = Step(Seen(t_, Vec3(0.8, 0.0, -0.067)));
    EXPECT_EQ(c.state, DockingState::kAborted);
    EXPECT_TRUE(c.voltages.IsNeutral());
  }
}

TEST_F(DockingTest, ADetectionJustBeforeTheApproachTimeoutIsServoedOn) {
  while (t_ < sm_.options().approach_timeout_s - 0.1) Step(Unseen(t_));
  EXPECT_EQ(Step(Seen(t_, Vec3(0.9, 0.0, -0.067))).state, DockingState::kServoing);
  for (int k = 0; k < 90; ++k) EXPECT_EQ(Step(Seen(t_, Vec3(0.9, 0.0, -0.067))).state, DockingState::kServoing);
}

TEST_F(DockingTest, TheApproachTimeoutCountsFromEachReapproach) {
  Step(Seen(t_, Vec3(0.6, 0.0, -0.067)));
  while (sm_.state() != DockingState::kApproach) Step(Unseen(t_));  // safe, back-off
  const double reapproach_at = sm_.transitions().back().time_s;
  ASSERT_GT(reapproach_at, 5.0);
  while (sm_.state() == DockingState::kApproach && t_ < reapproach_at + 40.0) Step(Unseen(t_));
  ASSERT_EQ(sm_.state(), DockingState::kAborted);
  EXPECT_NEAR(sm_.transitions().back().time_s - reapproach_at, sm_.options().approach_timeout_s, kDt + 1e-9);
}

TEST(DockingApproachTimeoutTest, CountsFromTheFirstPeriodWhateverTheClock) {
  // A live camera's steady clock or a recording started at a later frame.
  DockingStateMachine sm(DockingOptions{}, control::PController(control::ControllerOptions{}));
  double t = 86400.0;
  EXPECT_EQ(sm.Update(Unseen(t), kDt).state, DockingState::kApproach);
  while (sm.state() == DockingState::kApproach && t < 86400.0 + 40.0) sm.Update(Unseen(t += kDt), kDt);
  ASSERT_EQ(sm.state(), DockingState::kAborted);
  EXPECT_NEAR(sm.transitions().back().time_s - 86400.0, 30.0, kDt + 1e-6);
}

TEST(DockingApproachTimeoutTest, ZeroMeansTheApproachHasNoLimitAsInThePaper) {
  DockingOptions o;
  o.approach_timeout_s = 0.0;
  DockingStateMachine sm(o, control::PController(control::ControllerOptions{}));
  double t = 0.0;
  for (int k = 0; k < 30 * 300; ++k) {
    ASSERT_EQ(sm.Update(Unseen(t), kDt).state, DockingState::kApproach) << t;
    t += kDt;
  }
}

TEST(DockingOptionsTest, InvalidOptionsThrow) {
  DockingOptions o;
  o.docked_x_m = 0.7;
  EXPECT_THROW(DockingStateMachine(o, control::PController({})), std::invalid_argument);
  o = DockingOptions{};
  o.lost_timeout_s = NAN;
  EXPECT_THROW(DockingStateMachine(o, control::PController({})), std::invalid_argument);
  for (const double v : {-1.0, static_cast<double>(NAN), static_cast<double>(INFINITY)}) {
    o = DockingOptions{};
    o.approach_timeout_s = v;
    EXPECT_THROW(DockingStateMachine(o, control::PController({})), std::invalid_argument) << v;
  }
  for (const double v : {-0.1, 2.6, static_cast<double>(NAN)}) {
    o = DockingOptions{};
    o.search_sway_offset_v = v;
    EXPECT_THROW(DockingStateMachine(o, control::PController({})), std::invalid_argument) << v;
    o = DockingOptions{};
    o.search_turned_rad = v < 0.0 ? v : static_cast<double>(NAN);
    EXPECT_THROW(DockingStateMachine(o, control::PController({})), std::invalid_argument) << v;
  }
  for (const double f : {1.5, -1.5, static_cast<double>(NAN)}) {
    o = DockingOptions{};
    o.approach_hold_fitness = f;
    EXPECT_THROW(DockingStateMachine(o, control::PController({})), std::invalid_argument) << f;
  }
}

}  // namespace
}  // namespace stereodock::docking
