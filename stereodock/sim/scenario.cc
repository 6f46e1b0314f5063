// Scenario validation.
#include "stereodock/sim/scenario.h"

#include <cmath>
#include <sstream>

#include "stereodock/render/scene_renderer.h"
#include "stereodock/sim/image_fields.h"

namespace stereodock::sim {

const char* RunModeName(RunMode m) { return m == RunMode::kDock ? "dock" : "regulate"; }

const char* CameraSelName(CameraSel c) {
  switch (c) {
    case CameraSel::kLeft: return "left";
    case CameraSel::kRight: return "right";
    case CameraSel::kBoth: return "both";
  }
  return "both";
}

bool Scenario::IsValid(std::string* field, std::string* why) const {
  auto fail = [&](const std::string& f, const std::string& m) {
    if (field) *field = f;
    if (why) *why = m;
    return false;
  };
  std::string w;
  if (name.empty()) return fail("name", "must not be empty");
  if (!(duration_s > 0.0 && std::isfinite(duration_s))) return fail("duration_s", "must be positive");
  if (!(stop_after_docked_s >= 0.0)) return fail("stop_after_docked_s", "must not be negative");
  if (!(control_period_s > 0.0)) return fail("control_period_s", "must be positive");
  if (physics_substeps < 1 || control_period_s / physics_substeps > VehicleModel::kMaxStep_s)
    return fail("physics_substeps", "physics step must be at most 10 ms");
  // The vehicle's body box must start inside the water, clear of the walls.
  const auto& v = world.vehicle;
  for (int k = 0; k < 8; ++k) {
    const geometry::Vec3 c_H((k & 1) ? v.body_max_H.x() : v.body_min_H.x(),
                             (k & 2) ? v.body_max_H.y() : v.body_min_H.y(),
                             (k & 4) ? v.body_max_H.z() : v.body_min_H.z());
    if (!world.pool.Contains(start_W_T_H * c_H, 0.0)) {
      std::ostringstream os;
      const geometry::Vec3 p = start_W_T_H.translation();
      os << "vehicle at (" << p.x() << ", " << p.y() << ", " << p.z()
         << ") m would be outside the pool (x within ±" << 0.5 * world.pool.length_m << ", y within ±"
         << 0.5 * world.pool.width_m << ", z in 0.." << world.pool.depth_m << " m, body included)";
      return fail("start.position_m", os.str());
    }
  }
  if (!world.pool.Contains(world.station.W_T_M.translation(), 0.05))
    return fail("marker_pose.position_m", "marker must be inside the pool, 0.05 m from its walls");
  // The vehicle must start in front of the station's face.
  const geometry::Isometry3 M_T_H = world.station.W_T_M.inverse() * start_W_T_H;
  if ((M_T_H * v.rod_tip_H).x() > world.station.face_x_m)
    return fail("start.position_m", "vehicle starts at or beyond the docking station's face");
  if (!world.IsValid(&w)) return fail("world", w);
  if (!vehicle.IsValid(&w)) return fail("vehicle", w);
  if (!thruster.IsValid(&w)) return fail("thruster", w);
  if (!contact.IsValid(&w)) return fail("contact", w);
  // The estimator, controller and docking sections: the pipeline's own checks.
  if (std::string f; !PipelineOptionsOf(*this).IsValid(&f, &w)) return fail(f, w);
  if (!disturbances.IsValid(&w)) return fail("disturbances", w);
  if (image_disturbances.occluders.size() + image_disturbances.distractors.size() >
      static_cast<std::size_t>(render::SceneRenderer::kMaxOccluders))
    return fail("disturbances.distractors", "at most " + std::to_string(render::SceneRenderer::kMaxOccluders) +
                                                " occluders and distractors in all");
  for (std::size_t i = 0; i < image_disturbances.distractors.size(); ++i) {
    const auto& d = image_disturbances.distractors[i];
    const std::string f = "disturbances.distractors[" + std::to_string(i) + "]";
    if (!world.pool.Contains(d.center_W, d.radius_m)) {
      std::ostringstream os;
      os << "a ball of radius " << d.radius_m << " m at (" << d.center_W.x() << ", " << d.center_W.y() << ", "
         << d.center_W.z() << ") m would be outside the pool (x within ±" << 0.5 * world.pool.length_m
         << ", y within ±" << 0.5 * world.pool.width_m << ", z in 0.." << world.pool.depth_m << " m)";
      return fail(f + ".position_m", os.str());
    }
  }
  if (!(camera.drop_probability >= 0.0 && camera.drop_probability <= 1.0))
    return fail("faults.camera.drop_probability", "must be in 0..1");
  if (std::string f; !params::CheckFields(ImageFields(), image, &f, &w)) return fail("image." + f, w);
  if (std::string f; !mismatch.calibration.IsValid(&f, &w)) return fail("mismatch.calibration." + f, w);
  if (std::string f; !mismatch.marker.IsValid(world.marker, &f, &w)) return fail("mismatch.marker." + f, w);
  return true;
}

pipeline::PipelineOptions PipelineOptionsOf(const Scenario& s) {
  pipeline::PipelineOptions o;
  o.estimator = s.estimator;
  o.controller = s.controller;
  o.docking = s.docking;
  o.docking.dock_enabled = s.mode == RunMode::kDock;
  o.guard = s.frame_guard;
  o.seed = s.seed;
  return o;
}

}  // namespace stereodock::sim
