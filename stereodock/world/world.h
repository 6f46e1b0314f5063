// The physical scene the vehicle docks in (docs/parameters.md "World", docs/docking.md): the pool, the docking station
// (the marker on its arms, the block with the docking hole) and the vehicle's own geometry
// (cameras' frame H, centre of gravity, the docking rod, LEDs). Shared by the renderer (what
// it looks like) and the simulator (where contact and docking success are judged).
//
// World frame W: origin at the centre of the water surface, x_W towards the station wall
// along the pool's 3 m side, y_W across (2 m), z_W down (depth 0.75 m).
#pragma once

#include <string>

#include "stereodock/geometry/pose.h"
#include "stereodock/marker/marker_model.h"

namespace stereodock::world {

/// Axis-aligned water volume x in [-length/2, length/2], y in [-width/2, width/2],
/// z in [0, depth] (W).
struct Pool {
  double length_m = 3.0;  ///< along x_W (paper §5.3: 3 m)
  double width_m = 2.0;   ///< along y_W (2 m)
  double depth_m = 0.75;  ///< water depth along z_W
  bool Contains(const geometry::Vec3& p_W, double margin_m = 0.0) const;
};

/// The docking station, described in the marker frame M (x_M away from the vehicle at
/// alignment). The hole's axis is parallel to x_M; its entrance is on the block's front
/// face at x_M = face_x_m.
struct DockingStation {
  geometry::Isometry3 W_T_M = geometry::Isometry3::Identity();  ///< marker pose in the pool
  double face_x_m = -0.16;               ///< front face of the block (towards the vehicle)
  double back_x_m = 0.10;                ///< back of the block (mounting plate)
  double block_y_min_m = 0.12, block_y_max_m = 0.28;  ///< block extent across, in M
  double block_z_min_m = -0.01, block_z_max_m = 0.145;
  double hole_y_m = 0.20, hole_z_m = 0.067;  ///< hole axis in M (see DefaultWorld)
  double hole_radius_m = 0.035;          ///< paper §3.3
  double hole_depth_m = 0.15;
  double insertion_depth_m = 0.05;       ///< rod tip this far past the face = docked
  double arm_radius_m = 0.004;           ///< grey arms from the origin of M to each sphere
  double post_radius_m = 0.008;          ///< grey post from the origin of M to the plate
};

/// The vehicle's geometry in its camera frame H.
struct VehicleGeometry {
  geometry::Vec3 cg_H{-0.19, 0.0, 0.05};     ///< centre of gravity (body frame V origin)
  geometry::Vec3 rod_base_H{-0.05, 0.20, 0.0};  ///< docking rod on the right side
  geometry::Vec3 rod_tip_H{0.25, 0.20, 0.0};
  double rod_radius_m = 0.008;              ///< ours (docs/parameters.md "World")
  geometry::Vec3 body_min_H{-0.38, -0.14, -0.10};  ///< 0.38 L x 0.28 W x 0.31 H box
  geometry::Vec3 body_max_H{0.0, 0.14, 0.21};
  geometry::Vec3 led_left_H{0.0, -0.10, -0.06};   ///< two 5.8 W LEDs (paper Table 1)
  geometry::Vec3 led_right_H{0.0, 0.10, -0.06};
};

struct World {
  Pool pool;
  DockingStation station;
  marker::MarkerModel marker = marker::MarkerModel::Default();
  VehicleGeometry vehicle;

  bool IsValid(std::string* why) const;
};

/// The default scene: the station near the far wall at mid depth, marker upright and
/// facing -x_W; the hole placed so that at the docked relative pose (marker at x = 0.350,
/// y = 0, z = -0.067 m in H, M parallel to H) the rod's axis is the hole's axis and its tip
/// is 0.06 m past the face (0.01 m beyond the required insertion depth).
World DefaultWorld();

/// Where the rod tip is relative to the hole, for the true relative pose M_T_H.
struct RodState {
  geometry::Vec3 tip_M = geometry::Vec3::Zero();  ///< rod tip in M
  double radial_m = 0.0;      ///< tip distance from the hole axis
  double depth_m = 0.0;       ///< tip distance past the face (negative: before it)
  bool past_face = false;     ///< depth > 0
  bool in_hole = false;       ///< past the face within radial clearance (hole r - rod r)
  bool collision = false;     ///< past the face outside the clearance (face or hole wall)
  bool docked = false;        ///< in_hole and depth >= insertion depth
};
RodState EvaluateRod(const World& world, const geometry::Isometry3& M_T_H);

/// Relative pose of the marker in H given both poses in W.
geometry::Isometry3 RelativeMarkerPose(const geometry::Isometry3& W_T_H,
                                       const geometry::Isometry3& W_T_M);

}  // namespace stereodock::world
