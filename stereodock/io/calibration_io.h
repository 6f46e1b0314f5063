// Stereo calibration files in OpenCV's cv::FileStorage YAML stereo format (docs/files.md):
// `%YAML:1.0`, image_width, image_height, an optional distortion_model (ROS names) and
// opencv-matrix nodes K1, D1, K2, D2, R, T with OpenCV's meaning X_right = R * X_left + T
// (T in metres). io/ turns them into StereoRig.
#pragma once

#include <string>

#include "stereodock/geometry/stereo_rig.h"

namespace stereodock::io {

/// Loads a stereo calibration and builds the rig (the vehicle frame H follows from it,
/// see geometry/stereo_rig.h).
///
/// Accepted content: image_width, image_height (positive integers, px, shared by both
/// cameras); K1, K2: 3x3 pinhole matrices [fx 0 cx; 0 fy cy; 0 0 1] (px, zero skew);
/// D1, D2: the lens model's coefficients in OpenCV's order as 1xN or Nx1; R: 3x3 rotation
/// (orthonormal and det +1 within 1e-6); T: 3x1 or 1x3, metres, non-zero, |T| <= 5 m
/// (a larger baseline almost always means a calibration made in millimetres).
/// Matrices may be `dt: d` or `dt: f`. Other nodes (E, F, R1, P1, Q, ...) are ignored:
/// cv::stereoCalibrate users keep them in the same file. Duplicate nodes are errors.
///
/// The lens model (geometry::DistortionModel): the optional top-level `distortion_model`,
/// for both cameras, is `plumb_bob` (D has 4 or 5 coefficients: k1 k2 p1 p2 [k3]),
/// `rational_polynomial` (8: k1 k2 p1 p2 k3 k4 k5 k6, cv::CALIB_RATIONAL_MODEL) or
/// `equidistant` / `fisheye` (4: k1 k2 k3 k4, cv::fisheye). Without it each camera's count
/// decides: 4 or 5 plumb_bob, 8 rational_polynomial (so a fisheye file needs the key: 4
/// coefficients alone are k1 k2 p1 p2). 12 and 14 coefficients (OpenCV's thin prism and
/// tilted models) are refused as not supported.
///
/// Throws stereodock::InputError(path, field, reason): field is empty for whole-file
/// problems (missing, unreadable, not parseable, with the parser's line number) and the
/// node name otherwise, e.g. "D1" for "has 12 coefficients, OpenCV's thin prism model ...".
geometry::StereoRig LoadStereoCalibration(const std::string& path);

/// As LoadStereoCalibration, from the text of a file; `source` names it in errors.
geometry::StereoRig ParseStereoCalibration(const std::string& text, const std::string& source);

/// Writes `rig` in the format above: `distortion_model` and D with that model's coefficients
/// (1x5, 1x8 or 1x4), T as 3x1, `dt: d`, full precision. Both cameras must have the same
/// image size and lens model (the format has one of each; a plumb_bob camera beside a
/// rational one is written as rational_polynomial, the same lens). Throws
/// stereodock::InputError(path, "", reason) when the file cannot be written.
void SaveStereoCalibration(const std::string& path, const geometry::StereoRig& rig);

/// The text SaveStereoCalibration writes.
std::string FormatStereoCalibration(const geometry::StereoRig& rig);

}  // namespace stereodock::io
