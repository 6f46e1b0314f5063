// Rigid poses and the paper's orientation parameters (paper §4.2.2, docs/frames.md).
// Convention (Sophus/Drake style): A_T_B maps coordinates in frame B to frame A,
// p_A = A_T_B * p_B. All lengths in metres, all angles in radians.
#pragma once

#include <Eigen/Geometry>

namespace stereodock::geometry {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Isometry3 = Eigen::Isometry3d;

/// A pose as the paper's GA encodes it: position (m) and the vector part
/// epsilon = (ε1, ε2, ε3) of a unit quaternion q = (η, ε), η = sqrt(1 - |ε|²) >= 0.
struct PoseParams {
  Vec3 position_m = Vec3::Zero();
  Vec3 epsilon = Vec3::Zero();
};

/// Unit quaternion with vector part `epsilon` and scalar part η = sqrt(1 - |ε|²) >= 0.
/// |ε| > 1 is clamped onto the unit sphere (η = 0).
Eigen::Quaterniond QuaternionFromEpsilon(const Vec3& epsilon);

/// The rigid transform described by `p`.
Isometry3 ToIsometry(const PoseParams& p);

/// The parameters of `T`, with the quaternion sign chosen so that η >= 0.
PoseParams FromIsometry(const Isometry3& T);

/// Rotation from roll, pitch, yaw (rad) in the SNAME/Fossen z-y-x order:
/// R = Rz(yaw) * Ry(pitch) * Rx(roll).
Mat3 RotationFromRollPitchYaw(double roll, double pitch, double yaw);

/// (roll, pitch, yaw) in rad of R, inverse of RotationFromRollPitchYaw for |pitch| < π/2.
Vec3 RollPitchYaw(const Mat3& R);

/// Angle (rad, in [0, π]) of the relative rotation a^T b.
double RotationAngleBetween(const Mat3& a, const Mat3& b);

/// Build A_T_B from a rotation and a translation.
Isometry3 MakeIsometry(const Mat3& R, const Vec3& t);

/// D^s = exp(s · log D) on SE(3): the rigid motion D (a rotation by θ ≤ π about a fixed axis
/// and the matching screw translation) carried out s times; s = 0 gives the identity, s = 1
/// gives D, and D^a · D^b = D^(a+b). Used to extrapolate a motion seen between two frames.
Isometry3 PowerOfMotion(const Isometry3& D, double s);

}  // namespace stereodock::geometry
