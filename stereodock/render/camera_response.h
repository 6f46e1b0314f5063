// A camera's response from the rendered (linear) 8-bit signal to the pixel values it outputs:
// per-channel white-balance gains, then a tone curve (linear as rendered, sRGB, or a pure
// gamma encoding). SceneRenderer applies one per camera after everything else (noise,
// bubbles), so that the two cameras of a rig can differ as real ones do (docs/rendering.md
// "Camera response").
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include <opencv2/core.hpp>

#include "stereodock/common/tone_curve.h"

namespace stereodock::render {

using stereodock::ToneCurve;  // common/tone_curve.h: shared with the estimator, which decodes it
using stereodock::ToneCurveName;
using stereodock::EncodeTone;

/// Per camera: out = 255 · curve(min(1, gain_c · in / 255)), rounded, per channel (B, G, R).
/// White balance acts on the linear signal before the encoding, as in a camera's pipeline.
struct CameraResponse {
  ToneCurve curve = ToneCurve::kLinear;
  double gamma = 2.2;                  ///< kGamma only: the encoding exponent is 1/gamma
  cv::Vec3d gain_bgr{1.0, 1.0, 1.0};   ///< white-balance gains per channel (B, G, R)

  /// True when the response leaves every pixel unchanged (linear, unit gains).
  bool IsIdentity() const;
  bool IsValid(std::string* why) const;
};

/// Gains (B, G, R) = (1 - w, 1, 1 + w) of a camera `w` warmer (w = 0.1: 10 % more red and
/// 10 % less blue than its partner), |w| < 1.
cv::Vec3d WarmerGains(double w);

/// The table of `r`: per channel, the output for each input value 0..255.
std::array<std::array<std::uint8_t, 256>, 3> ResponseTable(const CameraResponse& r);

/// Applies `r` to a CV_8UC3 BGR image in place (nothing when r.IsIdentity()).
void ApplyCameraResponse(const CameraResponse& r, cv::Mat* bgr);

}  // namespace stereodock::render
