// How well a checkerboard stereo calibration knows its rig, on real photographs: OpenCV's own
// stereo chessboard pairs (opencv-doc, as in tests/apps/cli_calibrate_photos_test.cc). The
// corners are found once (vision::FindChessboard); the standard deviations of each camera's
// intrinsics come from cv::calibrateCamera's extended overload, those of the stereo
// extrinsics (and, as a cross-check, of the intrinsics) from a jackknife over the pairs
// (cv::stereoCalibrate on every set that leaves one pair out, with stereodock's flags). The
// printed figures are the typical calibration error of docs/mismatch.md.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>

#include "stereodock/vision/stereo_calibration.h"
#include "tests/test_util.h"

namespace stereodock::vision {
namespace {

namespace fs = std::filesystem;

std::string PhotoDir() {
  const char* env = std::getenv("STEREODOCK_OPENCV_DATA_DIR");
  return env ? env : "/usr/share/doc/opencv-doc/examples/data";
}

// stereodock's calibration settings (vision/stereo_calibration.cc): k3 fixed, tight criteria.
const cv::TermCriteria kCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 200, 1e-10);

struct Stereo {
  cv::Mat K1, D1, K2, D2, R, T;
  double rms_px = 0.0;
};

// Both cameras by cv::calibrateCamera, then the pair by cv::stereoCalibrate from those guesses.
Stereo Calibrate(const std::vector<std::vector<cv::Point2f>>& left, const std::vector<std::vector<cv::Point2f>>& right,
                 const std::vector<cv::Point3f>& board, cv::Size size) {
  const std::vector<std::vector<cv::Point3f>> obj(left.size(), board);
  Stereo s;
  std::vector<cv::Mat> rv, tv;
  cv::calibrateCamera(obj, left, size, s.K1, s.D1, rv, tv, cv::CALIB_FIX_K3, kCriteria);
  cv::calibrateCamera(obj, right, size, s.K2, s.D2, rv, tv, cv::CALIB_FIX_K3, kCriteria);
  cv::Mat E, F;
  s.rms_px = cv::stereoCalibrate(obj, left, right, s.K1, s.D1, s.K2, s.D2, size, s.R, s.T, E, F,
                                 cv::CALIB_USE_INTRINSIC_GUESS | cv::CALIB_FIX_K3, kCriteria);
  return s;
}

// The jackknife standard deviation of the values v_i of the leave-one-out estimates.
double JackknifeSigma(const std::vector<double>& v) {
  const double n = static_cast<double>(v.size());
  double mean = 0.0, ss = 0.0;
  for (double x : v) mean += x / n;
  for (double x : v) ss += (x - mean) * (x - mean);
  return std::sqrt((n - 1.0) / n * ss);
}

// The mean relative depth error (z_est / z - 1) over a grid of points at depth z_L in the left
// camera of `truth`: projected through `truth` (distortion included), triangulated through
// `est` (midpoint of the two rays). The whole effect of a calibration's errors on depth,
// their correlations included.
double DepthError(const Stereo& truth, const Stereo& est, double z_L) {
  std::vector<cv::Point3d> p;
  for (double x : {-0.3, 0.0, 0.3})
    for (double y : {-0.2, 0.0, 0.2}) p.emplace_back(x * z_L, y * z_L, z_L);
  std::vector<cv::Point2d> uv[2], xn[2];
  const cv::Mat zero = cv::Mat::zeros(3, 1, CV_64F);
  cv::Mat rv;
  cv::Rodrigues(truth.R, rv);
  cv::projectPoints(p, zero, zero, truth.K1, truth.D1, uv[0]);
  cv::projectPoints(p, rv, truth.T, truth.K2, truth.D2, uv[1]);
  cv::undistortPoints(uv[0], xn[0], est.K1, est.D1);
  cv::undistortPoints(uv[1], xn[1], est.K2, est.D2);
  const cv::Matx33d R(est.R);
  const cv::Vec3d T(est.T), c_R = -(R.t() * T);
  double sum = 0.0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    const cv::Vec3d d0(xn[0][k].x, xn[0][k].y, 1.0), d1 = R.t() * cv::Vec3d(xn[1][k].x, xn[1][k].y, 1.0);
    // Closest points of o0 + s d0 (o0 = 0) and c_R + t d1.
    const cv::Vec3d w = -c_R;
    const double a = d0.dot(d0), b = d0.dot(d1), c = d1.dot(d1), d = d0.dot(w), e = d1.dot(w);
    const double s = (b * e - c * d) / (a * c - b * b), t = (a * e - b * d) / (a * c - b * b);
    const cv::Vec3d q = 0.5 * (s * d0 + (c_R + t * d1));
    sum += q[2] / z_L - 1.0;
  }
  return sum / static_cast<double>(p.size());
}

// The rotation vector (rad, in the right camera's axes) taking R_ref to R.
cv::Vec3d RotationVector(const cv::Mat& R, const cv::Mat& R_ref) {
  cv::Mat d = R * R_ref.t(), w;
  cv::Rodrigues(d, w);
  return {w.at<double>(0), w.at<double>(1), w.at<double>(2)};
}

TEST(CalibrationUncertaintyTest, OpenCvsStereoPhotographsGiveTheTypicalCalibrationError) {
  if (testing::Sanitized()) GTEST_SKIP() << "16 calibrations: Release only (figures for docs/mismatch.md)";
  const std::string dir = PhotoDir();
  if (!fs::exists(dir + "/left01.jpg"))
    GTEST_SKIP() << "OpenCV's stereo chessboard photographs are not in " << dir
                 << ": install Debian's opencv-doc (scripts/install-deps.sh --test-data) or set STEREODOCK_OPENCV_DATA_DIR";
  ChessboardSpec board;  // 9 x 6 inner corners, 25 mm squares (OpenCV's left_intrinsics.yml)
  std::vector<std::vector<cv::Point2f>> left, right;
  cv::Size size;
  for (int i = 1; i <= 14; ++i) {
    char l[32], r[32];
    std::snprintf(l, sizeof l, "/left%02d.jpg", i);
    std::snprintf(r, sizeof r, "/right%02d.jpg", i);
    if (!fs::exists(dir + l) || !fs::exists(dir + r)) continue;
    const cv::Mat a = cv::imread(dir + l, cv::IMREAD_GRAYSCALE), b = cv::imread(dir + r, cv::IMREAD_GRAYSCALE);
    auto ca = FindChessboard(a, board), cb = FindChessboard(b, board);
    if (!ca || !cb) continue;
    left.push_back(*ca);
    right.push_back(*cb);
    size = a.size();
  }
  ASSERT_GE(left.size(), 10u) << "opencv-doc ships 13 pairs, all with the board in both images";
  const std::vector<cv::Point3f> corners = ChessboardCorners(board);
  const std::vector<std::vector<cv::Point3f>> obj(left.size(), corners);

  // Each camera alone, with OpenCV's standard deviations (fx fy cx cy k1 k2 p1 p2 k3 ...).
  double sigma[2][5] = {}, value[2][5] = {};
  for (int c = 0; c < 2; ++c) {
    cv::Mat K, D, sd_in, sd_ex, per_view;
    std::vector<cv::Mat> rv, tv;
    const double rms = cv::calibrateCamera(obj, c == 0 ? left : right, size, K, D, rv, tv, sd_in, sd_ex, per_view,
                                           cv::CALIB_FIX_K3, kCriteria);
    const double v[5] = {K.at<double>(0, 0), K.at<double>(1, 1), K.at<double>(0, 2), K.at<double>(1, 2), D.at<double>(0)};
    for (int k = 0; k < 5; ++k) {
      value[c][k] = v[k];
      sigma[c][k] = sd_in.at<double>(k);
    }
    std::printf("%s camera alone: RMS %.3f px; fx %.2f ± %.2f px (%.3f %%), fy %.2f ± %.2f, cx %.2f ± %.2f px, "
                "cy %.2f ± %.2f px, k1 %.4f ± %.4f\n",
                c == 0 ? "left " : "right", rms, v[0], sigma[c][0], 100.0 * sigma[c][0] / v[0], v[1], sigma[c][1], v[2],
                sigma[c][2], v[3], sigma[c][3], v[4], sigma[c][4]);
  }

  // The pair, on all views and leaving each view out in turn.
  const Stereo full = Calibrate(left, right, corners, size);
  std::vector<double> fx[2], cx[2], cy[2], base, toe, tilt, roll, angle, depth_near, depth_far;
  // Depths with the disparity of the default rig (f 400 px, b 0.16 m) at 0.35 m (docked) and
  // 0.6 m (servoing): d = f b / z, so z here = f_here b_here / d.
  const double fb = full.K1.at<double>(0, 0) * cv::norm(full.T);
  const double z_near = fb / (400.0 * 0.16 / 0.35), z_far = fb / (400.0 * 0.16 / 0.6);
  for (std::size_t out = 0; out < left.size(); ++out) {
    std::vector<std::vector<cv::Point2f>> l, r;
    for (std::size_t k = 0; k < left.size(); ++k)
      if (k != out) l.push_back(left[k]), r.push_back(right[k]);
    const Stereo s = Calibrate(l, r, corners, size);
    for (int c = 0; c < 2; ++c) {
      const cv::Mat& K = c == 0 ? s.K1 : s.K2;
      fx[c].push_back(K.at<double>(0, 0));
      cx[c].push_back(K.at<double>(0, 2));
      cy[c].push_back(K.at<double>(1, 2));
    }
    base.push_back(cv::norm(s.T));
    const cv::Vec3d w = RotationVector(s.R, full.R);
    tilt.push_back(w[0]);
    toe.push_back(w[1]);  // about the right camera's y axis: the vertical of the image
    roll.push_back(w[2]);
    angle.push_back(cv::norm(w));
    depth_near.push_back(DepthError(full, s, z_near));
    depth_far.push_back(DepthError(full, s, z_far));
  }
  const double deg = 180.0 / M_PI, b = cv::norm(full.T);
  const double s_fx[2] = {JackknifeSigma(fx[0]), JackknifeSigma(fx[1])};
  std::printf("stereo: %zu pairs, RMS %.3f px, baseline %.2f mm (25 mm squares)\n", left.size(), full.rms_px, 1e3 * b);
  std::printf("jackknife sigma: fx left %.3f %%, right %.3f %%; cx left %.2f px, right %.2f px; cy left %.2f px, "
              "right %.2f px; baseline %.3f %% (%.3f mm); rotation about y_R (toe) %.3f deg, x_R (tilt) %.3f deg, "
              "z_R (roll) %.3f deg\n",
              100.0 * s_fx[0] / full.K1.at<double>(0, 0), 100.0 * s_fx[1] / full.K2.at<double>(0, 0), JackknifeSigma(cx[0]),
              JackknifeSigma(cx[1]), JackknifeSigma(cy[0]), JackknifeSigma(cy[1]), 100.0 * JackknifeSigma(base) / b,
              1e3 * JackknifeSigma(base), deg * JackknifeSigma(toe), deg * JackknifeSigma(tilt), deg * JackknifeSigma(roll));
  std::printf("jackknife sigma of the triangulated depth (all errors together): %.3f %% at %.3f m and %.3f %% at %.3f m "
              "(the disparities of the default rig at 0.35 m and 0.6 m: %.0f and %.0f px)\n",
              100.0 * JackknifeSigma(depth_near), z_near, 100.0 * JackknifeSigma(depth_far), z_far, 400.0 * 0.16 / 0.35,
              400.0 * 0.16 / 0.6);

  // A calibration with an RMS of a few tenths of a pixel knows its focal lengths and baseline
  // to well under a percent, and its two uncertainty estimates (OpenCV's covariance of one
  // camera, the jackknife of the pair) agree within a factor of 4.
  EXPECT_LT(full.rms_px, 0.5);
  for (int c = 0; c < 2; ++c) {
    SCOPED_TRACE(c == 0 ? "left" : "right");
    EXPECT_GT(sigma[c][0], 0.0);
    EXPECT_LT(sigma[c][0] / value[c][0], 0.01);
    EXPECT_GT(s_fx[c], 0.0);
    EXPECT_LT(s_fx[c] / value[c][0], 0.01);
    EXPECT_LT(s_fx[c] / sigma[c][0], 4.0);
    EXPECT_GT(s_fx[c] / sigma[c][0], 0.25);
  }
  EXPECT_GT(JackknifeSigma(base), 0.0);
  EXPECT_LT(JackknifeSigma(base) / b, 0.01);
  EXPECT_LT(deg * JackknifeSigma(angle), 1.0);
  // The parameters' errors are correlated (a principal point off in x comes with a turn of the
  // camera that undoes most of it in the disparity): the depth is known far better than the
  // principal points alone would say (1.3 px of 107 px would be 1.2 %).
  EXPECT_LT(JackknifeSigma(depth_far), 0.005);
  EXPECT_LT(JackknifeSigma(depth_near), 0.005);

  // One typical calibration error with its correlations: the leave-one-out calibration whose
  // far depth error is the median one, its deviations from the full calibration × sqrt(n − 1)
  // (the jackknife's scale: a leave-one-out estimate moves by σ / sqrt(n − 1)), principal
  // points in px of a 400 px focal length (the same angles), for scenarios/dock-front-mismatch.yaml.
  std::vector<std::size_t> order(left.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  double mean_far = 0.0;
  for (double v : depth_far) mean_far += v / static_cast<double>(depth_far.size());
  std::sort(order.begin(), order.end(), [&](std::size_t p, std::size_t q) {
    return std::abs(depth_far[p] - mean_far) < std::abs(depth_far[q] - mean_far);
  });
  const std::size_t i = order[order.size() / 2];
  const double scale = std::sqrt(static_cast<double>(left.size()) - 1.0);
  auto rel = [&](const std::vector<double>& v, double ref) { return 100.0 * scale * (v[i] - ref) / ref; };
  auto px400 = [&](const std::vector<double>& v, double ref, double f) { return scale * (v[i] - ref) * 400.0 / f; };
  const double f1 = full.K1.at<double>(0, 0), f2 = full.K2.at<double>(0, 0);
  std::printf("a typical calibration error (leaving out pair %zu, x %.2f): focal left %+.3f %%, right %+.3f %%; "
              "principal point left (%+.2f, %+.2f) px, right (%+.2f, %+.2f) px at f = 400 px; baseline %+.3f %%; "
              "rotation about y_R %+.3f deg, x_R %+.3f deg, z_R %+.3f deg; depth %+.3f %% at the near and %+.3f %% at "
              "the far point\n",
              i, scale, rel(fx[0], f1), rel(fx[1], f2), px400(cx[0], full.K1.at<double>(0, 2), f1),
              px400(cy[0], full.K1.at<double>(1, 2), f1), px400(cx[1], full.K2.at<double>(0, 2), f2),
              px400(cy[1], full.K2.at<double>(1, 2), f2), rel(base, b), scale * deg * toe[i], scale * deg * tilt[i],
              scale * deg * roll[i], 100.0 * scale * depth_near[i], 100.0 * scale * depth_far[i]);
}

}  // namespace
}  // namespace stereodock::vision
