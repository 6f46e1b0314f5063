// The shared telemetry columns as CSV.
#include "stereodock/pipeline/telemetry_csv.h"

namespace stereodock::pipeline {

const char* ColumnNames(SharedColumns group) {
  switch (group) {
    case SharedColumns::kIndex: return "frame_index";
    case SharedColumns::kDecision:
      return "t_s,state,state_letter,frame,estimated,detected,refined,predicted,spheres_used,pose_used,fitness,"
             "weakest_sphere_cover,generations,estimator_ms";
    case SharedColumns::kAge: return "age_ms";
    case SharedColumns::kEstimate: return "est_x_m,est_y_m,est_z_m,est_roll_rad,est_pitch_rad,est_yaw_rad";
    case SharedColumns::kSetpointError: return "xd_m,yd_m,zd_m,yawd_rad,ex_m,ey_m,ez_m,eyaw_rad";
    case SharedColumns::kVoltages: return "v1_surge_v,v2_sway_v,v3_yaw_v,v4_heave_v,v_hl_v,v_hr_v,v_vert_v,v_lat_v";
    case SharedColumns::kProblem: return "problem";
  }
  return "";
}

void WritePose(std::ostream& os, const geometry::Isometry3& T) {
  const geometry::Vec3 p = T.translation();
  const geometry::Vec3 rpy = geometry::RollPitchYaw(T.rotation());
  os << ',' << p.x() << ',' << p.y() << ',' << p.z() << ',' << rpy.x() << ',' << rpy.y() << ',' << rpy.z();
}

void WriteColumns(SharedColumns group, std::ostream& os, const FrameRow& r) {
  switch (group) {
    case SharedColumns::kIndex:
      os << ',' << r.index;
      return;
    case SharedColumns::kDecision:
      os << ',' << r.t_s << ',' << docking::DockingStateName(r.state) << ',' << docking::DockingStateLetter(r.state)
         << ',' << estimation::FrameCheckName(r.frame) << ',' << int(r.estimated) << ',' << int(r.detected) << ','
         << int(r.refined) << ',' << int(r.predicted) << ',' << r.spheres_used << ',' << int(r.pose_used) << ','
         << r.fitness << ',' << r.weakest_sphere_cover << ',' << r.generations << ',' << r.estimator_ms;
      return;
    case SharedColumns::kAge:
      os << ',' << 1e3 * r.age_s;
      return;
    case SharedColumns::kEstimate:
      if (r.estimated) {
        WritePose(os, r.est_H_T_M);
      } else {
        os << ",nan,nan,nan,nan,nan,nan";
      }
      return;
    case SharedColumns::kSetpointError:
      os << ',' << r.setpoint.x_m << ',' << r.setpoint.y_m << ',' << r.setpoint.z_m << ',' << r.setpoint.yaw_rad;
      if (r.pose_used) {
        os << ',' << r.error.x_m << ',' << r.error.y_m << ',' << r.error.z_m << ',' << r.error.yaw_rad;
      } else {
        os << ",nan,nan,nan,nan";
      }
      return;
    case SharedColumns::kVoltages:
      os << ',' << r.axis_v.surge_v << ',' << r.axis_v.sway_v << ',' << r.axis_v.yaw_v << ',' << r.axis_v.heave_v;
      os << ',' << r.thruster_v.horizontal_left_v << ',' << r.thruster_v.horizontal_right_v << ','
         << r.thruster_v.vertical_v << ',' << r.thruster_v.lateral_v;
      return;
    case SharedColumns::kProblem:
      // The reason as one CSV field: quoted, inner quotes doubled, newlines as spaces.
      if (r.problem.empty()) {
        os << ",none";
      } else {
        os << ",\"";
        for (char ch : r.problem) os << (ch == '"' ? std::string("\"\"") : std::string(1, ch == '\n' ? ' ' : ch));
        os << '"';
      }
      return;
  }
}

const CsvLayout<FrameRow>& FrameCsv() {
  static const CsvLayout<FrameRow> layout({
      Shared<FrameRow>(SharedColumns::kIndex),
      Shared<FrameRow>(SharedColumns::kDecision),
      Shared<FrameRow>(SharedColumns::kAge),
      Shared<FrameRow>(SharedColumns::kEstimate),
      Shared<FrameRow>(SharedColumns::kSetpointError),
      Shared<FrameRow>(SharedColumns::kVoltages),
      Shared<FrameRow>(SharedColumns::kProblem),
  });
  return layout;
}

}  // namespace stereodock::pipeline
