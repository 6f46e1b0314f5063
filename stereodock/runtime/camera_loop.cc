// The docking loop on recorded or live stereo images.
#include "stereodock/runtime/camera_loop.h"

#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace stereodock::runtime {

namespace {

double SteadySeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

estimation::FrameGuard MakeGuard(const estimation::FrameGuardOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) throw std::invalid_argument("frame guard: " + why);
  return estimation::FrameGuard(o);
}

}  // namespace

CameraLoopOptions CameraLoopOptionsFrom(const sim::Scenario& s) {
  CameraLoopOptions o;
  o.kind = s.estimator.kind;
  o.rmga = s.estimator.options;
  o.blob = s.estimator.blob;
  o.budget = s.estimator.budget;
  o.latency_s = s.estimator.latency_s;
  o.seed = s.seed;
  o.controller = s.controller;
  o.docking = s.docking;
  o.docking.dock_enabled = s.mode == sim::RunMode::kDock;  // as sim::ClosedLoop
  o.period_s = s.control_period_s;
  return o;
}

CameraLoop::CameraLoop(const geometry::StereoRig& rig, const marker::MarkerModel& marker,
                       const CameraLoopOptions& options)
    : options_(options),
      estimator_(estimation::AnyEstimator::Make(options.kind, rig, marker, options.rmga, options.blob, options.seed)),
      sm_(options.docking, control::PController(options.controller)),
      guard_(MakeGuard(options.guard)) {
  if (!(options.latency_s >= 0.0 && std::isfinite(options.latency_s)))
    throw std::invalid_argument("latency_s must be finite and non-negative");
  if (!(options.period_s > 0.0 && std::isfinite(options.period_s)))
    throw std::invalid_argument("period_s must be finite and positive");
}

const CameraRow& CameraLoop::Process(const io::StereoFrame& f) {
  CameraRow& row = row_;
  row = CameraRow{};
  row.index = f.index;
  row.t_s = f.t_s;
  row.problem = f.problem;
  docking::Measurement m;
  m.time_s = f.t_s;
  row.frame = guard_.Check(f.left, f.right, f.t_s);
  if (row.frame == estimation::FrameCheck::kFresh) {
    const estimation::FrameEstimate e = estimator_.ProcessFrame(f.left, f.right, options_.budget, f.t_s);
    row.estimated = e.status == estimation::FrameStatus::kOk;
    if (!row.estimated) row.problem = row.problem.empty() ? e.message : row.problem + "; " + e.message;
    row.detected = e.detected;
    row.refined = e.refined;
    row.predicted = e.predicted;
    row.spheres_used = e.refined ? e.spheres_used : 0u;
    row.fitness = e.fitness;
    row.weakest_sphere_cover = e.weakest_sphere_cover;
    row.generations = e.generations;
    row.estimator_ms = 1e3 * e.total_s;
    row.est_H_T_M = e.H_T_M;
    if (options_.live) {
      row.age_s = SteadySeconds() - f.t_s;
    } else {
      row.age_s = options_.budget.generations > 0 ? options_.latency_s : e.total_s;
    }
    m.valid = row.estimated;
    m.detected = e.detected;
    m.fitness = e.fitness;
    m.weakest_sphere_cover = e.weakest_sphere_cover;
    m.H_T_M = e.H_T_M;
    m.age_s = row.age_s;
  }
  // The period since the previous frame (the first: the nominal one).
  double dt = options_.period_s;
  if (have_last_) {
    if (options_.live && f.t_s > last_t_s_) dt = f.t_s - last_t_s_;
    if (!options_.live && f.index > last_index_) dt = static_cast<double>(f.index - last_index_) * options_.period_s;
  }
  last_t_s_ = f.t_s;
  last_index_ = f.index;
  have_last_ = true;
  row.command = sm_.Update(m, dt);
  return row;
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
  const auto& c = r.command;
  os << r.index << ',' << r.t_s << ',' << docking::DockingStateName(c.state) << ','
     << docking::DockingStateLetter(c.state) << ',' << estimation::FrameCheckName(r.frame) << ','
     << int(r.estimated) << ',' << int(r.detected) << ',' << int(r.refined) << ',' << int(r.predicted) << ','
     << r.spheres_used << ','
     << int(c.pose_used) << ',' << r.fitness << ',' << r.weakest_sphere_cover << ',' << r.generations << ',' << r.estimator_ms << ','
     << 1e3 * r.age_s;
  if (r.estimated) {
    const geometry::Vec3 p = r.est_H_T_M.translation();
    const geometry::Vec3 rpy = geometry::RollPitchYaw(r.est_H_T_M.rotation());
    os << ',' << p.x() << ',' << p.y() << ',' << p.z() << ',' << rpy.x() << ',' << rpy.y() << ',' << rpy.z();
  } else {
    os << ",nan,nan,nan,nan,nan,nan";
  }
  os << ',' << c.setpoint.x_m << ',' << c.setpoint.y_m << ',' << c.setpoint.z_m << ',' << c.setpoint.yaw_rad;
  if (c.pose_used) {
    os << ',' << c.error.x_m << ',' << c.error.y_m << ',' << c.error.z_m << ',' << c.error.yaw_rad;
  } else {
    os << ",nan,nan,nan,nan";
  }
  os << ',' << c.voltages.surge_v << ',' << c.voltages.sway_v << ',' << c.voltages.yaw_v << ',' << c.voltages.heave_v;
  os << ',' << c.thrusters.horizontal_left_v << ',' << c.thrusters.horizontal_right_v << ',' << c.thrusters.vertical_v
     << ',' << c.thrusters.lateral_v << ',';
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
