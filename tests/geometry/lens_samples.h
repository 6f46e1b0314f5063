// Lenses for the tests: random plausible lens models of each DistortionModel (seeded, with
// rejection of lenses that fold back inside their image), fixed distorted stereo rigs (a
// radial-tangential 5-coefficient rig with k1 = -0.15, a rational 8-coefficient rig, a fisheye
// rig), and OpenCV's form of a camera (K, D) for the comparisons with calib3d.
#pragma once

#include <cmath>
#include <random>
#include <vector>

#include <opencv2/core.hpp>

#include "stereodock/geometry/stereo_rig.h"

namespace stereodock::testing {

using geometry::CameraIntrinsics;
using geometry::DistortionModel;

/// True when the lens is one to one over its whole image: every border pixel undistorts to a
/// point strictly inside max_ideal_radius (a margin of 2 %), and back to itself within 1e-6 px.
inline bool CoversItsImage(const CameraIntrinsics& k) {
  const geometry::PinholeCamera cam(k);
  for (int i = 0; i <= 200; ++i) {
    const double a = i / 200.0;
    for (const geometry::Vec2& px : {geometry::Vec2(a * (k.width - 1), -0.5), geometry::Vec2(a * (k.width - 1), k.height - 0.5),
                                    geometry::Vec2(-0.5, a * (k.height - 1)), geometry::Vec2(k.width - 0.5, a * (k.height - 1))}) {
      const geometry::Vec2 xn = cam.PixelToNormalized(px);
      if (!(xn.norm() < 0.98 * cam.max_ideal_radius())) return false;
      if (!((cam.NormalizedToPixel(xn) - px).norm() < 1e-6)) return false;
    }
  }
  return true;
}

/// A random, plausible camera of `model` (640 x 480): focal length 380-460 px (fisheye
/// 280-400 px), principal point within 8 px of the centre, coefficients of the size real
/// calibrations give (the rational model's numerator near its denominator, as
/// cv::CALIB_RATIONAL_MODEL fits come out), and one to one over the image.
inline CameraIntrinsics RandomLens(DistortionModel model, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto in = [&](double lo, double hi) { return lo + (hi - lo) * 0.5 * (u(rng) + 1.0); };
  for (;;) {
    CameraIntrinsics k;
    k.model = model;
    k.fx = model == DistortionModel::kFisheye ? in(280.0, 400.0) : in(380.0, 460.0);
    k.fy = k.fx * in(0.99, 1.01);
    k.cx = 319.5 + 8.0 * u(rng);
    k.cy = 239.5 + 8.0 * u(rng);
    k.distortion = {};
    auto& d = k.distortion;
    switch (model) {
      case DistortionModel::kPlumbBob:
        d = {in(-0.35, 0.1), in(-0.05, 0.15), 2e-3 * u(rng), 2e-3 * u(rng), in(-0.03, 0.03)};
        break;
      case DistortionModel::kRational: {
        const double k4 = in(0.0, 0.5), k5 = in(-0.05, 0.1), k6 = in(-0.01, 0.02);
        d = {k4 + in(-0.35, 0.05), k5 + in(-0.05, 0.15), 2e-3 * u(rng), 2e-3 * u(rng), k6 + in(-0.03, 0.03),
             k4, k5, k6};
        break;
      }
      case DistortionModel::kFisheye:
        d = {in(-0.05, 0.1), in(-0.05, 0.05), in(-0.02, 0.02), in(-0.01, 0.01)};
        break;
    }
    if (CoversItsImage(k)) return k;
  }
}

/// A camera of the validation rig's kind: 5 coefficients, k1 = -0.15.
inline CameraIntrinsics RadTan5Lens(bool right) {
  CameraIntrinsics k;
  k.fx = right ? 448.1 : 452.6;
  k.fy = right ? 447.4 : 450.9;
  k.cx = right ? 323.9 : 317.2;
  k.cy = right ? 236.1 : 244.8;
  k.distortion = right ? std::array<double, 8>{-0.155, 0.027, 0.0005, -0.0003, 0.0}
                       : std::array<double, 8>{-0.14, 0.021, -0.0004, 0.0007, 0.0};
  return k;
}

/// A rational-model camera (8 coefficients): barrel distortion of about k1 = -0.15, as the
/// numerator's and denominator's terms of a cv::CALIB_RATIONAL_MODEL fit.
inline CameraIntrinsics Rational8Lens(bool right) {
  CameraIntrinsics k;
  k.model = DistortionModel::kRational;
  k.fx = right ? 405.0 : 410.0;
  k.fy = right ? 404.0 : 409.5;
  k.cx = right ? 321.0 : 318.0;
  k.cy = right ? 238.0 : 241.0;
  k.distortion = {right ? 0.16 : 0.15, right ? -0.012 : -0.01, 0.0006, -0.0004, 0.001, right ? 0.32 : 0.3, 0.02, 0.0};
  return k;
}

/// A fisheye (equidistant) camera: 340 px focal length, 65° off the axis in the corners.
inline CameraIntrinsics FisheyeLens(bool right) {
  CameraIntrinsics k;
  k.model = DistortionModel::kFisheye;
  k.fx = right ? 338.0 : 340.0;
  k.fy = right ? 337.5 : 339.0;
  k.cx = right ? 321.5 : 318.0;
  k.cy = right ? 238.5 : 241.0;
  k.distortion = {right ? 0.03 : 0.04, -0.01, 0.003, -0.001};
  return k;
}

/// A stereo rig (baseline 0.16 m, cameras turned by ~1° to each other) with both cameras of
/// one of the lenses above.
inline geometry::StereoRig DistortedRig(DistortionModel model) {
  const auto lens = [&](bool right) {
    switch (model) {
      case DistortionModel::kRational: return Rational8Lens(right);
      case DistortionModel::kFisheye: return FisheyeLens(right);
      default: return RadTan5Lens(right);
    }
  };
  return geometry::StereoRig(lens(false), lens(true), geometry::RotationFromRollPitchYaw(0.003, 0.014, -0.002),
                             geometry::Vec3(-0.16, 0.0005, 0.001));
}

/// OpenCV's camera matrix of `k`.
inline cv::Matx33d CvK(const CameraIntrinsics& k) { return cv::Matx33d(k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1); }
/// OpenCV's distortion vector of `k`: 5, 8 or 4 coefficients.
inline std::vector<double> CvD(const CameraIntrinsics& k) {
  return std::vector<double>(k.distortion.begin(), k.distortion.begin() + geometry::DistortionCoefficientCount(k.model));
}

}  // namespace stereodock::testing
