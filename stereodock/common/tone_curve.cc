// Tone curves: encoding, decoding, names and the decoding table (tone_curve.h).
#include "stereodock/common/tone_curve.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace stereodock {

const char* ToneCurveName(ToneCurve c) {
  switch (c) {
    case ToneCurve::kLinear: return "linear";
    case ToneCurve::kSrgb: return "srgb";
    case ToneCurve::kGamma: return "gamma";
  }
  return "?";
}

double EncodeTone(ToneCurve curve, double gamma, double x) {
  x = std::clamp(x, 0.0, 1.0);
  switch (curve) {
    case ToneCurve::kLinear: return x;
    case ToneCurve::kSrgb: return x <= 0.0031308 ? 12.92 * x : 1.055 * std::pow(x, 1.0 / 2.4) - 0.055;
    case ToneCurve::kGamma: return std::pow(x, 1.0 / gamma);
  }
  return x;
}

double DecodeTone(ToneCurve curve, double gamma, double y) {
  y = std::clamp(y, 0.0, 1.0);
  switch (curve) {
    case ToneCurve::kLinear: return y;
    case ToneCurve::kSrgb: return y <= 0.04045 ? y / 12.92 : std::pow((y + 0.055) / 1.055, 2.4);
    case ToneCurve::kGamma: return std::pow(y, gamma);
  }
  return y;
}

bool ToneResponse::IsValid(std::string* why) const {
  if (curve == ToneCurve::kGamma && !(gamma >= 0.2 && gamma <= 5.0)) {
    if (why) *why = "gamma must be in 0.2..5";
    return false;
  }
  return true;
}

std::string ToneResponse::ToString() const {
  if (curve != ToneCurve::kGamma) return ToneCurveName(curve);
  char buf[32];
  std::snprintf(buf, sizeof buf, "gamma %g", gamma);
  return buf;
}

std::optional<ToneResponse> ParseToneResponse(const std::string& text) {
  if (text == "linear") return ToneResponse{ToneCurve::kLinear, 2.2};
  if (text == "srgb") return ToneResponse{ToneCurve::kSrgb, 2.2};
  if (text == "gamma") return ToneResponse{ToneCurve::kGamma, 2.2};
  if (text.rfind("gamma:", 0) != 0) return std::nullopt;
  const std::string number = text.substr(6);
  char* end = nullptr;
  const double g = std::strtod(number.c_str(), &end);
  if (number.empty() || end != number.c_str() + number.size()) return std::nullopt;
  ToneResponse r{ToneCurve::kGamma, g};
  if (!r.IsValid(nullptr)) return std::nullopt;
  return r;
}

LinearizingTable LinearizingTableOf(const ToneResponse& r) {
  LinearizingTable t{};
  for (int v = 0; v < 256; ++v) t[v] = static_cast<float>(255.0 * DecodeTone(r.curve, r.gamma, v / 255.0));
  return t;
}

}  // namespace stereodock
