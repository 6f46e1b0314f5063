// One control period of a closed-loop run, as logged to the telemetry CSV (one row per
// 33 ms period) and used by the run summary. SI units throughout (m, rad, s, N, V);
// plots convert to mm and degrees.
#pragma once

#include <cstdint>

#include <array>
#include <string>

#include "stereodock/control/p_controller.h"
#include "stereodock/docking/docking_state_machine.h"
#include "stereodock/estimation/frame_guard.h"
#include "stereodock/world/world.h"

namespace stereodock::sim {

struct TelemetryRow {
  double t_s = 0.0;                      ///< capture time of the frame
  docking::DockingState state = docking::DockingState::kApproach;  ///< after this period's update
  estimation::FrameCheck frame = estimation::FrameCheck::kFresh;
  bool estimated = false;                ///< the estimator ran on this frame
  bool detected = false;
  bool refined = false;
  bool predicted = false;                ///< FrameEstimate::predicted (a motion prediction joined the GA)
  /// Bit i set when marker sphere i carried the refined pose (all bits: a full pose; one
  /// missing: the partial pose of docs/occlusion.md); 0 when the pose is not refined.
  std::uint32_t spheres_used = 0;
  bool pose_used = false;                ///< thrust was computed from this frame's pose
  double fitness = 0.0;
  double weakest_sphere_cover = 0.0;   ///< FrameEstimate::weakest_sphere_cover (if estimated)
  int generations = 0;
  double estimator_ms = 0.0;             ///< wall time of the estimator
  geometry::Isometry3 true_H_T_M = geometry::Isometry3::Identity();  ///< simulator truth
  geometry::Isometry3 est_H_T_M = geometry::Isometry3::Identity();   ///< estimate (if estimated)
  control::Setpoint setpoint;
  control::PoseError error;              ///< desired - estimated (NaN when no pose used)
  control::PoseError true_error;         ///< desired - true
  control::AxisVoltages axis_v;          ///< v1..v4 decided this period
  control::ThrusterVoltages thruster_v;  ///< after mixing
  std::array<double, 4> thrust_n{};      ///< horizontal left, horizontal right, vertical, lateral
  std::array<double, 4> axis_force{};    ///< surge N, sway N, heave N, yaw N·m (thrusters, in V)
  geometry::Isometry3 W_T_H = geometry::Isometry3::Identity();  ///< true vehicle (camera frame) pose
  world::RodState rod;
  bool collision = false;                ///< rod against the station outside the hole this period
  bool wall_contact = false;
  bool push_active = false;
  std::string fault;                     ///< active injected faults, ';'-separated ("" = none)
};

/// CSV header matching `FormatCsvRow`.
std::string CsvHeader();
/// One CSV line (no newline).
std::string FormatCsvRow(const TelemetryRow& r);

}  // namespace stereodock::sim
