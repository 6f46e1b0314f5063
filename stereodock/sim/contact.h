// Contact of the vehicle with its surroundings (docs/docking.md "Docked", docs/vehicle.md):
// penalty spring-dampers that keep the docking rod out of the station's block face outside
// the hole, inside the hole's radial clearance and off the hole's bottom, and keep the
// vehicle's body box inside the pool (walls, floor, surface). Reports the force in V and the
// flags the runner logs and judges.
#pragma once

#include <array>
#include <string>

#include "stereodock/sim/vehicle_model.h"
#include "stereodock/world/world.h"

namespace stereodock::sim {

/// Penalty contact: normal force F_n = max(0, k·δ + c·δ̇) at each contact point, δ the
/// penetration (m) and δ̇ its rate, plus regularised Coulomb friction
/// F_t = −min(μ·F_n, c_t·|v_t|)·v_t/|v_t| against the tangential slip v_t (viscous below the
/// slip speed μF_n/c_t, which keeps it inside RK4's stability region). The rod's stiffness is
/// chosen so that the full surge thrust (9.8 N) penetrates 0.16 mm and lever-amplified loads
/// in the hole (tens of N) about a millimetre; with its damping the stiffest contact mode
/// stays inside RK4's stability region up to VehicleModel::kMaxStep_s (docs/vehicle.md).
struct ContactParams {
  double rod_stiffness_n_per_m = 60000.0;   ///< rod tip against the block, hole wall, bottom
  double rod_damping_n_s_per_m = 300.0;
  double pool_stiffness_n_per_m = 10000.0;  ///< body box corners against walls/floor/surface
  double pool_damping_n_s_per_m = 400.0;
  double friction_coefficient = 0.3;        ///< μ, wet plastic/aluminium on PVC or acrylic
  double friction_damping_n_s_per_m = 100.0;  ///< c_t, the regularisation's viscous slope
  bool rod_enabled = true;
  bool pool_enabled = true;

  bool IsValid(std::string* why) const;
};

/// Contact forces and what touches what, for one state.
struct ContactResult {
  Vec6 wrench_V = Vec6::Zero();  ///< total contact force and moment, N and N·m, V about the CG
  Vec3 rod_force_W = Vec3::Zero();   ///< sum of the rod's contact forces, N, in W
  Vec3 pool_force_W = Vec3::Zero();  ///< sum of the pool's contact forces, N, in W
  /// The geometric rod/hole classification of world::EvaluateRod (strict: a rod resting on
  /// the hole wall by the penalty's sub-millimetre penetration reads `collision` there).
  world::RodState rod;
  /// The rod tip is pressed against the docking block outside the hole (its front face, or
  /// its top, bottom or sides): a docking collision.
  bool rod_collision = false;
  /// The tip is past the face inside the hole (possibly touching its wall).
  bool rod_in_hole = false;
  bool rod_wall_contact = false;    ///< the rod presses on the hole wall (tip or mouth)
  bool rod_bottom_contact = false;  ///< the tip presses on the hole's bottom
  /// rod_in_hole and the tip at least the station's insertion depth past the face (docs/docking.md).
  bool docked = false;
  bool wall_contact = false;        ///< body or rod tip against a pool wall, floor or surface
  double rod_penetration_m = 0.0;   ///< deepest rod penetration this state
  double pool_penetration_m = 0.0;  ///< deepest body penetration into the pool boundary
};

/// The contact model of one scene. Pure: Evaluate depends only on the state, so it can run
/// at every RK4 stage inside a WrenchFunction.
class ContactModel {
 public:
  /// Copies `world`. The vehicle's V frame is at world.vehicle.cg_H, so the VehicleModel
  /// must be built with the same cg_H. Throws std::invalid_argument if `params` or `world`
  /// is not valid.
  explicit ContactModel(const world::World& world, const ContactParams& params = ContactParams());

  ContactResult Evaluate(const VehicleState& x) const;
  Vec6 Wrench_V(const VehicleState& x) const { return Evaluate(x).wrench_V; }

  const world::World& world() const { return world_; }
  const ContactParams& params() const { return params_; }

 private:
  world::World world_;
  ContactParams params_;
  geometry::Isometry3 M_T_W_;
  std::array<Vec3, 9> pool_points_V_;  ///< body box corners and the rod tip, relative to the CG
};

}  // namespace stereodock::sim
