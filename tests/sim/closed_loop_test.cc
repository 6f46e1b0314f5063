// Closed-loop tests: whole scenarios run headless (shortened where that keeps the suite
// fast) and their outcomes asserted — regulation, push recovery, the three docking starts,
// the lost-marker safety branch, the retry after leaving the tolerance, camera faults.
#include "stereodock/sim/closed_loop.h"

#include <array>
#include <cmath>
#include <cstdio>

#include <random>

#include <gtest/gtest.h>

#include "stereodock/vision/hue_masks.h"

#include "tests/sim/closed_loop_util.h"
#include "tests/test_util.h"

namespace stereodock::sim {
namespace {

using testing_util::Load;
using testing_util::RunResult;
using testing_util::RunScenario;

// Largest |true error| on axis a (0 x, 1 y, 2 z, 3 yaw) over rows in [t0, t1).
double MaxError(const RunResult& r, int a, double t0, double t1) {
  double m = 0.0;
  for (const auto& row : r.rows) {
    if (row.t_s < t0 || row.t_s >= t1) continue;
    const double e[4] = {row.true_error.x_m, row.true_error.y_m, row.true_error.z_m, row.true_error.yaw_rad};
    m = std::max(m, std::abs(e[a]));
  }
  return m;
}

// RMS of the true error on axis a over rows in [t0, t1).
double RmsError(const RunResult& r, int a, double t0, double t1) {
  double s2 = 0.0;
  int n = 0;
  for (const auto& row : r.rows) {
    if (row.t_s < t0 || row.t_s >= t1) continue;
    const double e[4] = {row.true_error.x_m, row.true_error.y_m, row.true_error.z_m, row.true_error.yaw_rad};
    s2 += e[a] * e[a];
    ++n;
  }
  return n > 0 ? std::sqrt(s2 / n) : 0.0;
}

TEST(ClosedLoopTest, RegulationHoldsTheServoingPoseWithinTwentyMillimetres) {
  Scenario s = Load("regulate");
  s.duration_s = 40.0;
  const RunResult r = RunScenario(s);
  EXPECT_EQ(r.outcome, Outcome::kCompleted);
  EXPECT_EQ(r.summary.lost_marker_s, 0.0);
  // settled after 15 s: within the docking tolerance in y and z, and close in x and yaw. The
  // paper's on/off sway law (paper eq. (2), docs/control.md) cycles at the tolerance's edge in y: max |e_y| after
  // 15 s was 19.3-20.7 mm over seeds 1-6 of `regulate` (20.7 mm for this seed 1), its RMS
  // 13-14 mm; the pd law below halves it.
  EXPECT_LE(MaxError(r, 1, 15.0, 40.0), 0.021);
  EXPECT_LE(RmsError(r, 1, 15.0, 40.0), 0.015);
  EXPECT_LE(MaxError(r, 2, 15.0, 40.0), 0.020);
  EXPECT_LE(MaxError(r, 0, 15.0, 40.0), 0.020);
  EXPECT_LE(MaxError(r, 3, 15.0, 40.0), 2.0 * M_PI / 180);
  EXPECT_EQ(r.summary.thrust_on_stale_pose, 0);
  // the state machine never docks in regulate mode
  for (const auto& row : r.rows) EXPECT_NE(row.state, docking::DockingState::kDocking);
}

// Beyond the paper: the damped sway law (controller.sway_law: pd, docs/control.md) holds
// y within half the docking tolerance, where the paper's on/off law cycles at about ±20 mm
// (19.4 mm max after 10 s with the same seed when this test was written).
TEST(ClosedLoopTest, SwayPdHoldsRegulationWithinTenMillimetres) {
  if (testing::Sanitized()) GTEST_SKIP() << "a 30 s regulation: Release only";
  Scenario s = Load("regulate");
  s.duration_s = 30.0;
  s.controller.sway_law = control::SwayLaw::kPd;
  const RunResult r = RunScenario(s);
  EXPECT_EQ(r.outcome, Outcome::kCompleted);
  EXPECT_LE(MaxError(r, 1, 10.0, 30.0), 0.010);
  EXPECT_LE(MaxError(r, 2, 10.0, 30.0), 0.020);
  EXPECT_EQ(r.summary.thrust_on_stale_pose, 0);
}

class PushTest : public ::testing::TestWithParam<const char*> {};

TEST_P(PushTest, EachPushIsRecovered) {
  if (testing::Sanitized() && std::string(GetParam()) != "y") GTEST_SKIP() << "one axis under the sanitizers";
  Scenario s = Load(std::string("regulate-push-") + GetParam());
  // one push at 15 s (after settling), 35 s in all
  s.disturbances.pushes.resize(1);
  s.disturbances.pushes[0].start_s = 15.0;
  s.duration_s = 40.0;
  const RunResult r = RunScenario(s);
  ASSERT_EQ(r.summary.pushes.size(), 1u);
  const auto& p = r.summary.pushes[0];
  std::printf("push %s: peak %.1f %s, recovered %d after %.1f s\n", p.axis.c_str(),
              p.axis == "yaw" ? p.peak_error * 180 / M_PI : 1000 * p.peak_error, p.axis == "yaw" ? "deg" : "mm",
              p.recovered, p.recovery_s);
  // the push really displaced the vehicle (paper: 150-200 mm, 15°)
  if (p.axis == "yaw") {
    EXPECT_GT(p.peak_error, 8.0 * M_PI / 180);
  } else {
    EXPECT_GT(p.peak_error, 0.080);
  }
  EXPECT_TRUE(p.recovered);
  EXPECT_LT(p.recovery_s, 20.0);
  EXPECT_EQ(r.summary.thrust_on_stale_pose, 0);
}

INSTANTIATE_TEST_SUITE_P(Axes, PushTest, ::testing::Values("x", "y", "z", "yaw"));

class DockingStartTest : public ::testing::TestWithParam<const char*> {};

TEST_P(DockingStartTest, Docks) {
  if (testing::Sanitized() && std::string(GetParam()) != "dock-front") GTEST_SKIP() << "one start under the sanitizers";
  Scenario s = Load(GetParam());
  s.duration_s = 90.0;
  s.stop_after_docked_s = 2.0;
  const RunResult r = RunScenario(s);
  EXPECT_EQ(r.outcome, Outcome::kDocked);
  EXPECT_GT(r.summary.time_to_dock_s, 0.0);
  EXPECT_LT(r.summary.time_to_dock_s, 80.0);  // paper: under 80 s by visual servoing
  EXPECT_TRUE(r.rows.back().rod.docked);
  EXPECT_EQ(r.summary.thrust_on_stale_pose, 0);
  // the sequence A -> B -> C -> D happened
  EXPECT_TRUE(r.Has("transition", "approach -> servoing"));
  EXPECT_TRUE(r.Has("transition", "docking -> docked"));
}

INSTANTIATE_TEST_SUITE_P(PaperStarts, DockingStartTest, ::testing::Values("dock-front", "dock-left", "dock-right"));

TEST(ClosedLoopTest, LostMarkerGoesSafeWithoutThrustOnStalePosesAndRecovers) {
  Scenario s = Load("dock-front-lost");
  s.duration_s = 100.0;
  s.stop_after_docked_s = 1.0;
  const RunResult r = RunScenario(s);
  EXPECT_TRUE(r.Has("transition", "-> safe"));
  EXPECT_TRUE(r.Has("transition", "safe -> "));
  EXPECT_EQ(r.summary.thrust_on_stale_pose, 0);
  // while the marker is hidden, no period computes thrust from a pose
  for (const auto& row : r.rows) {
    if (!row.detected && (row.state == docking::DockingState::kServoing ||
                          row.state == docking::DockingState::kDocking || row.state == docking::DockingState::kSafe)) {
      EXPECT_FALSE(row.pose_used) << row.t_s;
      EXPECT_TRUE(row.axis_v.IsNeutral()) << row.t_s;
    }
  }
  EXPECT_GT(r.summary.lost_marker_s, 3.0);
  EXPECT_EQ(r.outcome, Outcome::kDocked);
}

TEST(ClosedLoopTest, LeavingTheToleranceSuspendsDockingAndTheRetryDocks) {
  // A sideways push while docking: the errors leave ±20 mm, docking is suspended, the
  // vehicle retreats towards the servoing pose, and docks on the next attempt.
  if (testing::Sanitized()) GTEST_SKIP() << "two full dockings: Release only";
  Scenario s = Load("dock-front");
  s.duration_s = 100.0;
  s.stop_after_docked_s = 1.0;
  const RunResult first = RunScenario(s);
  double docking_at = -1.0;
  for (const auto& e : first.events)
    if (e.kind == "transition" && e.text.find("-> docking") != std::string::npos) docking_at = e.t_s;
  ASSERT_GT(docking_at, 0.0);
  s.disturbances.pushes = {PushParams::Linear(PushAxis::kY, PushFrame::kWorld, docking_at + 1.0, 0.10, 1.5)};
  const RunResult r = RunScenario(s);
  EXPECT_TRUE(r.Has("transition", "docking suspended"));
  EXPECT_GE(r.summary.docking_attempts, 2);
  EXPECT_EQ(r.outcome, Outcome::kDocked);
}

TEST(ClosedLoopTest, DroppedAndFrozenFramesNeverDriveThrust) {
  Scenario s = Load("dock-front-drops");
  s.duration_s = 100.0;
  s.stop_after_docked_s = 1.0;
  const RunResult r = RunScenario(s);
  int frozen = 0, dropped = 0;
  for (const auto& row : r.rows) {
    if (row.frame == estimation::FrameCheck::kFrozen) ++frozen;
    if (row.frame == estimation::FrameCheck::kDropped) ++dropped;
    if (row.frame != estimation::FrameCheck::kFresh) {
      EXPECT_FALSE(row.estimated) << row.t_s;
      EXPECT_FALSE(row.pose_used) << row.t_s;
    }
  }
  EXPECT_GT(frozen, 30);   // 2 s of a frozen left camera
  EXPECT_GT(dropped, 40);  // 10 % random + a 1 s burst
  EXPECT_EQ(r.summary.thrust_on_stale_pose, 0);
  EXPECT_EQ(r.outcome, Outcome::kDocked);
}

TEST(ClosedLoopTest, TheBlobBaselineEstimatorAlsoDocksFromTheFront) {
  // The same loop with the classical estimator selected in the scenario (estimator.kind).
  if (testing::Sanitized()) GTEST_SKIP() << "a full docking: Release only";
  const Scenario s = Load("dock-front-blob");
  ASSERT_EQ(s.estimator.kind, estimation::EstimatorKind::kBlob);
  const RunResult r = RunScenario(s);
  EXPECT_EQ(r.outcome, Outcome::kDocked);
  EXPECT_EQ(r.summary.thrust_on_stale_pose, 0);
  for (const auto& row : r.rows) EXPECT_EQ(row.generations, 0);  // no GA ran
}

// Two runs wrote the same telemetry, row for row, except the estimator's wall time.
void ExpectSameTelemetry(const RunResult& a, const RunResult& b) {
  ASSERT_EQ(a.rows.size(), b.rows.size());
  for (std::size_t i = 0; i < a.rows.size(); ++i) {
    TelemetryRow x = a.rows[i], y = b.rows[i];
    x.estimator_ms = y.estimator_ms = 0.0;
    ASSERT_EQ(FormatCsvRow(x), FormatCsvRow(y)) << "period " << i;
  }
}

// Beyond the paper (docking.approach_hold, docs/control.md): under 0.05 m/s of side current
// (stress/current-0.05-hold, pd sway law, seed 1) the paper's approach arrives drifting, loses
// the marker in servoing and does not dock in 45 s; with the approach hold steering sway (and
// yaw, on detections) from the poses of the approach the marker stays in view and the run
// docks (28.1 s after the first detection at cf85f9e). Same seed, same damped sway law: the
// hold is the only difference. This test used 0.04 m/s until the refinement turned poses by
// a sphere's visible outline (docs/occlusion.md): at 0.04 m/s the paper's approach now keeps
// the marker in view too. 45 s instead of 150 s.
TEST(ClosedLoopTest, ApproachHoldKeepsTheMarkerInViewAgainstACurrentThatCarriesItOutOtherwise) {
  if (testing::Sanitized()) GTEST_SKIP() << "two 45 s runs: Release only";
  Scenario s = Load("stress/current-0.05-hold");
  ASSERT_TRUE(s.docking.approach_hold);
  s.duration_s = 45.0;
  s.stop_after_docked_s = 1.0;
  const RunResult held = RunScenario(s);
  EXPECT_EQ(held.outcome, Outcome::kDocked);
  EXPECT_TRUE(held.Has("hold", "approach hold"));
  EXPECT_LT(held.When("hold", "approach hold"), held.When("transition", "approach -> servoing"));
  EXPECT_FALSE(held.Has("transition", "servoing -> safe"));
  EXPECT_LT(held.summary.lost_marker_s, 0.5);
  EXPECT_EQ(held.summary.thrust_on_stale_pose, 0);

  s.docking.approach_hold = false;
  const RunResult paper = RunScenario(s);
  EXPECT_FALSE(paper.Has("hold", ""));
  EXPECT_TRUE(paper.Has("transition", "servoing -> safe"));  // the marker left the view
  EXPECT_GT(paper.summary.lost_marker_s, 1.0);
  if (paper.outcome == Outcome::kDocked) {
    EXPECT_TRUE(paper.Has("transition", "marker found by the search"));
    EXPECT_GT(paper.summary.time_to_dock_s, held.summary.time_to_dock_s + 1.0);
  }
  EXPECT_EQ(paper.summary.thrust_on_stale_pose, 0);
}

TEST(ClosedLoopTest, SameSeedSameRun) {
  Scenario s = Load("regulate");
  s.duration_s = 3.0;
  ExpectSameTelemetry(RunScenario(s), RunScenario(s));
}

// The same with a dense curtain of bubbles, some of them straddling the image edges: the
// rendered effects must not make a run depend on what happened to be in memory (a bubble
// whose centre lay outside the image once read past the renderer's copy of its pixels).
TEST(ClosedLoopTest, SameSeedSameRunThroughBubbles) {
  Scenario s = Load("dock-front-bubbles");
  ASSERT_EQ(s.image_disturbances.bubbles.size(), 1u);
  s.image_disturbances.bubbles[0].when = {0.0, 2.5};
  s.image_disturbances.bubbles[0].rate_per_s = 120.0;
  s.duration_s = 2.5;
  ExpectSameTelemetry(RunScenario(s), RunScenario(s));
}

// An occluder hides its sphere as seen from where the cameras are now, frame after frame:
// a wholly hidden red sphere leaves (almost) no red pixels in either image wherever the
// vehicle is, while the other spheres stay in view.
TEST(ClosedLoopTest, OccluderHidesItsSphereFromBothCamerasWhereverTheVehicleIs) {
  const Scenario base = Load("regulate");
  const auto& marker = base.world.marker;
  int red = -1;
  for (int i = 0; i < marker.size(); ++i) {
    if (marker.spheres[i].name == "red") red = i;
  }
  ASSERT_GE(red, 0);
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 8; ++k) {
    Scenario s = base;
    ImageDisturbanceParams::Occluder occ;
    occ.when = {0.0, 100.0};
    occ.sphere = "red";
    occ.fraction = 1.0;
    s.image_disturbances.occluders = {occ};
    // Around the servoing start: up to ±15 cm in x, ±6 cm in y, ±3 cm in z, ±5° of yaw.
    const geometry::Vec3 dp(0.15 * u(rng), 0.06 * u(rng), 0.03 * u(rng));
    s.start_W_T_H = geometry::MakeIsometry(geometry::RotationFromRollPitchYaw(0, 0, 0.087 * u(rng)) * base.start_W_T_H.linear(),
                                           base.start_W_T_H.translation() + dp);
    ClosedLoop loop(s, geometry::StereoRig::Default());
    vision::HueMasker masker(marker);
    for (int p = 0; p < 3; ++p) loop.Step();
    if (k == 0) {
      // The estimate rests on the two visible spheres (telemetry `spheres_used`), never on red.
      int partial = 0;
      for (int p = 0; p < 60; ++p) {
        const TelemetryRow& row = loop.Step();
        EXPECT_EQ(row.spheres_used & (1u << red), 0u) << "period " << p;
        partial += row.refined && row.spheres_used == (7u & ~(1u << red));
      }
      EXPECT_GT(partial, 15);  // 27 of 60 at this commit (cold start, then tracking)
    }
    for (int c = 0; c < 2; ++c) {
      vision::CodeImage code;
      masker.Compute(loop.last_images().image[c], &code);
      int count[3] = {0, 0, 0};
      for (int y = 0; y < code.rows; ++y) {
        const std::uint8_t* row = code.ptr<std::uint8_t>(y);
        for (int x = 0; x < code.cols; ++x) {
          for (int i = 0; i < 3; ++i) count[i] += (row[x] >> i) & 1;
        }
      }
      for (int i = 0; i < 3; ++i) {
        if (i == red) {
          EXPECT_LT(count[i], 20) << "pose " << k << ", camera " << c << ": red pixels left";
        } else {
          EXPECT_GT(count[i], 300) << "pose " << k << ", camera " << c << ": sphere " << i << " hidden too";
        }
      }
    }
  }
}

// Scenario distractors (disturbances.distractors): a 20 mm ball of each marker sphere's colour
// at `at` (pool frame W), in view for the whole run.
void AddBallOfEachSpheresColour(Scenario* s, const std::array<geometry::Vec3, 3>& at) {
  for (int i = 0; i < s->world.marker.size(); ++i) {
    ImageDisturbanceParams::Distractor d;
    d.when = {0.0, 100.0};
    d.colour = s->world.marker.spheres[i].name;
    d.hue_deg = s->world.marker.spheres[i].hue_deg;
    d.radius_m = 0.02;
    d.center_W = at[static_cast<std::size_t>(i)];
    s->image_disturbances.distractors.push_back(d);
  }
}

// Scenario distractors (disturbances.distractors): coloured balls with the marker spheres'
// look, seen by both cameras through the same hue masks as the sphere each imitates.
TEST(ClosedLoopTest, DistractorsAppearInBothCamerasInTheirSpheresHueMask) {
  const Scenario base = Load("regulate");
  auto counts = [&](const Scenario& s) {
    ClosedLoop loop(s, geometry::StereoRig::Default());
    loop.Step();
    vision::HueMasker masker(s.world.marker);
    std::array<std::array<int, 3>, 2> n{};
    for (int c = 0; c < 2; ++c) {
      vision::CodeImage code;
      masker.Compute(loop.last_images().image[c], &code);
      for (int y = 0; y < code.rows; ++y)
        for (int x = 0; x < code.cols; ++x)
          for (int i = 0; i < 3; ++i) n[c][i] += (code.ptr<std::uint8_t>(y)[x] >> i) & 1;
    }
    return n;
  };
  Scenario s = base;
  // Where scenarios/dock-front-distractors.yaml puts them: beside the marker, clear of the
  // docking block, in view of both cameras from the servoing pose.
  AddBallOfEachSpheresColour(&s, {{{1.25, 0.22, 0.30}, {1.25, -0.24, 0.36}, {1.25, 0.05, 0.15}}});
  const auto without = counts(base), with = counts(s);
  for (int c = 0; c < 2; ++c)
    for (int i = 0; i < 3; ++i) {
      EXPECT_GT(with[c][i] - without[c][i], 300) << "camera " << c << ", sphere " << i;
    }
}

TEST(ClosedLoopTest, DocksWithABallOfEachSpheresColourBesideTheMarker) {
  if (testing::Sanitized()) GTEST_SKIP() << "a full docking: Release only";
  const RunResult r = RunScenario(Load("dock-front-distractors"));
  EXPECT_EQ(r.outcome, Outcome::kDocked);
  EXPECT_TRUE(r.Has("disturbance", "distractor (red"));
  EXPECT_LT(r.summary.time_to_dock_s, 15.0);
  EXPECT_EQ(r.summary.thrust_on_stale_pose, 0);
}

// The approach hold against coloured balls without the marker (suites/check-hold-threshold.yaml's
// distractor rows): the vehicle turned away from the station (yaw 180°) with a ball of each
// sphere's colour 1.05 m ahead, not in the marker's layout. The best pose reaches F ≈ 0.32, above
// the hold's 0.2, but one of its spheres always lies on nothing in a camera, so the second test
// (every sphere partly on its colour in both cameras) keeps the hold off. Without that test the
// hold steers most of the run on the balls. 6 s of each.
TEST(ClosedLoopTest, ApproachHoldDoesNotSteerOnColouredBallsWithoutTheMarker) {
  if (testing::Sanitized()) GTEST_SKIP() << "two 6 s closed-loop runs: Release only";
  Scenario s = Load("dock-front");
  s.duration_s = 6.0;
  s.start_W_T_H = s.start_W_T_H * geometry::MakeIsometry(geometry::RotationFromRollPitchYaw(0, 0, M_PI), geometry::Vec3::Zero());
  s.docking.approach_hold = true;
  AddBallOfEachSpheresColour(&s, {{{-1.2, 0.22, 0.35}, {-1.2, -0.24, 0.45}, {-1.2, 0.05, 0.25}}});
  auto held = [](const RunResult& r, int* high_f) {
    int n = 0;
    *high_f = 0;
    for (const auto& row : r.rows) {
      EXPECT_EQ(row.state, docking::DockingState::kApproach) << row.t_s;
      *high_f += row.estimated && row.fitness >= 0.2;
      n += row.pose_used;
    }
    return n;
  };
  int high_f = 0;
  const RunResult r = RunScenario(s);
  EXPECT_EQ(held(r, &high_f), 0);
  EXPECT_GT(high_f, 100);  // F alone would have let the hold steer
  EXPECT_FALSE(r.Has("hold", "approach hold"));

  s.docking.approach_hold_min_cover = 0.0;  // F alone decides
  EXPECT_GT(held(RunScenario(s), &high_f), 100);
}

}  // namespace
}  // namespace stereodock::sim
