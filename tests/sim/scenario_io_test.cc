// Scenario files: every shipped scenario loads and round-trips through the resolved-scenario
// writer; each kind of bad file fails with the file and the field named.
#include "stereodock/sim/scenario_io.h"

#include <cmath>
#include <filesystem>
#include <vector>

#include <gtest/gtest.h>

#include "stereodock/common/errors.h"
#include "stereodock/io/file_util.h"
#include "stereodock/sim/scenario_fields.h"
#include "stereodock_source_dir.h"

namespace stereodock::sim {
namespace {

const std::string kData = STEREODOCK_TEST_DATA_DIR "/scenarios/";

void ExpectError(const std::string& file, const std::string& field, const std::string& reason_part) {
  try {
    LoadScenario(kData + file);
    FAIL() << file << " loaded";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), kData + file);
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_NE(e.reason().find(reason_part), std::string::npos) << e.what();
  }
}

TEST(ScenarioIoTest, ShippedScenariosLoadAndRoundTrip) {
  int n = 0;
  std::vector<std::filesystem::path> files;
  for (const char* dir : {STEREODOCK_SOURCE_DIR "/scenarios", STEREODOCK_SOURCE_DIR "/scenarios/stress"})
    for (const auto& entry : std::filesystem::directory_iterator(dir)) files.push_back(entry.path());
  for (const auto& path : files) {
    const std::filesystem::directory_entry entry(path);
    if (entry.path().extension() != ".yaml") continue;
    ++n;
    const sim::Scenario s = LoadScenario(entry.path().string());
    EXPECT_EQ(s.name + ".yaml", entry.path().filename().string());
    const sim::Scenario back = ParseScenario(FormatScenario(s), "resolved");
    EXPECT_EQ(FormatScenario(back), FormatScenario(s)) << entry.path();
    EXPECT_LT((back.start_W_T_H.matrix() - s.start_W_T_H.matrix()).norm(), 1e-9);
    EXPECT_EQ(back.disturbances.pushes.size(), s.disturbances.pushes.size());
    std::string why;
    EXPECT_TRUE(params::CheckFields(ScenarioFields(), s, &why)) << entry.path() << ": " << why;
  }
  EXPECT_GE(n, 8 + 6);  // the paper's scenarios, the disturbed ones and the stress suite
}

// The resolved scenario names the vehicle preset it started from, and reloading it gives
// the same vehicle for every preset.
TEST(ScenarioIoTest, ResolvedScenarioKeepsTheVehiclePreset) {
  for (const std::string preset : {"tethered_box_rov", "bluerov2_scaled", "bluerov2_heavy_scaled"}) {
    const std::string text = "name: p\nmode: regulate\nduration_s: 1\nstart: {position_m: [0.3, 0.0, 0.42], yaw_deg: 0}\n"
                             "vehicle: {preset: " + preset + "}\n";
    const sim::Scenario s = ParseScenario(text, "inline");
    EXPECT_EQ(s.vehicle_preset, preset);
    const std::string resolved = FormatScenario(s);
    EXPECT_NE(resolved.find("preset: " + preset), std::string::npos) << resolved;
    const sim::Scenario back = ParseScenario(resolved, "resolved");
    EXPECT_EQ(back.vehicle_preset, preset);
    EXPECT_EQ(back.vehicle.added_mass, s.vehicle.added_mass) << preset;
    EXPECT_EQ(back.vehicle.linear_damping, s.vehicle.linear_damping) << preset;
    EXPECT_EQ(back.vehicle.quadratic_damping, s.vehicle.quadratic_damping) << preset;
    EXPECT_EQ(back.vehicle.mass_kg, s.vehicle.mass_kg) << preset;
  }
}

TEST(ScenarioIoTest, UnknownKeyIsNamed) { ExpectError("unknown_key.yaml", "estimator.populaton", "unknown key"); }
TEST(ScenarioIoTest, WrongTypeIsNamed) { ExpectError("wrong_type.yaml", "controller.kp_surge_v_per_m", "must be a number"); }
TEST(ScenarioIoTest, NegativeDurationIsNamed) {
  ExpectError("negative_duration.yaml", "disturbances.pushes[0].duration_s", "positive");
}
TEST(ScenarioIoTest, StartOutsideThePoolIsNamed) { ExpectError("start_outside_pool.yaml", "start.position_m", "outside the pool"); }
TEST(ScenarioIoTest, MalformedYamlGivesTheLine) { ExpectError("malformed.yaml", "", "line"); }
TEST(ScenarioIoTest, UnknownSphereIsNamed) { ExpectError("unknown_sphere.yaml", "disturbances.occluders[0].sphere", "purple"); }
TEST(ScenarioIoTest, BothBudgetsAreRejected) { ExpectError("both_budgets.yaml", "estimator.budget_ms", "either"); }
TEST(ScenarioIoTest, LatencyBeyondThePoseAgeLimitIsNamed) {
  ExpectError("latency_too_old.yaml", "estimator.latency_ms", "max_pose_age");
}
TEST(ScenarioIoTest, SearchBearingOutOfRangeIsNamed) {
  ExpectError("search_bearing_out_of_range.yaml", "docking.search_bearing_deg", "");
}
TEST(ScenarioIoTest, ApproachHoldThatIsNotABoolIsNamed) {
  ExpectError("approach_hold_not_bool.yaml", "docking.approach_hold", "true or false");
}
TEST(ScenarioIoTest, ApproachHoldFitnessOutOfRangeIsNamed) {
  ExpectError("approach_hold_fitness_out_of_range.yaml", "docking.approach_hold_fitness", "-1..1");
}
TEST(ScenarioIoTest, ApproachHoldMinCoverOutOfRangeIsNamed) {
  ExpectError("approach_hold_min_cover_out_of_range.yaml", "docking.approach_hold_min_cover", "0..1");
}
TEST(ScenarioIoTest, NegativeApproachTimeoutIsNamed) {
  ExpectError("approach_timeout_negative.yaml", "docking.approach_timeout_s", "");
}
TEST(ScenarioIoTest, NegativeNanWindowIsNamed) { ExpectError("nan_window_bad.yaml", "faults.nan_pose[0].duration_s", "positive"); }
TEST(ScenarioIoTest, MissingFileIsNamed) {
  try {
    LoadScenario(kData + "nope.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), kData + "nope.yaml");
  }
}

// The reader's ranges are the renderer's: a noise σ the renderer cannot make is named by
// the reader (it was an "internal error" from the renderer's options before).
TEST(ScenarioIoTest, NoiseBeyondTheRenderersRangeIsNamed) {
  const std::string path = STEREODOCK_SOURCE_DIR "/scenarios/stress/noise-32.yaml";
  std::string text = io::ReadFileBytes(path);
  const std::size_t at = text.find("noise_sigma: 32");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 15, "noise_sigma: 48");
  try {
    ParseScenario(text, "noise-48.yaml");
    FAIL() << "noise_sigma 48 loaded";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "noise-48.yaml");
    EXPECT_EQ(e.field(), "image.noise_sigma");
    EXPECT_NE(e.reason().find("0..40"), std::string::npos) << e.what();
  }
  text.replace(at, 15, "noise_sigma: 40");
  EXPECT_EQ(ParseScenario(text, "noise-40.yaml").image.noise_sigma, 40.0);
}

TEST(ScenarioIoTest, DefaultsAreThePapers) {
  const sim::Scenario s = LoadScenario(STEREODOCK_SOURCE_DIR "/scenarios/dock-front.yaml");
  EXPECT_EQ(s.estimator.budget.generations, 9);
  EXPECT_DOUBLE_EQ(s.docking.servo_x_m, 0.600);
  EXPECT_DOUBLE_EQ(s.docking.docked_x_m, 0.350);
  EXPECT_DOUBLE_EQ(s.docking.z_m, -0.067);
  EXPECT_DOUBLE_EQ(s.docking.tolerance_m, 0.020);
  EXPECT_EQ(s.docking.stable_periods, 5);
  EXPECT_DOUBLE_EQ(s.docking.x_rate_mps, 0.030);
  EXPECT_FALSE(s.docking.approach_hold);  // beyond the paper: opt-in
  EXPECT_DOUBLE_EQ(s.docking.approach_timeout_s, 30.0);  // beyond the paper: 0 is its unlimited approach
  EXPECT_TRUE(s.estimator.options.prediction.enabled);  // beyond the paper, on (docs/fitness.md)
}

TEST(ScenarioIoTest, MotionPredictionIsReadWrittenBackAndChecked) {
  const std::string head = "name: t\nduration_s: 10\nstart: {position_m: [0.0, 0.0, 0.4]}\n";
  const sim::Scenario s = ParseScenario(head + "estimator: {motion_prediction: false}\n", "t.yaml");
  EXPECT_FALSE(s.estimator.options.prediction.enabled);
  EXPECT_FALSE(ParseScenario(FormatScenario(s), "resolved.yaml").estimator.options.prediction.enabled);
  EXPECT_TRUE(ParseScenario(FormatScenario(ParseScenario(head, "t.yaml")), "resolved.yaml")
                  .estimator.options.prediction.enabled);
  try {
    ParseScenario(head + "estimator: {motion_prediction: 3}\n", "bad.yaml");
    ADD_FAILURE() << "motion_prediction: 3 loaded";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "estimator.motion_prediction") << e.what();
  }
}

// The estimator's budget keys are alternatives (pipeline/estimator_fields.h): the one given
// sets the mode, and the resolved scenario writes only it.
TEST(ScenarioIoTest, EitherBudgetIsReadAndOnlyItIsWrittenBack) {
  const std::string head = "name: t\nduration_s: 10\nstart: {position_m: [0.0, 0.0, 0.4]}\n";
  const sim::Scenario timed = ParseScenario(head + "estimator: {budget_ms: 25, dof: 4}\n", "t.yaml");
  EXPECT_EQ(timed.estimator.budget.generations, 0);
  EXPECT_DOUBLE_EQ(timed.estimator.budget.budget_s, 0.025);
  EXPECT_EQ(timed.estimator.options.space.dof, estimation::SearchDof::kFour);
  const std::string resolved = FormatScenario(timed);
  EXPECT_NE(resolved.find("budget_ms: 25\n"), std::string::npos) << resolved;
  EXPECT_EQ(resolved.find("generations"), std::string::npos) << resolved;
  EXPECT_EQ(FormatScenario(ParseScenario(resolved, "resolved.yaml")), resolved);
  const sim::Scenario counted = ParseScenario(head + "estimator: {generations: 12}\n", "t.yaml");
  EXPECT_EQ(counted.estimator.budget.generations, 12);
  EXPECT_EQ(FormatScenario(counted).find("budget_ms"), std::string::npos);
  for (const auto& [yaml, field] : {std::pair{"estimator: {generations: 0}", "estimator.generations"},
                                    std::pair{"estimator: {budget_ms: 0}", "estimator.budget_ms"},
                                    std::pair{"estimator: {dof: 5}", "estimator.dof"},
                                    std::pair{"estimator: {threads: 65}", "estimator.threads"}}) {
    try {
      ParseScenario(head + yaml + "\n", "bad.yaml");
      ADD_FAILURE() << yaml << " loaded";
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), field) << e.what();
    }
  }
}

TEST(ScenarioIoTest, ApproachTimeoutAndSwaySearchAreReadAndWrittenBack) {
  const sim::Scenario s = ParseScenario(
      "name: t\nduration_s: 10\nstart: {position_m: [0.0, 0.0, 0.4]}\n"
      "docking: {approach_timeout_s: 0, search_turned_deg: 12, search_sway_offset_v: 0.9,\n"
      "          search_yaw_band_deg: 20, search_yaw_rate_deg_s: 15, search_turning_deg_s: 12}\n",
      "t.yaml");
  for (const sim::Scenario& x : {s, ParseScenario(FormatScenario(s), "resolved.yaml")}) {
    EXPECT_EQ(x.docking.approach_timeout_s, 0.0);
    EXPECT_NEAR(x.docking.search_turned_rad, 12.0 * M_PI / 180.0, 1e-12);
    EXPECT_EQ(x.docking.search_sway_offset_v, 0.9);
    EXPECT_NEAR(x.docking.search_yaw_band_rad, 20.0 * M_PI / 180.0, 1e-12);
    EXPECT_NEAR(x.docking.search_yaw_rate_rad_s, 15.0 * M_PI / 180.0, 1e-12);
    EXPECT_NEAR(x.docking.search_turning_rad_s, 12.0 * M_PI / 180.0, 1e-12);
  }
}
TEST(ScenarioIoTest, DistractorsAreReadAndWrittenBack) {
  const sim::Scenario s = LoadScenario(STEREODOCK_SOURCE_DIR "/scenarios/dock-front-distractors.yaml");
  ASSERT_EQ(s.image_disturbances.distractors.size(), 3u);
  const auto& red = s.image_disturbances.distractors[0];
  EXPECT_EQ(red.colour, "red");
  EXPECT_EQ(red.hue_deg, s.world.marker.spheres[0].hue_deg);
  EXPECT_EQ(red.radius_m, 0.02);
  EXPECT_EQ(red.center_W, geometry::Vec3(1.25, 0.22, 0.30));
  const sim::Scenario hue = ParseScenario(
      "name: t\nduration_s: 10\nstart: {position_m: [0.0, 0.0, 0.4]}\n"
      "disturbances: {distractors: [{start_s: 1, duration_s: 2, position_m: [0.5, 0.1, 0.3], hue_deg: 300}]}\n",
      "t.yaml");
  for (const sim::Scenario& x : {s, hue}) {
    const sim::Scenario back = ParseScenario(FormatScenario(x), "resolved.yaml");
    ASSERT_EQ(back.image_disturbances.distractors.size(), x.image_disturbances.distractors.size());
    for (std::size_t i = 0; i < x.image_disturbances.distractors.size(); ++i) {
      const auto& a = x.image_disturbances.distractors[i];
      const auto& b = back.image_disturbances.distractors[i];
      EXPECT_EQ(a.colour, b.colour);
      EXPECT_EQ(a.hue_deg, b.hue_deg);
      EXPECT_EQ(a.radius_m, b.radius_m);
      EXPECT_EQ(a.center_W, b.center_W);
      EXPECT_EQ(a.when.start_s, b.when.start_s);
      EXPECT_EQ(a.when.duration_s, b.when.duration_s);
    }
  }
  EXPECT_EQ(hue.image_disturbances.distractors[0].hue_deg, 300.0);
}

TEST(ScenarioIoTest, BadDistractorsAreNamed) {
  const std::string head = "name: t\nduration_s: 10\nstart: {position_m: [0.0, 0.0, 0.4]}\ndisturbances: {distractors: [";
  const struct {
    const char* entry;
    const char* field;
  } cases[] = {
      {"{start_s: 0, duration_s: 1, position_m: [0.5, 0, 0.3], colour: purple}", "disturbances.distractors[0].colour"},
      {"{start_s: 0, duration_s: 1, position_m: [0.5, 0, 0.3]}", "disturbances.distractors[0]"},
      {"{start_s: 0, duration_s: 1, position_m: [0.5, 0, 0.3], colour: red, hue_deg: 3}", "disturbances.distractors[0]"},
      {"{start_s: 0, duration_s: 1, position_m: [0.5, 0, 0.3], hue_deg: 400}", "disturbances.distractors[0].hue_deg"},
      {"{start_s: 0, duration_s: 1, position_m: [0.5, 0, 0.3], hue_deg: 10, radius_m: 0}", "disturbances.distractors[0].radius_m"},
      {"{start_s: 0, duration_s: 1, position_m: [9.0, 0, 0.3], colour: red}", "disturbances.distractors[0].position_m"},
      {"{start_s: 0, duration_s: 1, position_m: [0.5, 0], colour: red}", "disturbances.distractors[0].position_m"},
      {"{start_s: 0, duration_s: 1, position_m: [0.5, 0, 0.3], colour: red, size: 2}", "disturbances.distractors[0].size"},
  };
  for (const auto& c : cases) {
    try {
      ParseScenario(head + c.entry + "]}\n", "bad.yaml");
      ADD_FAILURE() << c.entry << " loaded";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "bad.yaml") << c.entry;
      EXPECT_EQ(e.field(), c.field) << c.entry << ": " << e.what();
    }
  }
}

TEST(ScenarioIoTest, BadSearchSettingsAreNamed) {
  for (const std::string field : {"search_sway_offset_v: 3", "search_yaw_rate_deg_s: 0", "search_yaw_band_deg: -1",
                                   "search_turning_deg_s: -5"}) {
    try {
      ParseScenario("name: t\nduration_s: 10\nstart: {position_m: [0.0, 0.0, 0.4]}\ndocking: {" + field + "}\n",
                    "search.yaml");
      ADD_FAILURE() << field << " loaded";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "search.yaml");
      EXPECT_EQ(e.field(), "docking." + field.substr(0, field.find(':')));
    }
  }
}

TEST(ScenarioIoTest, ApproachHoldIsReadAndWrittenBack) {
  const sim::Scenario s = ParseScenario(
      "name: hold\nduration_s: 10\nstart: {position_m: [0.0, 0.0, 0.4]}\n"
      "docking: {approach_hold: true, approach_hold_fitness: 0.2, approach_hold_min_cover: 0.05}\n",
      "hold.yaml");
  EXPECT_TRUE(s.docking.approach_hold);
  EXPECT_DOUBLE_EQ(s.docking.approach_hold_fitness, 0.2);
  EXPECT_DOUBLE_EQ(s.docking.approach_hold_min_cover, 0.05);
  const sim::Scenario back = ParseScenario(FormatScenario(s), "resolved.yaml");
  EXPECT_TRUE(back.docking.approach_hold);
  EXPECT_DOUBLE_EQ(back.docking.approach_hold_fitness, 0.2);
  EXPECT_DOUBLE_EQ(back.docking.approach_hold_min_cover, 0.05);
  // Not given: the default second test.
  EXPECT_DOUBLE_EQ(ParseScenario("name: d\nduration_s: 10\nstart: {position_m: [0.0, 0.0, 0.4]}\n", "d.yaml")
                       .docking.approach_hold_min_cover,
                   docking::DockingOptions{}.approach_hold_min_cover);
}

// The `mismatch:` section (docs/scenarios.md, docs/mismatch.md): every key is read into the
// estimator's mismatch, written back by the resolved-scenario writer and read again to the
// same values; without the section the mismatch is zero.
TEST(ScenarioIoTest, MismatchIsReadAndWrittenBack) {
  const std::string head = "name: m\nduration_s: 10\nstart: {position_m: [0.0, 0.0, 0.4]}\n";
  const sim::Scenario s = ParseScenario(
      head +
          "mismatch:\n"
          "  calibration:\n"
          "    focal_error_pct: 0.5\n"
          "    focal_error_left_pct: -0.2\n"
          "    focal_error_right_pct: 0.3\n"
          "    principal_point_error_left_px: [1.5, -2]\n"
          "    principal_point_error_right_px: [-3, 0.25]\n"
          "    baseline_error_m: 0.0007\n"
          "    rotation_error_deg: -0.1\n"
          "    distortion_ignored_fraction: 1\n"
          "  marker:\n"
          "    sphere_center_error_m: 0.0005\n"
          "    sphere_center_offsets: [{sphere: green, offset_m: [0.001, 0, -0.0005]}]\n"
          "    sphere_radius_error_m: -0.0003\n"
          "    sphere_hue_error_deg: 8\n"
          "    seed: 42\n",
      "m.yaml");
  const sim::Scenario back = ParseScenario(FormatScenario(s), "resolved.yaml");
  EXPECT_EQ(FormatScenario(back), FormatScenario(s));
  for (const sim::Scenario& x : {s, back}) {
    const auto& c = x.mismatch.calibration;
    EXPECT_NEAR(c.focal_error_rel, 0.005, 1e-15);
    EXPECT_NEAR(c.focal_error_left_rel, -0.002, 1e-15);
    EXPECT_NEAR(c.focal_error_right_rel, 0.003, 1e-15);
    EXPECT_EQ(c.principal_point_error_left_px, geometry::Vec2(1.5, -2.0));
    EXPECT_EQ(c.principal_point_error_right_px, geometry::Vec2(-3.0, 0.25));
    EXPECT_EQ(c.baseline_error_m, 0.0007);
    EXPECT_NEAR(c.rotation_error_rad, -0.1 * M_PI / 180.0, 1e-15);
    EXPECT_EQ(c.distortion_ignored_fraction, 1.0);
    const auto& m = x.mismatch.marker;
    EXPECT_EQ(m.sphere_center_error_m, 0.0005);
    ASSERT_EQ(m.sphere_center_offsets.size(), 1u);
    EXPECT_EQ(m.sphere_center_offsets[0].sphere, "green");
    EXPECT_EQ(m.sphere_center_offsets[0].offset_M, geometry::Vec3(0.001, 0.0, -0.0005));
    EXPECT_EQ(m.sphere_radius_error_m, -0.0003);
    EXPECT_EQ(m.sphere_hue_error_deg, 8.0);
    ASSERT_TRUE(m.seed.has_value());
    EXPECT_EQ(*m.seed, 42u);
  }
  const sim::Scenario none = ParseScenario(head, "none.yaml");
  EXPECT_TRUE(none.mismatch.IsZero());
  const sim::Scenario none_back = ParseScenario(FormatScenario(none), "resolved.yaml");
  EXPECT_TRUE(none_back.mismatch.IsZero());
  EXPECT_FALSE(none_back.mismatch.marker.seed.has_value()) << "no seed given: the run's seed, also when resolved";
}

// The scenario's own tables (sim/scenario_fields.h): required keys, the lists' records, the
// push defaults by axis and the keys written by axis.
TEST(ScenarioIoTest, ScenarioTablesReadTheListsAndPosesStrictly) {
  const std::string head = "name: t\nduration_s: 10\nstart: {position_m: [0.0, 0.0, 0.4], yaw_deg: 12.5}\n";
  const Scenario s = ParseScenario(head + "disturbances: {pushes: [{time_s: 3, axis: yaw}, {time_s: 5, axis: y, "
                                          "displacement_m: -0.1, frame: vehicle, yaw_deg: 40}]}\n",
                                   "p.yaml");
  ASSERT_EQ(s.disturbances.pushes.size(), 2u);
  EXPECT_EQ(s.disturbances.pushes[0].duration_s, 1.0) << "a yaw push's default";
  EXPECT_NEAR(s.disturbances.pushes[0].yaw_rad, 15.0 * M_PI / 180.0, 1e-15);
  EXPECT_EQ(s.disturbances.pushes[1].duration_s, 1.75) << "a translational push's default";
  EXPECT_EQ(s.disturbances.pushes[1].frame, PushFrame::kVehicle);
  EXPECT_EQ(s.disturbances.pushes[1].yaw_rad, PushParams{}.yaw_rad) << "yaw_deg is no key of a y push";
  EXPECT_NEAR(geometry::RollPitchYaw(s.start_W_T_H.rotation()).z(), 12.5 * M_PI / 180.0, 1e-15);
  const std::string resolved = FormatScenario(s);
  EXPECT_NE(resolved.find("    - time_s: 3\n      axis: yaw\n      duration_s: 1\n      yaw_deg: 15\n"
                          "    - time_s: 5\n      axis: y\n      duration_s: 1.75\n      displacement_m: -0.1\n"
                          "      frame: vehicle\n"),
            std::string::npos)
      << resolved;
  EXPECT_EQ(FormatScenario(ParseScenario(resolved, "resolved.yaml")), resolved);
  const struct {
    std::string yaml, field, reason;
  } cases[] = {
      {"name: t\nduration_s: 10\n", "start", "missing (vehicle start"},
      {"duration_s: 10\nstart: {position_m: [0, 0, 0.4]}\n", "name", "missing"},
      {"name: t\nstart: {position_m: [0, 0, 0.4]}\n", "duration_s", "missing"},
      {"name: t\nduration_s: 10\nstart: {yaw_deg: 3}\n", "start.position_m", "missing"},
      {head + "marker_pose: {yaw_deg: 3}\n", "marker_pose.position_m", "missing"},
      {"name: t\nduration_s: 10\nstart: {position_m: [0, 0, 0.4], yaw_deg: 181}\n", "start.yaw_deg", "-180..180"},
      {head + "seed: -2\n", "seed", "must not be negative"},
      {head + "mode: hover\n", "mode", "dock, regulate"},
      {head + "vehicle: {linear_damping: [1, 2, 3, 4, 5]}\n", "vehicle.linear_damping", "list of 6 numbers"},
      {head + "vehicle: {added_mass: [1, 2, 3, 4, 5, -6]}\n", "vehicle.added_mass[5]", "must not be negative"},
      {head + "disturbances: {pushes: [{axis: x}]}\n", "disturbances.pushes[0].time_s", "missing"},
      {head + "disturbances: {pushes: [{time_s: 1, axis: yaw, yaw_deg: 91}]}\n", "disturbances.pushes[0].yaw_deg",
       "-90..90"},
      {head + "disturbances: {pushes: {time_s: 1}}\n", "disturbances.pushes", "must be a list"},
      {head + "disturbances: {pushes: [3]}\n", "disturbances.pushes[0]", "must be a map"},
      {head + "disturbances: {current: {velocity_mps: [0, 0]}}\n", "disturbances.current.velocity_mps",
       "list of 3 numbers"},
      {head + "disturbances: {light_steps: [{time_s: 1}]}\n", "disturbances.light_steps[0].gain", "missing"},
      {head + "disturbances: {bubbles: [{start_s: 0, duration_s: 1, radius_min_m: 0.01}]}\n",
       "disturbances.bubbles[0].radius_max_m", "radius_min_m"},
      {head + "faults: {camera: {freezes: [{start_s: 0, duration_s: 1, camera: middle}]}}\n",
       "faults.camera.freezes[0].camera", "left, right, both"},
      {head + "faults: {thruster_failures: [{time_s: 1, thruster: aft}]}\n", "faults.thruster_failures[0].thruster",
       "vertical"},
      {head + "faults: {nan_pose: [{start_s: 1}]}\n", "faults.nan_pose[0].duration_s", "missing"},
  };
  for (const auto& c : cases) {
    try {
      ParseScenario(c.yaml, "bad.yaml");
      ADD_FAILURE() << c.yaml << " loaded";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "bad.yaml") << c.yaml;
      EXPECT_EQ(e.field(), c.field) << c.yaml << ": " << e.what();
      EXPECT_NE(e.reason().find(c.reason), std::string::npos) << c.yaml << ": " << e.what();
    }
  }
}

TEST(ScenarioIoTest, BadMismatchValuesAreNamed) {
  const std::string head = "name: m\nduration_s: 10\nstart: {position_m: [0.0, 0.0, 0.4]}\nmismatch:\n";
  const struct {
    const char* section;
    const char* field;
    const char* reason;
  } cases[] = {
      {"  calibration: {focal_error_pct: 12}", "mismatch.calibration.focal_error_pct", "-10..10"},
      {"  calibration: {focal_error_right_pct: nan}", "mismatch.calibration.focal_error_right_pct", ""},
      {"  calibration: {principal_point_error_left_px: [1]}", "mismatch.calibration.principal_point_error_left_px",
       "list of 2"},
      {"  calibration: {principal_point_error_right_px: [1, 80]}",
       "mismatch.calibration.principal_point_error_right_px[1]", "-50..50"},
      {"  calibration: {baseline_error_m: \"0.001\"}", "mismatch.calibration.baseline_error_m", "quoted"},
      {"  calibration: {baseline_error_m: 0.2}", "mismatch.calibration.baseline_error_m", "-0.05..0.05"},
      {"  calibration: {rotation_error_deg: 6}", "mismatch.calibration.rotation_error_deg", "-5..5"},
      {"  calibration: {distortion_ignored_fraction: 1.5}", "mismatch.calibration.distortion_ignored_fraction", "0..1"},
      {"  calibration: {focal_pct: 1}", "mismatch.calibration.focal_pct", "unknown key"},
      {"  marker: {sphere_center_error_m: -0.001}", "mismatch.marker.sphere_center_error_m", "0..0.01"},
      {"  marker: {sphere_center_offsets: [{sphere: purple, offset_m: [0, 0, 0.001]}]}",
       "mismatch.marker.sphere_center_offsets[0].sphere", "purple"},
      {"  marker: {sphere_center_offsets: [{sphere: red}]}", "mismatch.marker.sphere_center_offsets[0].offset_m", "missing"},
      {"  marker: {sphere_center_offsets: [{sphere: red, offset_m: [0, 0, 0.02]}]}",
       "mismatch.marker.sphere_center_offsets[0].offset_m", "-0.01..0.01"},
      {"  marker: {sphere_radius_error_m: -0.0195}", "mismatch.marker.sphere_radius_error_m", "-0.01..0.01"},
      {"  marker: {sphere_hue_error_deg: 100}", "mismatch.marker.sphere_hue_error_deg", "-90..90"},
      {"  marker: {seed: -1}", "mismatch.marker.seed", "negative"},
      {"  lens: {}", "mismatch.lens", "unknown key"},
  };
  for (const auto& c : cases) {
    try {
      ParseScenario(head + c.section + "\n", "bad.yaml");
      ADD_FAILURE() << c.section << " loaded";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "bad.yaml") << c.section;
      EXPECT_EQ(e.field(), c.field) << c.section << ": " << e.what();
      EXPECT_NE(e.reason().find(c.reason), std::string::npos) << c.section << ": " << e.what();
    }
  }
}

}  // namespace
}  // namespace stereodock::sim

namespace stereodock::sim {
namespace {

// The estimator's library options as nested maps of `estimator:` (docs/scenarios.md
// "estimator"): read into the options, checked strictly (unknown key, type, range, the
// cross-field checks, each naming the field), and written back only where they differ from
// the defaults, so that a scenario without them resolves exactly as before.
TEST(ScenarioIoTest, EstimatorOptionMapsAreReadCheckedAndWrittenBackWhenChanged) {
  const std::string head = "name: t\nduration_s: 10\nstart: {position_m: [0.0, 0.0, 0.4]}\n";
  const Scenario s = ParseScenario(
      head +
          "estimator: {refine: true, refinement: {colour_edge_limb: true, partial_roll: initial, iterations: 4},\n"
          "  rmga: {population_size: 40, elitism: false}, masks: {max_gain: 1.5},\n"
          "  search_space: {x_max_m: 1.2}, frame_guard: {frozen_after: 3, black_max_mean: 6}}\n",
      "t.yaml");
  const estimation::EstimatorOptions& o = s.estimator.options;
  EXPECT_TRUE(o.refine.colour_edge_limb);
  EXPECT_EQ(o.refine.partial_roll, estimation::PartialRoll::kInitial);
  EXPECT_EQ(o.refine.iterations, 4);
  EXPECT_EQ(o.ga.population_size, 40);
  EXPECT_FALSE(o.ga.elitism);
  EXPECT_DOUBLE_EQ(o.mask.max_gain, 1.5);
  EXPECT_DOUBLE_EQ(o.space.x_max_m, 1.2);
  EXPECT_EQ(s.frame_guard.frozen_after, 3);
  EXPECT_EQ(PipelineOptionsOf(s).guard.frozen_after, 3) << "the pipeline's step gets the scenario's guard";
  EXPECT_EQ(o.refine.profile_directions, estimation::RefineOptions{}.profile_directions) << "others keep defaults";

  const std::string resolved = FormatScenario(s);
  const Scenario back = ParseScenario(resolved, "resolved.yaml");
  EXPECT_EQ(FormatScenario(back), resolved);
  EXPECT_TRUE(back.estimator.options.refine.colour_edge_limb);
  EXPECT_EQ(back.estimator.options.refine.partial_roll, estimation::PartialRoll::kInitial);
  EXPECT_FALSE(back.estimator.options.ga.elitism);
  EXPECT_DOUBLE_EQ(back.frame_guard.black_max_mean, 6.0);
  EXPECT_NE(resolved.find("  refinement:\n    iterations: 4\n    colour_edge_limb: true\n    partial_roll: initial\n"),
            std::string::npos)
      << "only the changed keys, in the table's order:\n" << resolved;
  EXPECT_EQ(resolved.find("profile_directions"), std::string::npos) << resolved;

  const std::string plain = FormatScenario(ParseScenario(head, "t.yaml"));
  for (const char* key : {"\n  search_space:", "\n  rmga:", "\n  refinement:", "\n  masks:", "\n  frame_guard:"})
    EXPECT_EQ(plain.find(key), std::string::npos) << key << " written with every value at its default:\n" << plain;
}

TEST(ScenarioIoTest, BadEstimatorOptionMapsAreNamed) {
  const std::string head = "name: t\nduration_s: 10\nstart: {position_m: [0.0, 0.0, 0.4]}\nestimator: ";
  const struct {
    const char* section;
    const char* field;
    const char* reason;
  } cases[] = {
      {"{refinement: {colour_edge_limbs: true}}", "estimator.refinement.colour_edge_limbs", "unknown key"},
      {"{refinement: {colour_edge_limb: 2}}", "estimator.refinement.colour_edge_limb", "true or false"},
      {"{refinement: {colour_edge_limb_neighbours: 37}}", "estimator.refinement.colour_edge_limb_neighbours",
       "must be in 1..36"},
      {"{refinement: {partial_roll: tilted}}", "estimator.refinement.partial_roll", "tilted"},
      {"{refinement: {colour_edge_min_px: 2, colour_edge_max_px: 1}}", "estimator.refinement",
       "colour_edge_min_px <= colour_edge_max_px"},
      {"{refinement: 3}", "estimator.refinement", "map"},
      {"{rmga: {bits_per_gene: 17}}", "estimator.rmga.bits_per_gene", "must be in 1..16"},
      {"{rmga: {population: 40}}", "estimator.rmga.population", "unknown key"},
      {"{masks: {max_gain: 2}}", "estimator.masks.max_gain", "must be in 1..1.95"},
      {"{masks: {adaptive: false}}", "estimator.masks.adaptive", "unknown key"},
      {"{search_space: {epsilon_max: 0.5}}", "estimator.search_space.epsilon_max", "must be in (0, 0.5)"},
      {"{search_space: {x_max_m: 0.1}}", "estimator.search_space", "x_min_m must be below x_max_m"},
      {"{search_space: {dof: 4}}", "estimator.search_space.dof", "unknown key"},
      {"{frame_guard: {frozen_after: 0}}", "estimator.frame_guard.frozen_after", "must be >= 1"},
  };
  for (const auto& c : cases) {
    try {
      ParseScenario(head + c.section + "\n", "bad.yaml");
      ADD_FAILURE() << c.section << " loaded";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "bad.yaml") << c.section;
      EXPECT_EQ(e.field(), c.field) << c.section << ": " << e.what();
      EXPECT_NE(e.reason().find(c.reason), std::string::npos) << c.section << ": " << e.what();
    }
  }
}

}  // namespace
}  // namespace stereodock::sim
