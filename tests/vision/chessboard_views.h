// Synthetic chessboard views for the calibration tests: a board imaged through a known,
// distorted stereo rig, ray-traced at 2 x 2 sub-pixel positions per pixel through
// geometry::PinholeCamera (its lens models are OpenCV's: a radial-tangential, a rational and a
// fisheye rig), and a measure of how alike two rigs project.
#pragma once

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <opencv2/core.hpp>

#include "stereodock/geometry/pose.h"
#include "stereodock/geometry/stereo_rig.h"
#include "stereodock/vision/stereo_calibration.h"
#include "tests/geometry/lens_samples.h"

namespace stereodock::testing {

using geometry::Isometry3;
using geometry::Mat3;
using geometry::Vec2;
using geometry::Vec3;
using vision::ChessboardSpec;

/// The calibration tests' rig: plumb_bob (k1 -0.12 and -0.10), or the same extrinsics with
/// the rational or fisheye cameras of tests/geometry/lens_samples.h.
inline geometry::StereoRig TrueRig(geometry::DistortionModel model = geometry::DistortionModel::kPlumbBob) {
  const Mat3 R = geometry::RotationFromRollPitchYaw(0.008, 0.017, -0.004);
  if (model == geometry::DistortionModel::kRational)
    return geometry::StereoRig(Rational8Lens(false), Rational8Lens(true), R, Vec3(-0.16, 0.002, 0.001));
  if (model == geometry::DistortionModel::kFisheye)
    return geometry::StereoRig(FisheyeLens(false), FisheyeLens(true), R, Vec3(-0.16, 0.002, 0.001));
  geometry::CameraIntrinsics l, r;
  l.fx = 410.0, l.fy = 408.0, l.cx = 322.0, l.cy = 236.0;
  l.distortion = {-0.12, 0.05, 0.001, -0.0008, 0.0};
  r.fx = 405.0, r.fy = 404.5, r.cx = 317.0, r.cy = 242.0;
  r.distortion = {-0.10, 0.04, -0.0005, 0.0006, 0.0};
  return geometry::StereoRig(l, r, R, Vec3(-0.16, 0.002, 0.001));
}

// Rays of camera `cam` at 2x2 sub-pixel positions (offsets +-0.25 px), row-major.
inline std::vector<Vec3> SubpixelRays(const geometry::PinholeCamera& cam) {
  std::vector<Vec3> rays;
  rays.reserve(static_cast<std::size_t>(cam.width()) * cam.height() * 4);
  for (int y = 0; y < cam.height(); ++y)
    for (int x = 0; x < cam.width(); ++x)
      for (const double oy : {-0.25, 0.25})
        for (const double ox : {-0.25, 0.25}) rays.push_back(cam.PixelRay(Vec2(x + ox, y + oy)));
  return rays;
}

// The board (inner corners spec, a one-square white margin) seen by a camera whose frame
// maps to the board's by C_T_B; grey background, black 30 and white 220 DN.
inline cv::Mat RenderBoard(const std::vector<Vec3>& rays, int w, int h, const Isometry3& C_T_B, const ChessboardSpec& b) {
  cv::Mat img(h, w, CV_8UC1);
  const Vec3 n = C_T_B.linear().col(2), o = C_T_B.translation();
  const Isometry3 B_T_C = C_T_B.inverse();
  const double sq = b.square_m;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      double sum = 0.0;
      for (int k = 0; k < 4; ++k) {
        const Vec3& d = rays[(static_cast<std::size_t>(y) * w + x) * 4 + k];
        const double den = n.dot(d);
        double v = 128.0;
        if (std::abs(den) > 1e-9) {
          const double s = n.dot(o) / den;
          if (s > 0.0) {
            const Vec3 q = B_T_C * (s * d);
            const double u = q.x() / sq, vv = q.y() / sq;  // in squares; inner corners at 0..W-1
            if (u > -2.0 && u < b.inner_corners.width + 1.0 && vv > -2.0 && vv < b.inner_corners.height + 1.0) {
              v = 220.0;  // margin
              if (u > -1.0 && u < b.inner_corners.width && vv > -1.0 && vv < b.inner_corners.height) {
                const int i = static_cast<int>(std::floor(u)) + 1, j = static_cast<int>(std::floor(vv)) + 1;
                v = ((i + j) % 2 == 0) ? 30.0 : 220.0;
              }
            }
          }
        }
        sum += v;
      }
      img.at<std::uint8_t>(y, x) = static_cast<std::uint8_t>(std::lround(sum / 4.0));
    }
  return img;
}

struct Views {
  std::vector<cv::Mat> left, right;
};

/// `count` views of the board, `distance_m` ahead on average; `spread` scales how far off the
/// axis they reach (a wide-angle lens needs the board nearer, to see its squares large enough,
/// and farther out, to cover its image).
inline Views MakeViews(const geometry::StereoRig& rig, const ChessboardSpec& b, int count, unsigned seed,
                       double spread = 1.0, double distance_m = 0.70) {
  const auto rays_l = SubpixelRays(rig.camera(geometry::Side::kLeft));
  const auto rays_r = SubpixelRays(rig.camera(geometry::Side::kRight));
  Isometry3 R_T_L = Isometry3::Identity();
  R_T_L.linear() = rig.R_R_L();
  R_T_L.translation() = rig.t_R_L();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Vec3 half(0.5 * (b.inner_corners.width - 1) * b.square_m, 0.5 * (b.inner_corners.height - 1) * b.square_m, 0);
  Views v;
  for (int k = 0; k < count; ++k) {
    // The board's centre 0.55-0.85 m ahead of the left camera and off-axis up to ±0.25 m
    // across and ±0.17 m up and down (to the image's corners, as a user should cover them),
    // tilted by up to ±35° about x and y and turned by up to ±15° about its normal.
    const Vec3 c(0.25 * spread * u(rng), 0.17 * spread * u(rng), distance_m + 0.15 * (distance_m / 0.7) * u(rng));
    const Mat3 R = geometry::RotationFromRollPitchYaw(0.6 * u(rng), 0.6 * u(rng), 0.26 * u(rng));
    Isometry3 L_T_B = Isometry3::Identity();
    L_T_B.linear() = R;
    L_T_B.translation() = c - R * half;
    v.left.push_back(RenderBoard(rays_l, rig.width(), rig.height(), L_T_B, b));
    v.right.push_back(RenderBoard(rays_r, rig.width(), rig.height(), R_T_L * L_T_B, b));
  }
  return v;
}

// The largest difference between the two rigs' projections of points spread over the
// volume both cameras see (0.4-1.2 m ahead), px.
inline double MaxProjectionDifference(const geometry::StereoRig& a, const geometry::StereoRig& b) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double worst = 0.0;
  for (int k = 0; k < 500; ++k) {
    const double z = 0.8 + 0.4 * u(rng);
    const Vec3 p_L(0.35 * z * u(rng), 0.25 * z * u(rng), z);
    const Vec3 p_R = a.R_R_L() * p_L + a.t_R_L();
    const Vec3 p_Rb = b.R_R_L() * p_L + b.t_R_L();
    const auto la = a.camera(geometry::Side::kLeft).Project(p_L), lb = b.camera(geometry::Side::kLeft).Project(p_L);
    const auto ra = a.camera(geometry::Side::kRight).Project(p_R), rb = b.camera(geometry::Side::kRight).Project(p_Rb);
    if (!la || !lb || !ra || !rb) continue;
    worst = std::max({worst, (*la - *lb).norm(), (*ra - *rb).norm()});
  }
  return worst;
}

}  // namespace stereodock::testing
