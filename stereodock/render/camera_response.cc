// Camera response: white-balance gains and tone curve as a per-channel table (camera_response.h).
#include "stereodock/render/camera_response.h"

#include <algorithm>
#include <cmath>

#include "stereodock/common/check.h"

namespace stereodock::render {

bool CameraResponse::IsIdentity() const {
  return curve == ToneCurve::kLinear && gain_bgr == cv::Vec3d(1.0, 1.0, 1.0);
}

bool CameraResponse::IsValid(std::string* why) const {
  auto fail = [&](const char* m) {
    if (why) *why = m;
    return false;
  };
  if (curve == ToneCurve::kGamma && !(gamma >= 0.2 && gamma <= 5.0))
    return fail("response.gamma must be in 0.2..5");
  for (int k = 0; k < 3; ++k)
    if (!(gain_bgr[k] > 0.0 && gain_bgr[k] <= 10.0)) return fail("response.gain_bgr must be in (0, 10]");
  return true;
}

cv::Vec3d WarmerGains(double w) { return {1.0 - w, 1.0, 1.0 + w}; }

std::array<std::array<std::uint8_t, 256>, 3> ResponseTable(const CameraResponse& r) {
  std::array<std::array<std::uint8_t, 256>, 3> t{};
  for (int c = 0; c < 3; ++c)
    for (int v = 0; v < 256; ++v) {
      const double y = 255.0 * EncodeTone(r.curve, r.gamma, r.gain_bgr[c] * v / 255.0);
      t[c][v] = static_cast<std::uint8_t>(std::clamp(static_cast<int>(std::lround(y)), 0, 255));
    }
  return t;
}

void ApplyCameraResponse(const CameraResponse& r, cv::Mat* bgr) {
  STEREODOCK_CHECK(bgr != nullptr && (bgr->empty() || bgr->type() == CV_8UC3));
  if (r.IsIdentity() || bgr->empty()) return;
  const auto t = ResponseTable(r);
  cv::Mat lut(1, 256, CV_8UC3);
  for (int v = 0; v < 256; ++v) lut.at<cv::Vec3b>(0, v) = cv::Vec3b(t[0][v], t[1][v], t[2][v]);
  cv::LUT(*bgr, lut, *bgr);
}

}  // namespace stereodock::render
