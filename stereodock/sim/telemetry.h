// One control period of a closed-loop run, as logged to the telemetry CSV (one row per
// 33 ms period) and used by the run summary. SI units throughout (m, rad, s, N, V);
// plots convert to mm and degrees.
#pragma once

#include <cstdint>

#include <array>
#include <string>

#include "stereodock/control/p_controller.h"
#include "stereodock/pipeline/frame_row.h"
#include "stereodock/world/world.h"

namespace stereodock::sim {

/// The shared perception and decision columns (pipeline::FrameRow: frame check, estimate,
/// state, setpoint, error, v1..v4, thruster voltages, here the ones acting at the end of the
/// period) and the simulator's truth and physics.
struct TelemetryRow : pipeline::FrameRow {
  geometry::Isometry3 true_H_T_M = geometry::Isometry3::Identity();  ///< simulator truth
  control::PoseError true_error;         ///< desired - true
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
