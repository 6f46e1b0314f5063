// Stereo calibration from chessboard views, with OpenCV's calib3d: corners by
// cv::findChessboardCorners + cv::cornerSubPix, each camera by cv::calibrateCamera, then the
// pair by cv::stereoCalibrate (intrinsics refined from those guesses); for the rational lens
// model with cv::CALIB_RATIONAL_MODEL, for a fisheye lens cv::fisheye::calibrate and
// cv::fisheye::stereoCalibrate instead. The result is the
// StereoRig that io::SaveStereoCalibration writes in the calibration-file format the rest of
// stereodock reads (docs/files.md; OpenCV's X_right = R * X_left + T, T in metres).
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "stereodock/geometry/stereo_rig.h"

namespace stereodock::vision {

/// The printed board: the number of inner corners per row and column (OpenCV's
/// patternSize, e.g. 9 x 6 for a board of 10 x 7 squares) and the side of a square.
struct ChessboardSpec {
  cv::Size inner_corners{9, 6};
  double square_m = 0.025;  ///< m
  bool IsValid(std::string* why) const;
};

struct StereoCalibrationOptions {
  ChessboardSpec board;
  int min_pairs = 8;        ///< fewer pairs with the board found in both images: an error
  /// The lens model fitted: plumb_bob (k1 k2 p1 p2, k3 with free_k3), rational_polynomial
  /// (all 8 coefficients) or fisheye (k1..k4).
  geometry::DistortionModel model = geometry::DistortionModel::kPlumbBob;
  bool free_k3 = false;     ///< plumb_bob: estimate k3 too (needs many, well-spread views); else k3 = 0
  bool IsValid(std::string* why) const;
};

/// The board's inner corners in `image` (8-bit, grey or BGR), refined to sub-pixel, in
/// OpenCV's order; nullopt when the whole board is not found.
std::optional<std::vector<cv::Point2f>> FindChessboard(const cv::Mat& image, const ChessboardSpec& board);

struct StereoCalibrationResult {
  geometry::StereoRig rig;
  double rms_px = 0.0;                ///< cv::stereoCalibrate's RMS reprojection error, both cameras
  std::vector<int> pairs_used;        ///< indices (into the input) of the pairs with the board in both
  std::vector<double> pair_rms_px;    ///< per used pair: RMS reprojection error (left and right), px
  std::vector<int> pairs_rejected;    ///< the board not found in one image or both
};

/// Thrown by CalibrateStereo when the input cannot give a calibration (too few pairs,
/// images of different sizes, an empty image); the message says which and how many.
class CalibrationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Collects the board's corners pair by pair, keeping no image (a long recording needs only
/// its corners in memory), then calibrates.
class StereoCalibrator {
 public:
  /// Throws CalibrationError when `options` are invalid.
  explicit StereoCalibrator(const StereoCalibrationOptions& options);
  /// Looks for the board in both images (8-bit; empty = a missing image) and keeps its
  /// corners when both show it. Returns whether they did. Throws CalibrationError when the
  /// images differ in size from each other or from the first pair.
  bool Add(const cv::Mat& left, const cv::Mat& right);
  int pairs_seen() const { return seen_; }
  int pairs_found() const { return static_cast<int>(left_.size()); }
  /// cv::calibrateCamera for each camera, then cv::stereoCalibrate (fisheye: their
  /// cv::fisheye counterparts). Pair indices in the result count the Add calls from 0.
  /// Throws CalibrationError with fewer than min_pairs, or when OpenCV's fit fails.
  StereoCalibrationResult Calibrate() const;

 private:
  /// The fisheye branch of Calibrate: K, D, R, T and the RMS errors into `r`.
  void CalibrateFisheye(const std::vector<std::vector<cv::Point3f>>& obj, cv::Mat& K1, cv::Mat& D1, cv::Mat& K2,
                        cv::Mat& D2, cv::Mat& R, cv::Mat& T, StereoCalibrationResult* r) const;

  StereoCalibrationOptions options_;
  cv::Size size_;
  int seen_ = 0;
  std::vector<std::vector<cv::Point2f>> left_, right_;
  std::vector<int> used_, rejected_;
};

/// Calibrates the pair from `left[i]`, `right[i]` (same size, 8-bit): StereoCalibrator over
/// all pairs. Pairs where either image misses the board are skipped (pairs_rejected).
StereoCalibrationResult CalibrateStereo(const std::vector<cv::Mat>& left, const std::vector<cv::Mat>& right,
                                        const StereoCalibrationOptions& options);

/// The board's corner positions in its own frame (z = 0, metres), OpenCV's order.
std::vector<cv::Point3f> ChessboardCorners(const ChessboardSpec& board);

}  // namespace stereodock::vision
