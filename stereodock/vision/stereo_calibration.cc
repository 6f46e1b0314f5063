// Stereo calibration from chessboard views (OpenCV calib3d).
#include "stereodock/vision/stereo_calibration.h"

#include <cmath>
#include <sstream>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace stereodock::vision {

bool ChessboardSpec::IsValid(std::string* why) const {
  if (inner_corners.width < 2 || inner_corners.height < 2 || inner_corners.width > 100 || inner_corners.height > 100) {
    if (why) *why = "the board needs 2..100 inner corners per row and per column";
    return false;
  }
  if (inner_corners.width == inner_corners.height) {
    // A square pattern has no defined orientation: the corner order may rotate between views.
    if (why) *why = "the board's inner corners must differ in rows and columns (e.g. 9x6), or its orientation is ambiguous";
    return false;
  }
  if (!(square_m > 0.0 && square_m <= 1.0 && std::isfinite(square_m))) {
    if (why) *why = "the square size must be in (0, 1] m";
    return false;
  }
  return true;
}

bool StereoCalibrationOptions::IsValid(std::string* why) const {
  if (!board.IsValid(why)) return false;
  if (min_pairs < 3) {
    if (why) *why = "min_pairs must be at least 3";
    return false;
  }
  return true;
}

std::vector<cv::Point3f> ChessboardCorners(const ChessboardSpec& board) {
  std::vector<cv::Point3f> p;
  p.reserve(static_cast<std::size_t>(board.inner_corners.area()));
  for (int r = 0; r < board.inner_corners.height; ++r)
    for (int c = 0; c < board.inner_corners.width; ++c)
      p.emplace_back(static_cast<float>(c * board.square_m), static_cast<float>(r * board.square_m), 0.f);
  return p;
}

std::optional<std::vector<cv::Point2f>> FindChessboard(const cv::Mat& image, const ChessboardSpec& board) {
  if (image.empty() || image.depth() != CV_8U) return std::nullopt;
  cv::Mat grey;
  if (image.channels() == 3) cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  else if (image.channels() == 1) grey = image;
  else return std::nullopt;
  std::vector<cv::Point2f> corners;
  const int flags = cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE | cv::CALIB_CB_FAST_CHECK;
  if (!cv::findChessboardCorners(grey, board.inner_corners, corners, flags)) return std::nullopt;
  cv::cornerSubPix(grey, corners, cv::Size(5, 5), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 50, 1e-3));
  return corners;
}

namespace {

geometry::CameraIntrinsics ToIntrinsics(const cv::Mat& K, const cv::Mat& D, cv::Size size) {
  geometry::CameraIntrinsics k;
  k.width = size.width;
  k.height = size.height;
  k.fx = K.at<double>(0, 0);
  k.fy = K.at<double>(1, 1);
  k.cx = K.at<double>(0, 2);
  k.cy = K.at<double>(1, 2);
  for (int i = 0; i < 5; ++i) k.distortion[static_cast<std::size_t>(i)] = i < static_cast<int>(D.total()) ? D.at<double>(i) : 0.0;
  return k;
}

}  // namespace

StereoCalibrationResult CalibrateStereo(const std::vector<cv::Mat>& left, const std::vector<cv::Mat>& right,
                                        const StereoCalibrationOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw CalibrationError(why);
  if (left.size() != right.size()) throw CalibrationError("as many left as right images are needed");
  StereoCalibrationResult r;
  cv::Size size;
  std::vector<std::vector<cv::Point2f>> pts_l, pts_r;
  for (std::size_t i = 0; i < left.size(); ++i) {
    if (left[i].empty() || right[i].empty()) {
      r.pairs_rejected.push_back(static_cast<int>(i));
      continue;
    }
    if (left[i].size() != right[i].size()) {
      std::ostringstream os;
      os << "pair " << i << ": the left image is " << left[i].cols << "x" << left[i].rows << " px, the right "
         << right[i].cols << "x" << right[i].rows << " px";
      throw CalibrationError(os.str());
    }
    if (size.area() == 0) size = left[i].size();
    if (left[i].size() != size) {
      std::ostringstream os;
      os << "pair " << i << " is " << left[i].cols << "x" << left[i].rows << " px, the first pair " << size.width << "x"
         << size.height << " px";
      throw CalibrationError(os.str());
    }
    auto a = FindChessboard(left[i], options.board);
    auto b = a ? FindChessboard(right[i], options.board) : std::nullopt;
    if (!a || !b) {
      r.pairs_rejected.push_back(static_cast<int>(i));
      continue;
    }
    pts_l.push_back(std::move(*a));
    pts_r.push_back(std::move(*b));
    r.pairs_used.push_back(static_cast<int>(i));
  }
  const int n = static_cast<int>(pts_l.size());
  if (n < options.min_pairs) {
    std::ostringstream os;
    os << "the " << options.board.inner_corners.width << "x" << options.board.inner_corners.height
       << " board was found in both images of " << n << " of " << left.size() << " pairs; at least "
       << options.min_pairs << " are needed (check --board: inner corners, not squares)";
    throw CalibrationError(os.str());
  }
  const std::vector<std::vector<cv::Point3f>> obj(static_cast<std::size_t>(n), ChessboardCorners(options.board));
  const int dist_flags = options.free_k3 ? 0 : cv::CALIB_FIX_K3;
  const cv::TermCriteria crit(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 200, 1e-10);
  cv::Mat K1, D1, K2, D2, R, T, E, F, per_view;
  std::vector<cv::Mat> rv, tv;
  cv::calibrateCamera(obj, pts_l, size, K1, D1, rv, tv, dist_flags, crit);
  cv::calibrateCamera(obj, pts_r, size, K2, D2, rv, tv, dist_flags, crit);
  r.rms_px = cv::stereoCalibrate(obj, pts_l, pts_r, K1, D1, K2, D2, size, R, T, E, F, per_view,
                                 cv::CALIB_USE_INTRINSIC_GUESS | dist_flags, crit);
  for (int i = 0; i < n; ++i) {
    const double el = per_view.at<double>(i, 0), er = per_view.at<double>(i, 1);
    r.pair_rms_px.push_back(std::sqrt(0.5 * (el * el + er * er)));
  }
  geometry::Mat3 Rm;
  geometry::Vec3 tm;
  for (int a = 0; a < 3; ++a) {
    tm(a) = T.at<double>(a);
    for (int b = 0; b < 3; ++b) Rm(a, b) = R.at<double>(a, b);
  }
  r.rig = geometry::StereoRig(ToIntrinsics(K1, D1, size), ToIntrinsics(K2, D2, size), Rm, tm);
  return r;
}

}  // namespace stereodock::vision
