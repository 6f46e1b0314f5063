// Stereo rig: two calibrated cameras and the vehicle frame H defined from the calibration.
// OpenCV stereo convention: X_R = R * X_L + T (docs/files.md). H (the paper's Σ_H) has the left
// camera's axes relabelled to x forward, y starboard, z down (x_H = z_L, y_H = x_L,
// z_H = y_L) and its origin at the midpoint of the two camera centres.
#pragma once

#include <string>

#include "stereodock/geometry/camera.h"

namespace stereodock::geometry {

enum class Side { kLeft = 0, kRight = 1 };
inline constexpr Side kSides[2] = {Side::kLeft, Side::kRight};
inline const char* SideName(Side s) { return s == Side::kLeft ? "left" : "right"; }

/// Rotation H_R_L taking left-camera axes to vehicle axes (x_H = z_L, y_H = x_L, z_H = y_L).
Mat3 VehicleFromLeftCameraAxes();

/// Two cameras with their poses in the vehicle frame H.
class StereoRig {
 public:
  StereoRig() = default;
  /// `R_R_L`, `t_R_L`: OpenCV's stereo extrinsics, X_R = R_R_L * X_L + t_R_L (t in m).
  StereoRig(const CameraIntrinsics& left, const CameraIntrinsics& right, const Mat3& R_R_L,
            const Vec3& t_R_L);

  /// The default rig (docs/parameters.md): 640x480, f = 400 px, principal point (319.5, 239.5), no distortion,
  /// parallel cameras, baseline 0.16 m (T = (-0.16, 0, 0)).
  static StereoRig Default();

  const PinholeCamera& camera(Side s) const { return cameras_[static_cast<int>(s)]; }
  /// Maps vehicle coordinates into camera `s` coordinates: p_C = C_T_H * p_H.
  const Isometry3& C_T_H(Side s) const { return C_T_H_[static_cast<int>(s)]; }
  /// Maps camera `s` coordinates into vehicle coordinates.
  const Isometry3& H_T_C(Side s) const { return H_T_C_[static_cast<int>(s)]; }

  const Mat3& R_R_L() const { return R_R_L_; }
  const Vec3& t_R_L() const { return t_R_L_; }
  /// Distance between the two camera centres, m.
  double baseline_m() const { return t_R_L_.norm(); }
  int width() const { return cameras_[0].width(); }
  int height() const { return cameras_[0].height(); }

  /// Project a point in H into camera `s` (pixels); empty when behind the camera.
  std::optional<Vec2> Project(Side s, const Vec3& p_H) const {
    return camera(s).Project(C_T_H(s) * p_H);
  }

 private:
  PinholeCamera cameras_[2];
  Isometry3 C_T_H_[2] = {Isometry3::Identity(), Isometry3::Identity()};
  Isometry3 H_T_C_[2] = {Isometry3::Identity(), Isometry3::Identity()};
  Mat3 R_R_L_ = Mat3::Identity();
  Vec3 t_R_L_ = Vec3::Zero();
};

}  // namespace stereodock::geometry
