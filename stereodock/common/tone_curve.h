// A camera's tone curve: how the linear light a pixel gathers becomes its 8-bit value
// (linear, the sRGB curve, or a pure gamma encoding). The renderer encodes with it
// (render/camera_response.h); the estimator decodes with it, since a pixel half covered by a
// sphere holds the mean of the two colours in linear light only (docs/fitness.md §4, 2a
// "The camera's tone curve").
#pragma once

#include <array>
#include <optional>
#include <string>

namespace stereodock {

enum class ToneCurve {
  kLinear,  ///< out = in (what the renderer makes; the default)
  kSrgb,    ///< IEC 61966-2-1: 12.92 x up to 0.0031308, else 1.055 x^(1/2.4) - 0.055
  kGamma,   ///< out = x^(1/gamma)
};
const char* ToneCurveName(ToneCurve c);

/// The encoding curve on x in 0..1 (clamped).
double EncodeTone(ToneCurve curve, double gamma, double x);
/// Its inverse on y in 0..1 (clamped): the linear light of an encoded value.
double DecodeTone(ToneCurve curve, double gamma, double y);

/// One camera's tone curve as a calibration item.
struct ToneResponse {
  ToneCurve curve = ToneCurve::kLinear;
  double gamma = 2.2;  ///< kGamma only: the encoding exponent is 1/gamma, in [0.2, 5]

  bool IsLinear() const { return curve == ToneCurve::kLinear; }
  bool IsValid(std::string* why) const;
  /// "linear", "srgb" or "gamma G" with G its gamma.
  std::string ToString() const;
};

/// Reads "linear", "srgb", "gamma" (2.2) or "gamma:G"; empty for anything else or a gamma
/// outside [0.2, 5].
std::optional<ToneResponse> ParseToneResponse(const std::string& text);

/// Linear light of each 8-bit value, on the same 0..255 scale: 255 · decode(v / 255).
using LinearizingTable = std::array<float, 256>;
LinearizingTable LinearizingTableOf(const ToneResponse& r);

}  // namespace stereodock
