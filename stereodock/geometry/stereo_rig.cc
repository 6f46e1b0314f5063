// Stereo rig and the vehicle frame H derived from an OpenCV stereo calibration.
#include "stereodock/geometry/stereo_rig.h"

namespace stereodock::geometry {

Mat3 VehicleFromLeftCameraAxes() {
  Mat3 H_R_L;
  // Columns are the left camera's axes expressed in H: x_L = y_H, y_L = z_H, z_L = x_H.
  H_R_L << 0, 0, 1,  //
      1, 0, 0,       //
      0, 1, 0;
  return H_R_L;
}

StereoRig::StereoRig(const CameraIntrinsics& left, const CameraIntrinsics& right,
                     const Mat3& R_R_L, const Vec3& t_R_L)
    : R_R_L_(R_R_L), t_R_L_(t_R_L) {
  cameras_[0] = PinholeCamera(left);
  cameras_[1] = PinholeCamera(right);
  // Right camera centre in left coordinates: 0 = R p + T  =>  p = -R^T T.
  const Vec3 right_centre_L = -R_R_L.transpose() * t_R_L;
  const Vec3 origin_L = 0.5 * right_centre_L;
  const Mat3 H_R_L = VehicleFromLeftCameraAxes();
  const Isometry3 H_T_L = MakeIsometry(H_R_L, -H_R_L * origin_L);
  const Isometry3 R_T_L = MakeIsometry(R_R_L, t_R_L);
  H_T_C_[0] = H_T_L;
  H_T_C_[1] = H_T_L * R_T_L.inverse();
  C_T_H_[0] = H_T_C_[0].inverse();
  C_T_H_[1] = H_T_C_[1].inverse();
}

StereoRig StereoRig::Default() {
  CameraIntrinsics k;  // defaults: docs/parameters.md "Hardware and files"
  return StereoRig(k, k, Mat3::Identity(), Vec3(-0.16, 0.0, 0.0));
}

}  // namespace stereodock::geometry
