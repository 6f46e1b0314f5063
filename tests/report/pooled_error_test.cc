// report::CollectEstimationSamples and PoolEstimationError on hand-made telemetry: the
// percentiles are over the frames of all runs together (not a median of per-run figures),
// the miss rate counts only the frames of the pose-using states that reached the estimator,
// and the per-axis errors are the components in H (yaw wrapped).
#include "stereodock/report/pooled_error.h"

#include <cmath>

#include <gtest/gtest.h>

#include "stereodock/geometry/pose.h"

namespace stereodock::report {
namespace {

using docking::DockingState;
using estimation::FrameCheck;

// A servoing period with a fresh frame whose estimate is off by `offset_H` (m) and `yaw_off` (rad).
sim::TelemetryRow Row(double t_s, const geometry::Vec3& offset_H, double yaw_off = 0.0, double true_yaw = 0.0) {
  sim::TelemetryRow r;
  r.t_s = t_s;
  r.state = DockingState::kServoing;
  r.frame = FrameCheck::kFresh;
  r.estimated = r.detected = r.pose_used = true;
  const geometry::Vec3 p_true(0.6, 0.01, -0.067);
  r.true_H_T_M = geometry::MakeIsometry(geometry::RotationFromRollPitchYaw(0, 0, true_yaw), p_true);
  r.est_H_T_M = geometry::MakeIsometry(geometry::RotationFromRollPitchYaw(0, 0, true_yaw + yaw_off), p_true + offset_H);
  return r;
}

// A run of n frames, each off by `error_m` along x.
std::vector<sim::TelemetryRow> RunOffBy(int n, double error_m) {
  std::vector<sim::TelemetryRow> rows;
  for (int i = 0; i < n; ++i) rows.push_back(Row(i / 30.0, geometry::Vec3(error_m, 0, 0)));
  return rows;
}

TEST(PooledErrorTest, PercentilesAreOverTheFramesOfAllRunsTogether) {
  // 100 frames 1 mm off and 10 frames 10 mm off: the pooled p95 (the 105th of 110 errors) is
  // 10 mm, where the median of the two runs' p95 values would be 5.5 mm.
  const PooledEstimationError p =
      PoolEstimationError({CollectEstimationSamples(RunOffBy(100, 0.001)), CollectEstimationSamples(RunOffBy(10, 0.010))});
  EXPECT_EQ(p.runs, 2);
  EXPECT_EQ(p.frames, 110);
  EXPECT_EQ(p.with_pose, 110);
  EXPECT_EQ(p.missed, 0);
  EXPECT_DOUBLE_EQ(p.miss_rate, 0.0);
  EXPECT_NEAR(p.position_m.median, 0.001, 1e-12);
  EXPECT_NEAR(p.position_m.p95, 0.010, 1e-12);
  EXPECT_NEAR(p.position_m.max, 0.010, 1e-12);
  // With 5 bad frames of 105 (4.8 %) the p95 is 1 mm.
  EXPECT_NEAR(PoolEstimationError({CollectEstimationSamples(RunOffBy(100, 0.001)), CollectEstimationSamples(RunOffBy(5, 0.010))})
                  .position_m.p95,
              0.001, 1e-12);
}

TEST(PooledErrorTest, MissRateCountsFramesOfThePoseUsingStatesThatReachedTheEstimator) {
  std::vector<sim::TelemetryRow> rows = RunOffBy(40, 0.002);
  for (int i = 0; i < 10; ++i) {  // approach: never in the window, detected or not
    rows[i].state = DockingState::kApproach;
    rows[i].detected = i % 2 == 0;
  }
  rows[10].detected = false;               // servoing, fresh, no pose: a miss
  rows[11].detected = false;
  rows[12].state = DockingState::kDocking;  // docking, no pose: a miss
  rows[12].detected = false;
  rows[13].state = DockingState::kDocked;   // docked, with a pose: counts
  rows[14].frame = FrameCheck::kDropped;    // the camera's miss: not in the window
  rows[14].detected = rows[14].estimated = false;
  rows[15].frame = FrameCheck::kFrozen;
  rows[15].detected = false;
  rows[16].state = DockingState::kSafe;     // safe: not a pose-using state
  rows[16].detected = false;
  rows[17].est_H_T_M.translation().x() = NAN;  // an injected NaN pose: no pose
  const EstimationSamples s = CollectEstimationSamples(rows);
  EXPECT_EQ(s.frames, 40 - 10 - 3);  // without the approach, the dropped, frozen and safe periods
  EXPECT_EQ(s.missed, 4);
  EXPECT_EQ(s.position_m.size(), static_cast<std::size_t>(s.frames - s.missed));
  const PooledEstimationError p = PoolEstimationError({s});
  EXPECT_NEAR(p.miss_rate, 4.0 / 27.0, 1e-12);
  EXPECT_NEAR(p.position_m.max, 0.002, 1e-12);
}

TEST(PooledErrorTest, PerAxisErrorsAreTheComponentsInHAndYawWraps) {
  std::vector<sim::TelemetryRow> rows;
  rows.push_back(Row(0.0, geometry::Vec3(0.003, -0.004, 0.0)));
  // Estimated yaw 179°, true -179°: 2° apart, not 358°.
  rows.push_back(Row(1 / 30.0, geometry::Vec3(0.0, 0.0, 0.001), 2.0 * M_PI / 180.0, -179.0 * M_PI / 180.0));
  const PooledEstimationError p = PoolEstimationError({CollectEstimationSamples(rows)});
  EXPECT_NEAR(p.axis[0].max, 0.003, 1e-12);
  EXPECT_NEAR(p.axis[1].max, 0.004, 1e-12);
  EXPECT_NEAR(p.axis[2].max, 0.001, 1e-12);
  EXPECT_NEAR(p.axis[3].max, 2.0 * M_PI / 180.0, 1e-9);
  EXPECT_NEAR(p.position_m.max, 0.005, 1e-12);  // |(3, -4, 0)| mm
}

TEST(PooledErrorTest, NoFrameGivesNoFigures) {
  const PooledEstimationError p = PoolEstimationError({});
  EXPECT_EQ(p.frames, 0);
  EXPECT_TRUE(std::isnan(p.miss_rate));
  EXPECT_TRUE(std::isnan(p.position_m.median));
  EXPECT_TRUE(std::isnan(p.position_m.p95));
}

}  // namespace
}  // namespace stereodock::report
