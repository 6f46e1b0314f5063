// The docking loop on real images (docs/cameras.md): every stereo frame from a recording or live
// cameras (io/stereo_source.h) goes through pipeline::DockingStep, the frame guard, the pose
// estimator, the docking state machine and the P controller, the same step with the same
// options the simulator runs (sim/closed_loop.h); out come the thruster voltages to send. No
// vehicle model and no truth: the row holds what the vehicle would be told.
//
// Timing. A frame captured at t_s is decided on when the estimate is ready; the pose's
// age is that delay, and a pose older than DockingOptions::max_pose_age_s is not used
// (no thrust on a stale pose). Live: the age is measured on the steady clock (capture
// times come from it too). Recordings: the age is the configured latency with a fixed
// generation count, or the estimator's measured compute time with a time budget, as in
// the simulator. The control period handed to the state machine is the time since the
// previous frame: measured (live), or the frame period times the frames since the last
// one (recordings), so that a replay of the simulator's images decides as it did.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "stereodock/io/stereo_source.h"
#include "stereodock/pipeline/docking_step.h"
#include "stereodock/pipeline/frame_row.h"

namespace stereodock::runtime {

/// The loop's options: the pipeline's (which live below the simulator; a scenario file's
/// estimator, controller, docking and mode sections give them through
/// sim::PipelineOptionsOf, as the simulator builds its own) and the source's timing.
struct CameraLoopOptions {
  pipeline::PipelineOptions pipeline;  ///< estimator, controller, docking, frame guard, seed
  bool live = false;               ///< ages and periods from the steady clock (live cameras)
  double period_s = 1.0 / 30.0;    ///< recordings: the frame period, 1 / fps, s
};

class CameraLoop {
 public:
  /// Throws std::invalid_argument on invalid options.
  CameraLoop(const geometry::StereoRig& rig, const marker::MarkerModel& marker, const CameraLoopOptions& options);

  /// Decides on one frame. Never throws on a bad frame: a missing, black, frozen,
  /// mis-sized or stale image gives no pose, and the state machine's lost-marker rules
  /// take the vehicle to its safe state.
  /// The row is the one the simulator's telemetry shares (pipeline/frame_row.h), written
  /// as CSV by pipeline::FrameCsv().
  const pipeline::FrameRow& Process(const io::StereoFrame& frame);
  /// The control period the last frame was handed to the state machine with, s.
  double last_period_s() const { return last_period_s_; }

  const docking::DockingStateMachine& state_machine() const { return step_.state_machine(); }
  const CameraLoopOptions& options() const { return options_; }
  const estimation::AnyEstimator& estimator() const { return step_.estimator(); }

 private:
  CameraLoopOptions options_;
  pipeline::DockingStep step_;
  double last_t_s_ = 0.0;
  long last_index_ = 0;
  bool have_last_ = false;
  double last_period_s_ = 0.0;
};

}  // namespace stereodock::runtime
