// A calibrated camera: the pinhole matrix K and one of OpenCV's lens models (DistortionModel):
// radial-tangential with 5 coefficients (k1 k2 p1 p2 k3, "plumb_bob"; 4 coefficients are k3 = 0)
// or 8 (k1 k2 p1 p2 k3 k4 k5 k6, the rational model of cv::CALIB_RATIONAL_MODEL,
// "rational_polynomial"), or the fisheye / equidistant model of cv::fisheye (k1 k2 k3 k4,
// "equidistant"). Camera frame C: OpenCV's optical convention (x right, y down, z along the
// optical axis). Pixel (0, 0) is the centre of the top-left pixel, as in OpenCV. The formulas
// are OpenCV's (docs/cameras.md, "Lens models"); tests/geometry/camera_test.cc holds them to
// cv::projectPoints, cv::undistortPoints and their cv::fisheye counterparts.
#pragma once

#include <array>
#include <limits>
#include <optional>
#include <string>

#include "stereodock/geometry/pose.h"

namespace stereodock::geometry {

/// The lens models, by their ROS `distortion_model` names.
enum class DistortionModel {
  kPlumbBob,  ///< "plumb_bob": k1 k2 p1 p2 k3, radial 1 + k1 r² + k2 r⁴ + k3 r⁶
  kRational,  ///< "rational_polynomial": k1 k2 p1 p2 k3 k4 k5 k6, radial
              ///< (1 + k1 r² + k2 r⁴ + k3 r⁶) / (1 + k4 r² + k5 r⁴ + k6 r⁶)
  kFisheye,   ///< "equidistant" (cv::fisheye): k1 k2 k3 k4, θd = θ (1 + k1 θ² + k2 θ⁴ + k3 θ⁶ + k4 θ⁸)
};

/// The ROS name: "plumb_bob", "rational_polynomial" or "equidistant".
const char* DistortionModelName(DistortionModel m);
/// The model of a ROS name ("fisheye" is taken as "equidistant"); empty for any other name.
std::optional<DistortionModel> ParseDistortionModel(const std::string& name);
/// The model's coefficient count, in OpenCV's order: 5, 8 or 4.
int DistortionCoefficientCount(DistortionModel m);

/// Intrinsics of one camera. Focal lengths and principal point in pixels.
struct CameraIntrinsics {
  int width = 640;   ///< image width, px
  int height = 480;  ///< image height, px
  double fx = 400.0, fy = 400.0;  ///< focal lengths, px
  double cx = 319.5, cy = 239.5;  ///< principal point, px
  DistortionModel model = DistortionModel::kPlumbBob;
  /// The model's coefficients in OpenCV's order (DistortionCoefficientCount of them); the
  /// entries past them are 0.
  std::array<double, 8> distortion{};

  /// True when every value is finite, sizes and focal lengths positive, and the entries of
  /// `distortion` that the model does not use are 0.
  bool IsValid(std::string* why) const;
};

/// A calibrated camera (the name is historical: any DistortionModel, fisheye included).
class PinholeCamera {
 public:
  PinholeCamera() = default;
  explicit PinholeCamera(const CameraIntrinsics& intrinsics);

  const CameraIntrinsics& intrinsics() const { return k_; }
  int width() const { return k_.width; }
  int height() const { return k_.height; }
  DistortionModel model() const { return k_.model; }
  /// False only for a pinhole without distortion (radial-tangential, all coefficients 0);
  /// a fisheye lens always distorts (θd = θ is not the pinhole's tan θ).
  bool has_distortion() const { return has_distortion_; }
  /// Radius in the ideal normalized plane up to which the lens model is one to one (its
  /// radial map still increasing; at most tan 89.9°), infinite without distortion. A
  /// polynomial fitted to a lens folds back beyond the field it was calibrated on; points
  /// farther out are not part of the image (PixelToNormalized never returns one).
  double max_ideal_radius() const { return max_ideal_radius_; }

  /// Apply lens distortion to an ideal normalized point (x/z, y/z): the distorted normalized
  /// point (before K).
  Vec2 Distort(const Vec2& xn) const;
  /// Inverse of Distort: distorted normalized point -> ideal normalized point. Newton's method
  /// (converged to ~1e-15, where cv::undistortPoints stops after 5 fixed-point steps by
  /// default), kept within max_ideal_radius.
  Vec2 Undistort(const Vec2& xd) const;
  /// Ideal normalized point -> pixel (distortion, then K).
  Vec2 NormalizedToPixel(const Vec2& xn) const;
  /// Pixel -> ideal normalized point (K⁻¹, then Undistort).
  Vec2 PixelToNormalized(const Vec2& px) const;
  /// Project a point given in this camera's frame (m). Empty when z <= 0.
  std::optional<Vec2> Project(const Vec3& p_C) const;
  /// Unit ray direction in C through a pixel.
  Vec3 PixelRay(const Vec2& px) const;
  /// True when a pixel coordinate lies on the image (nearest pixel inside the raster).
  bool InImage(const Vec2& px) const;

 private:
  /// Radial-tangential models: the radial factor g(s) at s = r² and, if `dg` is set, dg/ds.
  double Radial(double s, double* dg) const;
  /// Fisheye: θd(θ) and, if `dtheta` is set, dθd/dθ.
  double FisheyeThetaD(double theta, double* dtheta) const;
  /// Fisheye: the θ in [0, θ_max] with θd(θ) = theta_d (θ_max when beyond).
  double FisheyeTheta(double theta_d) const;

  CameraIntrinsics k_;
  bool has_distortion_ = false;
  double max_ideal_radius_ = std::numeric_limits<double>::infinity();
  double max_ideal_theta_ = M_PI / 2;  ///< atan(max_ideal_radius_), rad
};

}  // namespace stereodock::geometry
