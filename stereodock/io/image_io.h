// Loading and saving the images of a stereo pair with checks that name the file: missing,
// unreadable or truncated files, wrong channel count or depth, left and right of different
// sizes, and a size that does not match the calibration.
#pragma once

#include <opencv2/core.hpp>
#include <string>

#include "stereodock/geometry/stereo_rig.h"

namespace stereodock::io {

/// Loads one 8-bit, 3-channel colour image (BGR, CV_8UC3). PNG and JPEG are accepted.
///
/// Truncation is detected before decoding, from the file's own structure: a PNG must have
/// its signature, IHDR first, every chunk complete within the file and an IEND chunk; a
/// JPEG must start with SOI and end with EOI. (OpenCV 4.6's imread/imdecode do return an
/// empty image for a truncated PNG, but libpng prints "libpng error: ..." to stderr, and
/// libjpeg returns a partly grey image for a truncated JPEG; checking the structure first
/// is exact, silent and independent of the OpenCV version.) The decoded image must be
/// CV_8UC3: greyscale, alpha or 16-bit images are errors, not converted, because the hue
/// masks need true colour and a silent conversion would hide a wrong input.
///
/// Images larger than 2^26 pixels (8192x8192) by their PNG/JPEG header are refused before
/// decoding, so that a small file cannot make the decoder allocate gigabytes.
///
/// Throws stereodock::InputError(path, field, reason); field is "" for a missing or
/// unreadable file, "format" for a bad or truncated file, "image size" for a header size
/// above the limit, "channels" or "depth" for a decoded image of the wrong type.
cv::Mat LoadColorImage(const std::string& path);

/// As LoadColorImage, from the bytes of a file; `source` names it in errors.
cv::Mat DecodeColorImage(const std::string& bytes, const std::string& source);

/// A stereo pair, each CV_8UC3 BGR.
struct StereoPair {
  cv::Mat left;
  cv::Mat right;
};

/// Loads both images and checks that they have the same size and the calibration's size
/// (`rig.width()` x `rig.height()`). Throws stereodock::InputError naming the offending
/// file; size errors have field "image size" and name both sizes, e.g.
/// "R.png: image size: 320x240 differs from the left image L.png (640x480)".
StereoPair LoadStereoPair(const std::string& left_path, const std::string& right_path,
                          const geometry::StereoRig& rig);

/// As LoadStereoPair, from the bytes of the two files; the names are used in errors.
StereoPair DecodeStereoPair(const std::string& left_bytes, const std::string& right_bytes,
                            const std::string& left_name, const std::string& right_name,
                            const geometry::StereoRig& rig);

/// Writes `image` (8-bit, 1 or 3 channels) in the format of the path's extension (.png
/// recommended; .jpg, .bmp, ... as OpenCV supports). Throws stereodock::InputError(path,
/// field, reason) when the extension is unknown or the file cannot be written.
void SaveImage(const std::string& path, const cv::Mat& image, const std::string& field = "");

/// Why `bytes` is not a complete PNG or JPEG file; empty when the structure is intact.
/// Exposed for tests.
std::string ImageStructureProblem(const std::string& bytes);

}  // namespace stereodock::io
