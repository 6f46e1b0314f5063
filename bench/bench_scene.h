// Shared, fixed-seed inputs of the benchmarks (docs/benchmarks.md): a rig (the default
// pinhole rig of docs/parameters.md, or one of three distorted rigs), the marker, one
// rendered 640x480 stereo pair at a servoing-like pose through that rig's lenses, and its
// colour codes.
#pragma once

#include <opencv2/core.hpp>

#include "stereodock/geometry/stereo_rig.h"
#include "stereodock/marker/marker_model.h"
#include "stereodock/render/marker_renderer.h"
#include "stereodock/vision/hue_masks.h"

namespace stereodock::bench {

/// The rigs the benchmarks run on (benchmark argument `rig`).
enum class BenchRig {
  kPinhole = 0,    ///< the default rig: f = 400 px, no distortion
  kRadTan5 = 1,    ///< the validation set's rig (docs/validation.md): plumb_bob, k1 -0.14 / -0.155
  kRational8 = 2,  ///< rational_polynomial (8 coefficients), barrel of about k1 -0.15
  kFisheye = 3,    ///< equidistant (cv::fisheye), f = 340 px, 65° off the axis in the corners
};
const char* BenchRigName(BenchRig r);

/// Built once per rig (first use) and shared by every benchmark; read-only afterwards.
struct BenchScene {
  geometry::StereoRig rig;
  marker::MarkerModel marker;
  geometry::Isometry3 H_T_M_true;     ///< x 0.6, y 0.05, z -0.067 m, small roll/pitch/yaw
  render::StereoImages images;        ///< rendered with noise_sigma = 2
  vision::StereoCodes codes;          ///< HueMasker output of `images`
};

const BenchScene& Scene(BenchRig rig = BenchRig::kPinhole);

/// The paper's real-time rate: generations of 60 individuals per 33 ms frame (i7-3770).
inline constexpr double kPaperGenerationsPer33ms = 9.0;

}  // namespace stereodock::bench
