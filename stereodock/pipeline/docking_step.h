// The one perception-to-decision step of stereodock (docs/architecture.md "Data flow of one
// control period"), run by the simulator (sim::ClosedLoop) and by the camera runtime
// (runtime::CameraLoop) alike: frame guard -> estimator (either kind) -> docking::Measurement
// (validity, age) -> docking state machine and P controller -> command, written into a
// FrameRow. Images in, voltages out; nothing of rendering, faults or physics: the
// simulator's own parts stay in sim/ (it corrupts estimates through the EstimateHook).
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include <opencv2/core.hpp>

#include "stereodock/control/p_controller.h"
#include "stereodock/docking/docking_state_machine.h"
#include "stereodock/estimation/estimator_select.h"
#include "stereodock/estimation/frame_guard.h"
#include "stereodock/pipeline/frame_row.h"

namespace stereodock::pipeline {

/// The estimator a vehicle runs and how its frames are timed.
struct EstimatorConfig {
  /// Which estimator the vehicle runs: the paper's RM-GA (with refinement, `options`) or the
  /// classical blob + triangulation baseline (`blob`, docs/baseline.md).
  estimation::EstimatorKind kind = estimation::EstimatorKind::kRmga;
  estimation::EstimatorOptions options;
  estimation::BlobEstimatorOptions blob;
  estimation::FrameBudget budget = estimation::FrameBudget::Generations(9);  ///< the paper's 9
  /// Capture-to-command delay (the pose's age) when the budget is a fixed generation count,
  /// s. With a time budget the estimator's measured compute time is the age instead, so a
  /// slow estimator is seen as slow.
  double latency_s = 1.0 / 30.0;
};

/// Everything the step is configured with: the estimator, the controller, the state machine,
/// the frame guard and the estimator's seed.
struct PipelineOptions {
  EstimatorConfig estimator;
  control::ControllerOptions controller;
  docking::DockingOptions docking;
  estimation::FrameGuardOptions guard;
  std::uint64_t seed = 1;  ///< the RM-GA's random generator

  /// Every part valid, and a fixed-count latency the controller may use. On failure `field`
  /// names the part as a scenario's key (estimator, estimator.latency_ms, estimator.refinement,
  /// estimator.frame_guard, ..., controller, docking).
  bool IsValid(std::string* field, std::string* why) const;
};

/// Where a pose's age comes from.
enum class AgeClock {
  kCharged,  ///< the configured latency (fixed generation count) or the measured compute time (time budget)
  kSteady,   ///< live cameras: now on the steady clock minus the capture time (also on it)
};

/// One stereo frame to decide on.
struct StepFrame {
  long index = 0;
  double t_s = 0.0;      ///< capture time, s
  cv::Mat left, right;   ///< BGR, empty when the camera delivered nothing
  std::string problem;   ///< the source's reason for a missing image (kept in the row)
};

class DockingStep {
 public:
  /// The estimator gets `rig` and `marker` (the simulator: its mismatched copies). Throws
  /// std::invalid_argument on invalid estimator, controller, docking or guard options.
  DockingStep(const geometry::StereoRig& rig, const marker::MarkerModel& marker, const PipelineOptions& options,
              AgeClock clock = AgeClock::kCharged);

  /// Called with a fresh frame's estimate before it becomes the measurement (the simulator's
  /// injected estimator faults).
  using EstimateHook = std::function<void(estimation::FrameEstimate*)>;

  /// Decides on one frame; `period_s` is the control period handed to the state machine.
  /// Never throws on a bad frame: a missing, black, frozen, mis-sized or stale image gives no
  /// pose, and the state machine's lost-marker rules take the vehicle to its safe state.
  const FrameRow& Step(const StepFrame& frame, double period_s, const EstimateHook& hook = {});

  const docking::DockingStateMachine& state_machine() const { return sm_; }
  const estimation::AnyEstimator& estimator() const { return estimator_; }
  /// The estimate of the last fresh frame (after the hook).
  const estimation::FrameEstimate& last_estimate() const { return estimate_; }
  const PipelineOptions& options() const { return options_; }

 private:
  PipelineOptions options_;
  AgeClock clock_;
  estimation::AnyEstimator estimator_;
  docking::DockingStateMachine sm_;
  estimation::FrameGuard guard_;
  estimation::FrameEstimate estimate_;
  FrameRow row_;
};

}  // namespace stereodock::pipeline
