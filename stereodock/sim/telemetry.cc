// Telemetry rows as CSV.
#include "stereodock/sim/telemetry.h"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace stereodock::sim {

namespace {

void Pose(std::ostringstream& os, const geometry::Isometry3& T) {
  const geometry::Vec3 p = T.translation();
  const geometry::Vec3 rpy = geometry::RollPitchYaw(T.rotation());
  os << ',' << p.x() << ',' << p.y() << ',' << p.z() << ',' << rpy.x() << ',' << rpy.y() << ','
     << rpy.z();
}

void Error(std::ostringstream& os, const control::PoseError& e) {
  os << ',' << e.x_m << ',' << e.y_m << ',' << e.z_m << ',' << e.yaw_rad;
}

}  // namespace

std::string CsvHeader() {
  return "t_s,state,state_letter,frame,estimated,detected,refined,predicted,spheres_used,pose_used,fitness,weakest_sphere_cover,generations,"
         "estimator_ms,"
         "true_x_m,true_y_m,true_z_m,true_roll_rad,true_pitch_rad,true_yaw_rad,"
         "est_x_m,est_y_m,est_z_m,est_roll_rad,est_pitch_rad,est_yaw_rad,"
         "xd_m,yd_m,zd_m,yawd_rad,"
         "ex_m,ey_m,ez_m,eyaw_rad,"
         "true_ex_m,true_ey_m,true_ez_m,true_eyaw_rad,"
         "v1_surge_v,v2_sway_v,v3_yaw_v,v4_heave_v,"
         "v_hl_v,v_hr_v,v_vert_v,v_lat_v,"
         "thrust_hl_n,thrust_hr_n,thrust_vert_n,thrust_lat_n,"
         "force_surge_n,force_sway_n,force_heave_n,torque_yaw_nm,"
         "veh_x_m,veh_y_m,veh_z_m,veh_roll_rad,veh_pitch_rad,veh_yaw_rad,"
         "rod_radial_m,rod_depth_m,rod_in_hole,rod_docked,collision,wall_contact,push_active,fault";
}

std::string FormatCsvRow(const TelemetryRow& r) {
  std::ostringstream os;
  os.precision(7);
  os << r.t_s << ',' << docking::DockingStateName(r.state) << ','
     << docking::DockingStateLetter(r.state) << ',' << estimation::FrameCheckName(r.frame) << ','
     << int(r.estimated) << ',' << int(r.detected) << ',' << int(r.refined) << ',' << int(r.predicted) << ','
     << r.spheres_used << ','
     << int(r.pose_used) << ',' << r.fitness << ',' << r.weakest_sphere_cover << ',' << r.generations << ','
     << r.estimator_ms;
  Pose(os, r.true_H_T_M);
  if (r.estimated) {
    Pose(os, r.est_H_T_M);
  } else {
    os << ",nan,nan,nan,nan,nan,nan";
  }
  os << ',' << r.setpoint.x_m << ',' << r.setpoint.y_m << ',' << r.setpoint.z_m << ','
     << r.setpoint.yaw_rad;
  if (r.pose_used) {
    Error(os, r.error);
  } else {
    os << ",nan,nan,nan,nan";
  }
  Error(os, r.true_error);
  os << ',' << r.axis_v.surge_v << ',' << r.axis_v.sway_v << ',' << r.axis_v.yaw_v << ','
     << r.axis_v.heave_v;
  os << ',' << r.thruster_v.horizontal_left_v << ',' << r.thruster_v.horizontal_right_v << ','
     << r.thruster_v.vertical_v << ',' << r.thruster_v.lateral_v;
  for (double f : r.thrust_n) os << ',' << f;
  for (double f : r.axis_force) os << ',' << f;
  Pose(os, r.W_T_H);
  os << ',' << r.rod.radial_m << ',' << r.rod.depth_m << ',' << int(r.rod.in_hole) << ','
     << int(r.rod.docked) << ',' << int(r.collision) << ',' << int(r.wall_contact) << ','
     << int(r.push_active) << ',' << (r.fault.empty() ? "none" : r.fault);
  return os.str();
}

}  // namespace stereodock::sim
