// A scenario fully describes one closed-loop run (docs/style.md "Configuration"; its keys in
// docs/scenarios.md): the world, the vehicle's start, the estimator, controller and docking
// options, the disturbances and the faults, with their sizes and timings. Read from YAML by sim/scenario_io; the run's output
// folder records the resolved scenario and the seed.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "stereodock/control/p_controller.h"
#include "stereodock/docking/docking_state_machine.h"
#include "stereodock/estimation/estimator_select.h"
#include "stereodock/estimation/pose_estimator.h"
#include "stereodock/pipeline/docking_step.h"
#include "stereodock/sim/contact.h"
#include "stereodock/sim/disturbance.h"
#include "stereodock/sim/model_mismatch.h"
#include "stereodock/sim/thruster.h"
#include "stereodock/sim/vehicle_model.h"
#include "stereodock/world/world.h"

namespace stereodock::sim {

enum class RunMode {
  kDock,      ///< approach, servo, dock (paper §6.5)
  kRegulate,  ///< approach and servo only: regulation at the servoing pose (paper §6.3-6.4)
};
const char* RunModeName(RunMode m);

/// A time window [start_s, start_s + duration_s).
struct TimeWindow {
  double start_s = 0.0;
  double duration_s = 0.0;
  bool Contains(double t) const { return t >= start_s && t < start_s + duration_s; }
};

enum class CameraSel { kLeft, kRight, kBoth };
const char* CameraSelName(CameraSel c);

/// Camera faults. A dropped frame delivers no image from either camera; a disconnected
/// camera delivers no image (the other camera still does); a frozen camera delivers its
/// last image again; a black camera delivers a dark frame.
struct CameraFaultParams {
  double drop_probability = 0.0;         ///< independent per frame, 0..1
  std::vector<TimeWindow> drop_bursts;   ///< every frame dropped inside
  struct Window {
    TimeWindow when;
    CameraSel camera = CameraSel::kBoth;
  };
  std::vector<Window> freezes;
  std::vector<Window> black;
  std::vector<Window> disconnects;
};

/// Disturbances of the images (rendered effects).
struct ImageDisturbanceParams {
  struct Bubbles {
    TimeWindow when;
    double rate_per_s = 20.0;      ///< bubbles released per second in front of the cameras
    double radius_min_m = 0.002, radius_max_m = 0.008;
    double rise_speed_mps = 0.25;  ///< upwards (−z_H)
  };
  std::vector<Bubbles> bubbles;
  struct Occluder {
    TimeWindow when;
    std::string sphere;            ///< marker sphere name to hide
    double fraction = 1.0;         ///< 0..1 of the sphere's silhouette hidden (mean of both cameras, placed each frame)
  };
  std::vector<Occluder> occluders;
  /// A coloured ball fixed in the pool (another marker's sphere, a diver's buoy, a fish): an
  /// opaque matte sphere with the marker spheres' look (render LookOptions sphere_saturation,
  /// sphere_value) at `hue_deg`, so that it passes the same hue masks as the sphere it imitates.
  struct Distractor {
    TimeWindow when;
    geometry::Vec3 center_W = geometry::Vec3::Zero();  ///< m, in W
    double radius_m = 0.02;
    double hue_deg = 0.0;          ///< deg, 0..360
    std::string colour;            ///< the marker sphere whose hue it has, or empty (hue_deg given)
  };
  /// With the occluders at most render::SceneRenderer::kMaxOccluders (32) in all.
  std::vector<Distractor> distractors;
  struct LightStep {
    double time_s = 0.0;
    double gain = 1.0;             ///< global light level from then on
  };
  std::vector<LightStep> light_steps;
};

/// Image formation knobs exposed in scenario files.
struct ImageParams {
  double turbidity = 0.0;     ///< 0 = clear tap water, 1 = very turbid (render/scene_renderer.h)
  double light_gain = 1.0;    ///< initial global light level
  bool leds = true;           ///< the vehicle's LEDs on
  double noise_sigma = 2.0;   ///< sensor noise, DN
};

/// The estimator section (pipeline/docking_step.h): kind, options, budget, latency. In the
/// simulator a fixed-count latency and a time budget's compute time are charged to the
/// simulated clock.
using EstimatorConfig = pipeline::EstimatorConfig;

struct ThrusterFailure {
  double time_s = 0.0;
  ThrusterId thruster = ThrusterId::kLateral;
};

struct Scenario {
  std::string name = "unnamed";
  std::string description;
  RunMode mode = RunMode::kDock;
  double duration_s = 120.0;           ///< simulated time limit
  double stop_after_docked_s = 5.0;    ///< keep running this long after docking
  std::uint64_t seed = 1;
  double control_period_s = 1.0 / 30.0;
  int physics_substeps = 8;            ///< RK4 steps per control period
  geometry::Isometry3 start_W_T_H = geometry::Isometry3::Identity();  ///< vehicle camera frame
  world::World world = world::DefaultWorld();
  VehicleParams vehicle = VehicleParams::TetheredBoxRov();
  /// The preset `vehicle` started from (`vehicle.preset`, docs/vehicle.md); the scenario's
  /// own added-mass and damping lists override it.
  std::string vehicle_preset = "tethered_box_rov";
  ThrusterParams thruster;
  ContactParams contact;
  control::ControllerOptions controller;
  docking::DockingOptions docking;
  EstimatorConfig estimator;
  /// The frame guard before the estimator (the scenario's `estimator.frame_guard:`).
  estimation::FrameGuardOptions frame_guard;
  DisturbanceParams disturbances;
  CameraFaultParams camera;
  ImageDisturbanceParams image_disturbances;
  ImageParams image;
  std::vector<ThrusterFailure> thruster_failures;
  /// Corrupted estimator output: inside these windows the estimate's pose and fitness are
  /// replaced by NaN (a numerical fault anywhere upstream), to prove that it is never used.
  std::vector<TimeWindow> nan_pose;
  /// The estimator's calibration and marker model differ from the true ones the renderer
  /// uses (sim/model_mismatch.h, docs/mismatch.md); zero by default: the same models.
  ModelMismatch mismatch;

  /// Everything consistent: positive times, start pose inside the pool, options valid.
  /// On failure `field` names the scenario field and `why` the reason.
  bool IsValid(std::string* field, std::string* why) const;
};

/// The perception-to-decision step's options of a scenario (its estimator, controller,
/// docking, frame guard and seed; docking enabled in dock mode only), as sim::ClosedLoop builds its step.
pipeline::PipelineOptions PipelineOptionsOf(const Scenario& scenario);

}  // namespace stereodock::sim
