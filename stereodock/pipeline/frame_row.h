// One frame's perception and decision: the part of a telemetry row that the simulator
// (sim/closed_loop.h) and the camera runtime (runtime/camera_loop.h) share, written by
// pipeline::DockingStep (docking_step.h). What the frame guard said, what the estimator
// found and how old its pose was, and what the docking state machine and the controller
// decided. SI units throughout (m, rad, s, V).
#pragma once

#include <cstdint>
#include <string>

#include "stereodock/control/p_controller.h"
#include "stereodock/docking/docking_state_machine.h"
#include "stereodock/estimation/frame_guard.h"
#include "stereodock/geometry/pose.h"

namespace stereodock::pipeline {

struct FrameRow {
  long index = 0;                        ///< frame number (the simulator: its control period)
  double t_s = 0.0;                      ///< capture time of the frame
  docking::DockingState state = docking::DockingState::kApproach;  ///< after this frame's update
  estimation::FrameCheck frame = estimation::FrameCheck::kFresh;
  bool estimated = false;                ///< the estimator accepted the frame
  bool detected = false;
  bool refined = false;
  bool predicted = false;                ///< FrameEstimate::predicted (a motion prediction joined the GA)
  /// Bit i set when marker sphere i carried the refined pose (all bits: a full pose; one
  /// missing: the partial pose of docs/occlusion.md); 0 when the pose is not refined.
  std::uint32_t spheres_used = 0;
  bool pose_used = false;                ///< thrust was computed from this frame's pose
  double fitness = 0.0;
  double weakest_sphere_cover = 0.0;     ///< FrameEstimate::weakest_sphere_cover (if estimated)
  int generations = 0;
  double estimator_ms = 0.0;             ///< wall time of the estimator
  double age_s = 0.0;                    ///< capture to decision, s (fresh frames; else 0)
  geometry::Isometry3 est_H_T_M = geometry::Isometry3::Identity();  ///< estimate (if estimated)
  control::Setpoint setpoint;
  control::PoseError error;              ///< desired - estimated (when pose_used)
  control::AxisVoltages axis_v;          ///< v1..v4 decided this frame
  /// After mixing and dead-band compensation: what is sent to the thrusters (the simulator
  /// overwrites it with the voltages acting at the end of the period, after the latency).
  control::ThrusterVoltages thruster_v;
  /// Why the frame gave no estimate: the source's reason for a missing image, then the
  /// estimator's for a frame it refused ("; "-joined); empty when there is none.
  std::string problem;
};

}  // namespace stereodock::pipeline
