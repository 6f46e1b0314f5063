// Rigid-body hydrodynamics of the ROV (docs/vehicle.md; Fossen 2011, Handbook of Marine Craft
// Hydrodynamics and Motion Control, ch. 6-8 and 10): M ν̇ + C(ν)ν + D(ν_r)ν_r + g(η) = τ in the
// body frame V, integrated by fixed-step RK4. Thrusters, disturbances and contact are separate
// files that produce τ; this file only turns forces into motion (docs/vehicle.md).
//
// Frames: W is the pool frame of world.h (origin at the centre of the water surface, x_W
// towards the station wall, z_W down). V is the body frame at the centre of gravity
// (world.vehicle.cg_H), axes parallel to the camera frame H (x forward, y starboard, z down;
// SNAME). Body velocity ν = (u, v, w, p, q, r) is expressed in V.
#pragma once

#include <functional>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "stereodock/geometry/pose.h"

namespace stereodock::sim {

using Vec3 = geometry::Vec3;
using Mat3 = geometry::Mat3;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;

/// Hydrodynamic reference data of a published vehicle identification, from which
/// `VehicleParams` is scaled (docs/vehicle.md "Where the numbers come from").
/// Coefficients are positive magnitudes (Fossen's derivatives with the sign removed):
/// added mass (−X_u̇, −Y_v̇, −Z_ẇ in kg, −K_ṗ, −M_q̇, −N_ṙ in kg·m²), linear damping
/// (−X_u, −Y_v, −Z_w in N·s/m, −K_p, −M_q, −N_r in N·m·s/rad) and quadratic damping
/// (−X_|u|u … in N·s²/m², −K_|p|p … in N·m·s²/rad²).
struct ReferenceVehicle {
  double mass_kg = 0.0;
  double length_m = 0.0, width_m = 0.0, height_m = 0.0;  ///< bounding box along x, y, z
  Vec6 added_mass = Vec6::Zero();
  Vec6 linear_damping = Vec6::Zero();
  Vec6 quadratic_damping = Vec6::Zero();
};

/// BlueROV2 (standard frame, 0.457 L × 0.338 W × 0.254 H m, 11.5 kg) as identified by
/// C.-J. Wu, "6-DoF Modelling and Control of a Remotely Operated Vehicle", Flinders
/// University, 2018 (the parameter set most BlueROV2 simulators use).
ReferenceVehicle Wu2018BlueRov2();

/// BlueROV2 Heavy (0.457 L × 0.575 W × 0.254 H m, 13.5 kg) as identified and validated in a
/// test tank by M. von Benzon, F. F. Sørensen, E. Uth, J. Jouffroy, J. Liniger, S. Pedersen,
/// "An Open-Source Benchmark Simulator: Control of a BlueROV2 Underwater Robot", J. Mar. Sci.
/// Eng. 10(12):1898, 2022, Table A1.
ReferenceVehicle VonBenzon2022BlueRov2Heavy();

/// Principal moments of inertia (kg·m², about x, y, z) of a uniform box of `mass_kg` with
/// edges `length_m` (x), `width_m` (y), `height_m` (z).
Vec3 BoxInertia(double mass_kg, double length_m, double width_m, double height_m);

/// Vehicle parameters. Defaults: the paper's ROV (Table 1: 15 kg, 0.38 L × 0.28 W × 0.31 H m,
/// neutrally buoyant), hydrodynamics scaled from Wu2018BlueRov2() by `ScaledFrom` (the
/// literal defaults below are its output; a test keeps them equal).
struct VehicleParams {
  double mass_kg = 15.0;                 ///< rigid-body mass (paper Table 1)
  double length_m = 0.38, width_m = 0.28, height_m = 0.31;  ///< box (paper Table 1)
  /// Principal moments of inertia about the CG, kg·m² (uniform box of the dimensions above;
  /// products of inertia neglected: the vehicle is near-symmetric).
  Vec3 inertia_kg_m2{0.218125, 0.300625, 0.2785};
  /// Added mass, positive: (−X_u̇, −Y_v̇, −Z_ẇ) kg, (−K_ṗ, −M_q̇, −N_ṙ) kg·m².
  Vec6 added_mass = (Vec6() << 5.5913, 12.9836, 8.3296, 0.10200, 0.10238, 0.06949).finished();
  /// Linear damping, positive: (−X_u, −Y_v, −Z_w) N·s/m, (−K_p, −M_q, −N_r) N·m·s/rad.
  Vec6 linear_damping = (Vec6() << 4.0745, 6.3123, 3.5681, 0.05950, 0.05972, 0.04054).finished();
  /// Quadratic damping, positive: (−X_|u|u, …) N·s²/m², (−K_|p|p, …) N·m·s²/rad².
  Vec6 quadratic_damping = (Vec6() << 18.381, 21.981, 25.480, 1.3175, 1.3224, 0.8976).finished();
  double gravity_m_per_s2 = 9.81;
  /// Buoyancy, N. Default = weight (neutrally buoyant: our choice, docs/vehicle.md).
  double buoyancy_n = 15.0 * 9.81;
  /// Centre of buoyancy relative to the CG, in V, m. BG = 0.02 m above the CG makes roll
  /// and pitch self-righting (paper §5.3; the same BG as Wu 2018's BlueROV2).
  Vec3 cb_V{0.0, 0.0, -0.02};
  /// Include rigid-body and added-mass Coriolis/centripetal terms C_RB(ν)ν + C_A(ν_r)ν_r.
  bool coriolis = true;

  /// Scales the reference vehicle's hydrodynamics to a box `length_m` × `width_m` ×
  /// `height_m` of `mass_kg` (docs/vehicle.md): translational damping × A_i/A_i,ref
  /// (projected area normal to axis i, drag ½ρC_dA with the same C_d), translational added
  /// mass × (A_i/A_i,ref)^1.5 (a volume), rotational terms about axis i × (e_i/e_i,ref) ·
  /// (A_i/A_i,ref)² (strip theory: extent along the axis times the section's ℓ⁴). Rigid-body
  /// inertia from BoxInertia, neutrally buoyant, BG 0.02 m.
  static VehicleParams ScaledFrom(const ReferenceVehicle& ref, double mass_kg, double length_m,
                                  double width_m, double height_m);

  /// The simulator's default vehicle: the scaled BlueROV2 masses and inertias with the
  /// damping of a boxy, tethered open-frame ROV at low speed (docs/vehicle.md "The default
  /// vehicle"): quadratic terms from C_d ≈ 1.0–1.2 on the box's faces, linear terms 3–12×
  /// the BlueROV2 identification's. The paper found the water's damping sufficient for its
  /// P controller (§5.5) without giving data; with the BlueROV2-scaled damping the paper's
  /// P laws, one frame of latency and a 0.15 s thruster lag do not settle (measured there).
  static VehicleParams TetheredBoxRov();

  /// Rigid-body mass matrix M_RB about the CG (diagonal), kg and kg·m².
  Mat6 RigidBodyMass() const;
  /// M = M_RB + M_A.
  Mat6 TotalMass() const;

  bool IsValid(std::string* why) const;
};

/// The simulated vehicle's state.
struct VehicleState {
  Vec3 p_W = Vec3::Zero();  ///< CG (origin of V) in W, m
  Eigen::Quaterniond q_W_V = Eigen::Quaterniond::Identity();  ///< orientation of V in W
  Vec6 nu_V = Vec6::Zero();  ///< (u, v, w) m/s and (p, q, r) rad/s, in V

  geometry::Mat3 R_W_V() const { return q_W_V.toRotationMatrix(); }
  geometry::Isometry3 W_T_V() const;
  /// Velocity of the CG in W, m/s.
  Vec3 v_W() const;
  /// Velocity in W (m/s) of the body point at `r_V` (relative to the CG, in V).
  Vec3 PointVelocity_W(const Vec3& r_V) const;
  /// (roll, pitch, yaw) of V in W, rad (z-y-x, geometry::RollPitchYaw).
  Vec3 RollPitchYaw() const;
  bool IsFinite() const;
};

/// A generalised force (F_x, F_y, F_z in N, M_x, M_y, M_z in N·m) in V about the CG as a
/// function of time (s) and state; evaluated at every RK4 stage so that state-dependent
/// forces (contact springs, push springs) are integrated as accurately as the dynamics.
using WrenchFunction = std::function<Vec6(double t_s, const VehicleState& x)>;

/// Time derivative of VehicleState: ṗ_W, q̇ (w, x, y, z coefficients), ν̇.
struct VehicleStateDot {
  Vec3 p_dot_W = Vec3::Zero();
  Eigen::Vector4d q_dot_wxyz = Eigen::Vector4d::Zero();
  Vec6 nu_dot_V = Vec6::Zero();
};

/// The vehicle: parameters (const after construction) plus the mutable state and time.
///
/// Equations (Fossen 2011 eq. 10.1 with a current irrotational and constant in W):
///   ṗ_W = R ν₁,  q̇ = ½ q ⊗ (0, ω),
///   (M_RB + M_A) ν̇ = τ + M_A ν̇_c − C_RB(ν)ν − C_A(ν_r)ν_r − D(ν_r)ν_r − g(q),
/// with ν_r = ν − ν_c, ν_c = (Rᵀ v_c,W, 0), ν̇_c = (−ω × Rᵀ v_c,W, 0),
///   D(ν_r) = diag(D_lin) + diag(D_quad)·|ν_r|, and g from weight W at the CG and buoyancy B
///   at cb_V (both vertical in W).
class VehicleModel {
 public:
  /// `cg_H`: the CG in the camera frame H (world::VehicleGeometry::cg_H), which fixes
  /// V_T_H = translation(−cg_H). Throws std::invalid_argument if `params` is not valid.
  VehicleModel(const VehicleParams& params, const Vec3& cg_H);

  /// Largest step Advance takes by default, s (well under the 33 ms control period, and
  /// ≥ 20× shorter than the fastest contact-spring period; docs/vehicle.md).
  static constexpr double kDefaultSubstep_s = 0.005;
  /// Step sizes above this are refused (an invariant, not input): RK4 with the default
  /// contact stiffness would lose accuracy.
  static constexpr double kMaxStep_s = 0.01;

  // --- state ---------------------------------------------------------------------------
  const VehicleState& state() const { return state_; }
  /// Replaces the state (quaternion normalised). Checks that it is finite.
  void set_state(const VehicleState& x);
  /// Places the vehicle so that the camera frame H has pose `W_T_H`, at rest unless
  /// `nu_V` is given.
  void SetPose(const geometry::Isometry3& W_T_H, const Vec6& nu_V = Vec6::Zero());
  double time_s() const { return time_s_; }
  void set_time_s(double t_s) { time_s_ = t_s; }

  /// Pose of the body frame V (CG) and of the camera frame H in W.
  geometry::Isometry3 W_T_V() const { return state_.W_T_V(); }
  geometry::Isometry3 W_T_H() const { return W_T_H(state_); }
  geometry::Isometry3 W_T_H(const VehicleState& x) const;
  /// V_T_H: translation by −cg_H (V and H are parallel).
  const geometry::Isometry3& V_T_H() const { return V_T_H_; }
  const Vec3& cg_H() const { return cg_H_; }
  /// A point given in H, expressed relative to the CG in V: p_V = p_H − cg_H.
  Vec3 PointInV(const Vec3& p_H) const { return p_H - cg_H_; }

  // --- dynamics ------------------------------------------------------------------------
  /// The state derivative for generalised force `tau_V` (N, N·m, in V about the CG) and
  /// water current `current_W` (m/s, in W). Pure function of its arguments.
  VehicleStateDot Derivative(const VehicleState& x, const Vec6& tau_V,
                             const Vec3& current_W) const;

  /// One RK4 step of `dt_s` (0 < dt ≤ kMaxStep_s) with `tau_V` held constant. Advances
  /// time. tau_V and current_W must be finite (checked).
  void Step(const Vec6& tau_V, const Vec3& current_W, double dt_s);
  /// One RK4 step with the force re-evaluated at each stage, tau(t, x) with t the stage's
  /// time (time_s() .. time_s() + dt). The function must return finite values (checked).
  void Step(const WrenchFunction& tau_V, const Vec3& current_W, double dt_s);

  /// Integrates over `duration_s` in equal substeps no longer than `max_substep_s`.
  void Advance(const Vec6& tau_V, const Vec3& current_W, double duration_s,
               double max_substep_s = kDefaultSubstep_s);
  void Advance(const WrenchFunction& tau_V, const Vec3& current_W, double duration_s,
               double max_substep_s = kDefaultSubstep_s);

  /// Eigen expressions (`Vec6::Zero()`, `a + b`) as a constant force. Without these, such an
  /// argument would be ambiguous: Eigen 3.4's indexing operator() makes every expression look
  /// callable to std::function.
  template <typename Derived>
  void Step(const Eigen::MatrixBase<Derived>& tau_V, const Vec3& current_W, double dt_s) {
    Step(Vec6(tau_V), current_W, dt_s);
  }
  template <typename Derived>
  void Advance(const Eigen::MatrixBase<Derived>& tau_V, const Vec3& current_W, double duration_s,
               double max_substep_s = kDefaultSubstep_s) {
    Advance(Vec6(tau_V), current_W, duration_s, max_substep_s);
  }

  // --- diagnostics ---------------------------------------------------------------------
  /// Kinetic energy ½ ν_rᵀ M ν_r with ν_r relative to `current_W` (J).
  double KineticEnergy(const VehicleState& x, const Vec3& current_W = Vec3::Zero()) const;
  /// Potential energy of weight and buoyancy, J, zero with the CG at the surface, level.
  double PotentialEnergy(const VehicleState& x) const;
  /// Restoring generalised force g(q) (N, N·m, in V) as it appears on the left-hand side.
  Vec6 Restoring(const VehicleState& x) const;
  /// Hydrodynamic damping D(ν_r)ν_r (left-hand side), N and N·m in V.
  Vec6 Damping(const Vec6& nu_r_V) const;

  const VehicleParams& params() const { return params_; }

 private:
  VehicleParams params_;
  Vec3 cg_H_;
  geometry::Isometry3 V_T_H_;
  Mat6 mass_;      ///< M = M_RB + M_A
  Mat6 mass_inv_;  ///< M⁻¹ (M is symmetric positive definite)
  VehicleState state_;
  double time_s_ = 0.0;
};

}  // namespace stereodock::sim
