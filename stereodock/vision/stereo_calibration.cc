// Stereo calibration from chessboard views (OpenCV calib3d).
#include "stereodock/vision/stereo_calibration.h"

#include <algorithm>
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

geometry::CameraIntrinsics ToIntrinsics(const cv::Mat& K, const cv::Mat& D, cv::Size size,
                                        geometry::DistortionModel model) {
  geometry::CameraIntrinsics k;
  k.model = model;
  k.width = size.width;
  k.height = size.height;
  k.fx = K.at<double>(0, 0);
  k.fy = K.at<double>(1, 1);
  k.cx = K.at<double>(0, 2);
  k.cy = K.at<double>(1, 2);
  const int n = std::min(geometry::DistortionCoefficientCount(model), static_cast<int>(D.total()));
  for (int i = 0; i < n; ++i) k.distortion[static_cast<std::size_t>(i)] = D.at<double>(i);
  return k;
}

// RMS reprojection error (px) of one view of the board in one camera.
double ViewRms(const std::vector<cv::Point2f>& seen, const std::vector<cv::Point2d>& projected) {
  double sq = 0.0;
  for (std::size_t j = 0; j < seen.size(); ++j) {
    const double dx = seen[j].x - projected[j].x, dy = seen[j].y - projected[j].y;
    sq += dx * dx + dy * dy;
  }
  return std::sqrt(sq / static_cast<double>(seen.size()));
}

}  // namespace

StereoCalibrator::StereoCalibrator(const StereoCalibrationOptions& options) : options_(options) {
  std::string why;
  if (!options_.IsValid(&why)) throw CalibrationError(why);
}

bool StereoCalibrator::Add(const cv::Mat& left, const cv::Mat& right) {
  const int i = seen_++;
  if (left.empty() || right.empty()) {
    rejected_.push_back(i);
    return false;
  }
  if (left.size() != right.size()) {
    std::ostringstream os;
    os << "pair " << i << ": the left image is " << left.cols << "x" << left.rows << " px, the right " << right.cols
       << "x" << right.rows << " px";
    throw CalibrationError(os.str());
  }
  if (size_.area() == 0) size_ = left.size();
  if (left.size() != size_) {
    std::ostringstream os;
    os << "pair " << i << " is " << left.cols << "x" << left.rows << " px, the first pair " << size_.width << "x"
       << size_.height << " px";
    throw CalibrationError(os.str());
  }
  auto a = FindChessboard(left, options_.board);
  auto b = a ? FindChessboard(right, options_.board) : std::nullopt;
  if (!a || !b) {
    rejected_.push_back(i);
    return false;
  }
  left_.push_back(std::move(*a));
  right_.push_back(std::move(*b));
  used_.push_back(i);
  return true;
}

StereoCalibrationResult StereoCalibrator::Calibrate() const {
  const int n = pairs_found();
  if (n < options_.min_pairs) {
    std::ostringstream os;
    os << "the " << options_.board.inner_corners.width << "x" << options_.board.inner_corners.height
       << " board was found in both images of " << n << " of " << seen_ << " pairs; at least " << options_.min_pairs
       << " are needed (check --board: inner corners, not squares)";
    throw CalibrationError(os.str());
  }
  StereoCalibrationResult r;
  r.pairs_used = used_;
  r.pairs_rejected = rejected_;
  const std::vector<std::vector<cv::Point3f>> obj(static_cast<std::size_t>(n), ChessboardCorners(options_.board));
  const cv::TermCriteria crit(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 200, 1e-10);
  cv::Mat K1, D1, K2, D2, R, T;
  try {
    if (options_.model == geometry::DistortionModel::kFisheye) {
      CalibrateFisheye(obj, K1, D1, K2, D2, R, T, &r);
    } else {
      int dist_flags = options_.model == geometry::DistortionModel::kRational ? cv::CALIB_RATIONAL_MODEL : 0;
      if (options_.model == geometry::DistortionModel::kPlumbBob && !options_.free_k3) dist_flags |= cv::CALIB_FIX_K3;
      cv::Mat E, F, per_view;
      std::vector<cv::Mat> rv, tv;
      cv::calibrateCamera(obj, left_, size_, K1, D1, rv, tv, dist_flags, crit);
      cv::calibrateCamera(obj, right_, size_, K2, D2, rv, tv, dist_flags, crit);
      r.rms_px = cv::stereoCalibrate(obj, left_, right_, K1, D1, K2, D2, size_, R, T, E, F, per_view,
                                     cv::CALIB_USE_INTRINSIC_GUESS | dist_flags, crit);
      for (int i = 0; i < n; ++i) {
        const double el = per_view.at<double>(i, 0), er = per_view.at<double>(i, 1);
        r.pair_rms_px.push_back(std::sqrt(0.5 * (el * el + er * er)));
      }
    }
  } catch (const cv::Exception& e) {
    throw CalibrationError(std::string("OpenCV's calibration failed (") + e.err +
                           "); more, better spread views of the whole board usually help");
  }
  geometry::Mat3 Rm;
  geometry::Vec3 tm;
  for (int a = 0; a < 3; ++a) {
    tm(a) = T.at<double>(a);
    for (int b = 0; b < 3; ++b) Rm(a, b) = R.at<double>(a, b);
  }
  r.rig = geometry::StereoRig(ToIntrinsics(K1, D1, size_, options_.model), ToIntrinsics(K2, D2, size_, options_.model),
                              Rm, tm);
  return r;
}

void StereoCalibrator::CalibrateFisheye(const std::vector<std::vector<cv::Point3f>>& obj, cv::Mat& K1, cv::Mat& D1,
                                        cv::Mat& K2, cv::Mat& D2, cv::Mat& R, cv::Mat& T,
                                        StereoCalibrationResult* r) const {
  // cv::fisheye wants double-precision views; each camera alone first, then the pair from
  // those guesses (intrinsics refined, skew held at 0).
  std::vector<std::vector<cv::Point3d>> obj_d;
  for (const auto& v : obj) obj_d.emplace_back(v.begin(), v.end());
  std::vector<std::vector<cv::Point2d>> left_d, right_d;
  for (const auto& v : left_) left_d.emplace_back(v.begin(), v.end());
  for (const auto& v : right_) right_d.emplace_back(v.begin(), v.end());
  const cv::TermCriteria crit(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 200, 1e-12);
  const int flags = cv::fisheye::CALIB_RECOMPUTE_EXTRINSIC | cv::fisheye::CALIB_FIX_SKEW;
  std::vector<cv::Vec3d> rv, tv;
  cv::fisheye::calibrate(obj_d, left_d, size_, K1, D1, rv, tv, flags, crit);
  cv::fisheye::calibrate(obj_d, right_d, size_, K2, D2, cv::noArray(), cv::noArray(), flags, crit);
  r->rms_px = cv::fisheye::stereoCalibrate(obj_d, left_d, right_d, K1, D1, K2, D2, size_, R, T,
                                           flags | cv::fisheye::CALIB_USE_INTRINSIC_GUESS, crit);
  // Per pair (cv::fisheye::stereoCalibrate gives none): the board's pose in the left camera
  // from its undistorted corners, the right one through (R, T), both projected back.
  const cv::Matx33d Rm(R);
  const cv::Vec3d t(T);
  for (std::size_t i = 0; i < obj_d.size(); ++i) {
    std::vector<cv::Point2d> undistorted;
    cv::fisheye::undistortPoints(left_d[i], undistorted, K1, D1);
    cv::Vec3d rvec, tvec;
    cv::solvePnP(obj_d[i], undistorted, cv::Matx33d::eye(), cv::noArray(), rvec, tvec);
    cv::Matx33d Rl;
    cv::Rodrigues(rvec, Rl);
    cv::Vec3d rvec_r;
    cv::Rodrigues(Rm * Rl, rvec_r);
    const cv::Vec3d tvec_r = Rm * tvec + t;
    std::vector<cv::Point2d> pl, pr;
    cv::fisheye::projectPoints(obj_d[i], pl, rvec, tvec, K1, D1);
    cv::fisheye::projectPoints(obj_d[i], pr, rvec_r, tvec_r, K2, D2);
    const double el = ViewRms(left_[i], pl), er = ViewRms(right_[i], pr);
    r->pair_rms_px.push_back(std::sqrt(0.5 * (el * el + er * er)));
  }
}

StereoCalibrationResult CalibrateStereo(const std::vector<cv::Mat>& left, const std::vector<cv::Mat>& right,
                                        const StereoCalibrationOptions& options) {
  StereoCalibrator c(options);
  if (left.size() != right.size()) throw CalibrationError("as many left as right images are needed");
  for (std::size_t i = 0; i < left.size(); ++i) c.Add(left[i], right[i]);
  return c.Calibrate();
}

}  // namespace stereodock::vision
