// Telemetry rows as CSV: pipeline/telemetry_csv.h's shared columns and the simulator's.
#include "stereodock/sim/telemetry.h"

#include "stereodock/pipeline/telemetry_csv.h"

namespace stereodock::sim {

namespace {

using pipeline::Shared;
using pipeline::SharedColumns;

void Error(std::ostream& os, const control::PoseError& e) {
  os << ',' << e.x_m << ',' << e.y_m << ',' << e.z_m << ',' << e.yaw_rad;
}

void Physics(std::ostream& os, const TelemetryRow& r) {
  for (double f : r.thrust_n) os << ',' << f;
  for (double f : r.axis_force) os << ',' << f;
  pipeline::WritePose(os, r.W_T_H);
  os << ',' << r.rod.radial_m << ',' << r.rod.depth_m << ',' << int(r.rod.in_hole) << ','
     << int(r.rod.docked) << ',' << int(r.collision) << ',' << int(r.wall_contact) << ','
     << int(r.push_active) << ',' << (r.fault.empty() ? "none" : r.fault);
}

// The shared columns of the camera runtime's telemetry (without its frame index, pose age
// and problem) with the truth and physics between and after them, in the order the
// simulator's telemetry.csv has always had.
const pipeline::CsvLayout<TelemetryRow>& Layout() {
  static const pipeline::CsvLayout<TelemetryRow> layout({
      Shared<TelemetryRow>(SharedColumns::kDecision),
      {"true_x_m,true_y_m,true_z_m,true_roll_rad,true_pitch_rad,true_yaw_rad",
       [](std::ostream& os, const TelemetryRow& r) { pipeline::WritePose(os, r.true_H_T_M); }},
      Shared<TelemetryRow>(SharedColumns::kEstimate),
      Shared<TelemetryRow>(SharedColumns::kSetpointError),
      {"true_ex_m,true_ey_m,true_ez_m,true_eyaw_rad",
       [](std::ostream& os, const TelemetryRow& r) { Error(os, r.true_error); }},
      Shared<TelemetryRow>(SharedColumns::kVoltages),
      {"thrust_hl_n,thrust_hr_n,thrust_vert_n,thrust_lat_n,"
       "force_surge_n,force_sway_n,force_heave_n,torque_yaw_nm,"
       "veh_x_m,veh_y_m,veh_z_m,veh_roll_rad,veh_pitch_rad,veh_yaw_rad,"
       "rod_radial_m,rod_depth_m,rod_in_hole,rod_docked,collision,wall_contact,push_active,fault",
       Physics},
  });
  return layout;
}

}  // namespace

std::string CsvHeader() { return Layout().Header(); }

std::string FormatCsvRow(const TelemetryRow& r) { return Layout().Format(r); }

}  // namespace stereodock::sim
