// The docking loop on recorded or live stereo images.
#include "stereodock/runtime/camera_loop.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace stereodock::runtime {

namespace {

const CameraLoopOptions& Checked(const CameraLoopOptions& o) {
  if (!(o.period_s > 0.0 && std::isfinite(o.period_s))) throw std::invalid_argument("period_s must be finite and positive");
  return o;
}

}  // namespace

CameraLoop::CameraLoop(const geometry::StereoRig& rig, const marker::MarkerModel& marker,
                       const CameraLoopOptions& options)
    : options_(Checked(options)),
      step_(rig, marker, options.pipeline, options.live ? pipeline::AgeClock::kSteady : pipeline::AgeClock::kCharged) {}

const CameraRow& CameraLoop::Process(const io::StereoFrame& f) {
  pipeline::StepFrame frame;
  frame.index = f.index;
  frame.t_s = f.t_s;
  frame.left = f.left;
  frame.right = f.right;
  frame.problem = f.problem;
  // The period since the previous frame (the first: the nominal one).
  double dt = options_.period_s;
  if (have_last_) {
    if (options_.live && f.t_s > last_t_s_) dt = f.t_s - last_t_s_;
    if (!options_.live && f.index > last_index_) dt = static_cast<double>(f.index - last_index_) * options_.period_s;
  }
  last_t_s_ = f.t_s;
  last_index_ = f.index;
  have_last_ = true;
  return step_.Step(frame, dt);
}

std::string CameraCsvHeader() {
  return "frame_index,t_s,state,state_letter,frame,estimated,detected,refined,predicted,spheres_used,pose_used,fitness,"
         "weakest_sphere_cover,generations,estimator_ms,age_ms,"
         "est_x_m,est_y_m,est_z_m,est_roll_rad,est_pitch_rad,est_yaw_rad,"
         "xd_m,yd_m,zd_m,yawd_rad,"
         "ex_m,ey_m,ez_m,eyaw_rad,"
         "v1_surge_v,v2_sway_v,v3_yaw_v,v4_heave_v,"
         "v_hl_v,v_hr_v,v_vert_v,v_lat_v,problem";
}

std::string FormatCameraCsvRow(const CameraRow& r) {
  std::ostringstream os;
  os.precision(7);
  os << r.index << ',' << r.t_s << ',' << docking::DockingStateName(r.state) << ','
     << docking::DockingStateLetter(r.state) << ',' << estimation::FrameCheckName(r.frame) << ','
     << int(r.estimated) << ',' << int(r.detected) << ',' << int(r.refined) << ',' << int(r.predicted) << ','
     << r.spheres_used << ','
     << int(r.pose_used) << ',' << r.fitness << ',' << r.weakest_sphere_cover << ',' << r.generations << ',' << r.estimator_ms << ','
     << 1e3 * r.age_s;
  if (r.estimated) {
    const geometry::Vec3 p = r.est_H_T_M.translation();
    const geometry::Vec3 rpy = geometry::RollPitchYaw(r.est_H_T_M.rotation());
    os << ',' << p.x() << ',' << p.y() << ',' << p.z() << ',' << rpy.x() << ',' << rpy.y() << ',' << rpy.z();
  } else {
    os << ",nan,nan,nan,nan,nan,nan";
  }
  os << ',' << r.setpoint.x_m << ',' << r.setpoint.y_m << ',' << r.setpoint.z_m << ',' << r.setpoint.yaw_rad;
  if (r.pose_used) {
    os << ',' << r.error.x_m << ',' << r.error.y_m << ',' << r.error.z_m << ',' << r.error.yaw_rad;
  } else {
    os << ",nan,nan,nan,nan";
  }
  os << ',' << r.axis_v.surge_v << ',' << r.axis_v.sway_v << ',' << r.axis_v.yaw_v << ',' << r.axis_v.heave_v;
  os << ',' << r.thruster_v.horizontal_left_v << ',' << r.thruster_v.horizontal_right_v << ',' << r.thruster_v.vertical_v
     << ',' << r.thruster_v.lateral_v << ',';
  // The reason as one CSV field: quoted, inner quotes doubled.
  if (r.problem.empty()) {
    os << "none";
  } else {
    os << '"';
    for (char ch : r.problem) os << (ch == '"' ? std::string("\"\"") : std::string(1, ch == '\n' ? ' ' : ch));
    os << '"';
  }
  return os.str();
}

}  // namespace stereodock::runtime
