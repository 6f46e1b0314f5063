// The docking loop on recorded images: a replay of the simulator's own images decides
// exactly as the simulator did (same estimator, state machine and controller), and bad
// frames (missing, mis-sized, stale) never lead to thrust on a pose.
#include "stereodock/runtime/camera_loop.h"

#include <chrono>
#include <vector>

#include <gtest/gtest.h>

#include "tests/sim/closed_loop_util.h"

namespace stereodock::runtime {
namespace {

using sim::testing_util::Load;

// The loop's options from a scenario, as `stereodock run --scenario` builds them.
CameraLoopOptions OptionsOf(const sim::Scenario& s) {
  CameraLoopOptions o;
  o.pipeline = sim::PipelineOptionsOf(s);
  o.period_s = s.control_period_s;
  return o;
}

struct Recorded {
  std::vector<sim::TelemetryRow> rows;
  std::vector<io::StereoFrame> frames;
};

// Runs the simulator and keeps every period's images, as `simulate --record` writes them.
Recorded Record(const sim::Scenario& s) {
  sim::ClosedLoop loop(s, geometry::StereoRig::Default());
  Recorded r;
  while (!loop.Finished()) {
    r.rows.push_back(loop.Step());
    io::StereoFrame f;
    f.index = static_cast<long>(r.frames.size());
    f.t_s = static_cast<double>(f.index) * (1.0 / 30.0);
    f.left = loop.last_images().image[0].clone();
    f.right = loop.last_images().image[1].clone();
    r.frames.push_back(f);
  }
  return r;
}

// Property over every period of three runs (regulation with a push, a docking start with
// dropped frames, the blob estimator): replaying the images gives the same frame check,
// estimate, state, setpoint, error and voltages bit for bit. Both loops run the one
// pipeline::DockingStep; this shows that what each feeds it (images, times, periods, ages)
// is the same, so the code on camera images is the code the simulator tests.
TEST(CameraLoopTest, ReplayOfTheSimulatorsImagesDecidesExactlyAsItDid) {
  sim::Scenario a = Load("regulate-push-y");
  a.duration_s = 4.0;
  sim::Scenario b = Load("dock-front-drops");
  b.duration_s = 7.0;
  sim::Scenario c = Load("dock-front-blob");
  c.duration_s = 3.0;
  for (const sim::Scenario& s : {a, b, c}) {
    const Recorded rec = Record(s);
    CameraLoop loop(geometry::StereoRig::Default(), s.world.marker, OptionsOf(s));
    int used = 0, dropped = 0;
    for (std::size_t k = 0; k < rec.frames.size(); ++k) {
      const sim::TelemetryRow& want = rec.rows[k];
      const pipeline::FrameRow& got = loop.Process(rec.frames[k]);
      ASSERT_EQ(got.frame, want.frame) << s.name << " period " << k;
      ASSERT_EQ(got.state, want.state) << s.name << " period " << k;
      ASSERT_EQ(got.pose_used, want.pose_used) << s.name << " period " << k;
      ASSERT_EQ(got.estimated, want.estimated) << s.name << " period " << k;
      if (got.estimated) {
        ASSERT_EQ(got.fitness, want.fitness) << s.name << " period " << k;
        ASSERT_EQ(got.est_H_T_M.matrix(), want.est_H_T_M.matrix()) << s.name << " period " << k;
      }
      ASSERT_EQ(got.age_s, want.age_s) << s.name << " period " << k;
      ASSERT_EQ(got.setpoint.x_m, want.setpoint.x_m) << s.name << " period " << k;
      if (got.pose_used) {
        ASSERT_EQ(got.error.y_m, want.error.y_m) << s.name << " period " << k;
        ASSERT_EQ(got.error.yaw_rad, want.error.yaw_rad) << s.name << " period " << k;
      }
      ASSERT_EQ(got.axis_v.surge_v, want.axis_v.surge_v) << s.name << " period " << k;
      ASSERT_EQ(got.axis_v.sway_v, want.axis_v.sway_v) << s.name << " period " << k;
      ASSERT_EQ(got.axis_v.yaw_v, want.axis_v.yaw_v) << s.name << " period " << k;
      ASSERT_EQ(got.axis_v.heave_v, want.axis_v.heave_v) << s.name << " period " << k;
      used += got.pose_used;
      dropped += got.frame == estimation::FrameCheck::kDropped;
    }
    EXPECT_GT(used, s.name == "dock-front-blob" ? 10 : 30) << s.name << ": the runs must use poses";
    if (s.name == "dock-front-drops") {
      EXPECT_GT(dropped, 5) << "the drops scenario must drop frames";
    }
  }
}

// Frames for the fault tests: the simulator's regulation images, 2 s of them.
const Recorded& Regulation() {
  static const Recorded r = [] {
    sim::Scenario s = Load("regulate");
    s.duration_s = 2.0;
    return Record(s);
  }();
  return r;
}

// A camera that stops delivering (empty images), mis-sized images and a live frame whose
// capture lies a second in the past: never a pose used, and after the lost timeout the
// state machine is in its safe state (or further along its recovery), not servoing.
TEST(CameraLoopTest, BadFramesNeverDriveOnAPoseAndLeadToTheSafeState) {
  const Recorded& rec = Regulation();
  const sim::Scenario s = Load("regulate");
  for (int fault = 0; fault < 3; ++fault) {
    CameraLoopOptions o = OptionsOf(s);
    o.live = fault == 2;
    CameraLoop loop(geometry::StereoRig::Default(), s.world.marker, o);
    const double now = std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
    bool was_servoing = false;
    docking::DockingState last = docking::DockingState::kApproach;
    for (std::size_t k = 0; k < rec.frames.size(); ++k) {
      io::StereoFrame f = rec.frames[k];
      if (fault == 2) f.t_s = now - 100.0 + f.t_s;  // live, captured long ago: every pose stale
      const bool bad = k >= 20;
      if (bad && fault == 0) f.right.release();
      if (bad && fault == 1) f.left = f.left(cv::Rect(0, 0, 320, 240)).clone();
      const pipeline::FrameRow& r = loop.Process(f);
      if (k == 19) was_servoing = r.state == docking::DockingState::kServoing;
      if (bad || fault == 2) {
        EXPECT_FALSE(r.pose_used) << "fault " << fault << " frame " << k;
        EXPECT_TRUE(r.axis_v.IsNeutral() || r.state != docking::DockingState::kServoing)
            << "fault " << fault << " frame " << k;
      }
      if (bad && fault == 0) {
        EXPECT_EQ(r.frame, estimation::FrameCheck::kDropped);
      }
      if (bad && fault == 1) {
        EXPECT_FALSE(r.estimated);
        EXPECT_FALSE(r.problem.empty()) << "the estimator's reason is kept";
      }
      last = r.state;
    }
    if (fault < 2) {
      EXPECT_TRUE(was_servoing) << "fault " << fault << ": the good frames must reach servoing";
      EXPECT_NE(last, docking::DockingState::kServoing) << "fault " << fault;
      EXPECT_NE(last, docking::DockingState::kApproach) << "fault " << fault << ": the lost timeout must act";
    } else {
      EXPECT_EQ(last, docking::DockingState::kApproach) << "stale poses never confirm a detection";
    }
  }
}

TEST(CameraLoopTest, InvalidOptionsThrow) {
  const sim::Scenario s = Load("regulate");
  CameraLoopOptions o = OptionsOf(s);
  o.period_s = 0.0;
  EXPECT_THROW(CameraLoop(geometry::StereoRig::Default(), s.world.marker, o), std::invalid_argument);
  o = OptionsOf(s);
  o.pipeline.estimator.latency_s = -1.0;
  EXPECT_THROW(CameraLoop(geometry::StereoRig::Default(), s.world.marker, o), std::invalid_argument);
}

}  // namespace
}  // namespace stereodock::runtime
