// The closed loop in simulation (docs/architecture.md "Data flow of one control period"):
// every 33 ms control period the stereo pair is rendered at the vehicle's true pose (with
// the scenario's image disturbances and camera faults) and handed to pipeline::DockingStep,
// the step the camera runtime runs too: frame guard, pose estimator (which sees only the
// images, and models rig and marker with its own, possibly mismatched, copies), docking
// state machine and P controller decide the voltages; then the thrusters and vehicle
// dynamics integrate to the next period with contact, pushes and current.
#pragma once

#include <memory>
#include <random>
#include <string>
#include <vector>

#include "stereodock/docking/docking_state_machine.h"
#include "stereodock/estimation/pose_estimator.h"
#include "stereodock/pipeline/docking_step.h"
#include "stereodock/render/scene_renderer.h"
#include "stereodock/sim/scenario.h"
#include "stereodock/sim/telemetry.h"

namespace stereodock::sim {

/// Something that happened during a run, for the events log.
struct Event {
  double t_s = 0.0;
  std::string kind;  ///< transition, push, fault, contact, docked, outcome
  std::string text;
};

/// How a run ended.
enum class Outcome {
  kRunning,
  kDocked,       ///< the state machine declared docked and the rod is truly in the hole
  kFalseDock,    ///< the state machine declared docked but the rod is not in the hole
  kTimeout,      ///< duration reached without docking (dock mode)
  kCompleted,    ///< regulate mode ran its duration
  kInterrupted,  ///< stopped from outside (Ctrl-C)
  kAborted,      ///< the state machine aborted (no progress, e.g. a failed thruster)
  kDiverged,     ///< the simulated vehicle state became non-finite (a simulator fault)
};
const char* OutcomeName(Outcome o);

class ClosedLoop {
 public:
  /// Builds the renderer, estimator, controller, state machine, vehicle and disturbances.
  /// `rig` is the true rig, which the renderer uses; the estimator gets
  /// EstimatorRig(rig, scenario.mismatch.calibration) and the marker model with
  /// scenario.mismatch.marker (docs/mismatch.md). Throws std::invalid_argument if the
  /// scenario is invalid or its mismatch does not fit `rig`.
  ClosedLoop(const Scenario& scenario, const geometry::StereoRig& rig);
  ~ClosedLoop();

  /// Runs one control period and returns its telemetry. Never throws on bad frames.
  const TelemetryRow& Step();
  /// True once the run's end condition holds (duration, or docked + hold time).
  bool Finished() const;
  /// Stop now (records kInterrupted).
  void Interrupt();

  double time_s() const { return t_s_; }
  Outcome outcome() const { return outcome_; }
  const std::vector<Event>& events() const { return events_; }
  const docking::DockingStateMachine& state_machine() const { return step_->state_machine(); }
  const Scenario& scenario() const { return scenario_; }
  /// The images of the last period (after faults), for videos and debugging.
  const render::StereoImages& last_images() const { return images_; }
  /// The estimator's last result.
  const estimation::FrameEstimate& last_estimate() const { return step_->last_estimate(); }
  /// The rig the renderer draws with (the true one) and the rig and marker the estimator was
  /// built with (the truth with the scenario's model mismatch applied, sim/model_mismatch.h).
  const geometry::StereoRig& rig() const { return rig_; }
  const geometry::StereoRig& estimator_rig() const { return est_rig_; }
  const marker::MarkerModel& estimator_marker() const { return est_marker_; }

 private:
  struct Physics;
  render::FrameEffects EffectsAt(double t, const geometry::Isometry3& W_T_H);
  void ApplyCameraFaults(double t, render::StereoImages* im, std::string* fault);
  void Log(double t, const std::string& kind, const std::string& text);
  void LogWindows(double t);

  Scenario scenario_;
  geometry::StereoRig rig_;
  geometry::StereoRig est_rig_;        ///< the estimator's calibration (rig_ with the mismatch)
  marker::MarkerModel est_marker_;     ///< the estimator's marker model
  std::unique_ptr<render::SceneRenderer> renderer_;
  std::unique_ptr<pipeline::DockingStep> step_;  ///< guard, estimator, state machine, controller
  std::unique_ptr<Physics> physics_;
  std::mt19937_64 rng_;
  render::StereoImages images_;
  cv::Mat frozen_[2];                 ///< what a frozen camera keeps delivering
  TelemetryRow row_;
  std::vector<Event> events_;
  std::size_t transitions_logged_ = 0;
  std::size_t notes_logged_ = 0;  ///< state machine notes (the approach hold) logged so far
  std::vector<bool> window_active_;
  double t_s_ = 0.0;
  long period_ = 0;
  double busy_until_s_ = 0.0;         ///< budget mode: the estimator is still computing
  control::AxisVoltages applied_axis_;   ///< v1..v4 of the command acting now
  control::ThrusterVoltages applied_;    ///< thruster voltages acting now
  double docked_at_s_ = -1.0;
  double aborted_at_s_ = -1.0;
  bool collision_prev_ = false;
  Outcome outcome_ = Outcome::kRunning;
  // Bubbles currently in front of the cameras (H), each with its rise speed (m/s).
  struct RisingBubble {
    render::Bubble bubble;
    double rise_mps = 0.0;
  };
  std::vector<RisingBubble> bubbles_;
};

}  // namespace stereodock::sim
