// Stage 7 of a camera's image (docs/rendering.md "Bubbles"): air bubbles near the cameras,
// composited over everything: a reflective rim where the bubble reflects totally (beyond the
// critical angle), a demagnified and whitened view of what is behind it through the middle,
// the LEDs' highlights; edges antialiased by the bubble's angular coverage of the pixel.
#include <algorithm>
#include <cmath>

#include "stereodock/render/camera_pass.h"

namespace stereodock::render {

using geometry::Vec3;
using internal::Dot;
using internal::kNear;
using internal::kWaterIor;
using internal::Normalized;

long SceneRenderer::Impl::CameraPass::DrawBubbles() {
  long pixels = 0;
  for (const Bubble& b : fe_.bubbles) pixels += DrawBubble(b);
  return pixels;
}

long SceneRenderer::Impl::CameraPass::DrawBubble(const Bubble& b) {
  const auto& camera = im_.rig.camera(geometry::kSides[cam_]);
  const Vec3 c_C = im_.rig.C_T_H(geometry::kSides[cam_]) * b.center_H;
  const double r = b.radius_m;
  if (!(r > 0.0) || c_C.z() <= r + kNear) return 0;
  const cv::Rect rect = internal::SphereRect(camera, im_.view_cone[cam_], c_C, r);
  if (rect.area() <= 0) return 0;
  const auto cpx = camera.Project(c_C);
  if (!cpx) return 0;
  constexpr float kDemag = 2.0f;
  const float ucx = static_cast<float>(cpx->x()), ucy = static_cast<float>(cpx->y());
  // Source region, copied before writing: the bubble's own pixels (what it is blended over)
  // and the magnified region its refracted view comes from. The two differ when the bubble's
  // centre lies outside the image and its rectangle is clipped: the refracted region can then
  // end before the visible part does.
  const int sx0 = std::clamp(std::min(rect.x, static_cast<int>(std::floor(ucx + (rect.x - ucx) * kDemag)) - 1), 0,
                             width_ - 1);
  const int sy0 = std::clamp(std::min(rect.y, static_cast<int>(std::floor(ucy + (rect.y - ucy) * kDemag)) - 1), 0,
                             height_ - 1);
  const int sx1 = std::clamp(
      std::max(rect.x + rect.width, static_cast<int>(std::ceil(ucx + (rect.x + rect.width - ucx) * kDemag)) + 1), 1,
      width_);
  const int sy1 = std::clamp(
      std::max(rect.y + rect.height, static_cast<int>(std::ceil(ucy + (rect.y + rect.height - ucy) * kDemag)) + 1), 1,
      height_);
  const cv::Rect src_rect(sx0, sy0, sx1 - sx0, sy1 - sy0);
  (*out_)(src_rect).copyTo(sc_->bubble_src);
  auto clean = [&](int x, int y) {  // pixel without its noise, from the copy
    const std::uint8_t* p = sc_->bubble_src.ptr<std::uint8_t>(y - sy0) + 3 * (x - sx0);
    const std::int8_t* nz = noisy_ ? NoiseRow(y) + 3 * x : nullptr;
    return V3(p[0] - (nz ? nz[0] : 0), p[1] - (nz ? nz[1] : 0), p[2] - (nz ? nz[2] : 0));
  };
  const V3 c = V3::From(c_C);
  const float cn = std::sqrt(Dot(c, c));
  const float rf = static_cast<float>(r);
  const float cone = std::asin(std::min(1.f, rf / cn));
  long pixels = 0;
  for (int y = rect.y; y < rect.y + rect.height; ++y) {
    for (int x = rect.x; x < rect.x + rect.width; ++x) {
      const V3 d = rays_[static_cast<std::size_t>(y) * width_ + x].d;
      const float bq = Dot(d, c);
      if (bq <= 0.f) continue;
      const float perp2 = std::max(0.f, cn * cn - bq * bq);
      const float theta = std::asin(std::min(1.f, std::sqrt(perp2) / cn));
      const float cov = std::clamp(0.5f - (theta - cone) * focal_px_, 0.f, 1.f);
      if (cov <= 0.f) continue;
      ++pixels;
      const float rho = std::min(1.f, std::sqrt(perp2) / rf);  // sin of incidence
      const float th = bq - std::sqrt(std::max(0.f, rf * rf - perp2));
      const V3 nrm = (d * th - c) * (1.f / rf);
      V3 rd = d - nrm * (2.f * Dot(d, nrm));
      const V3 rW = f_.R_WC * rd;
      const float up = -rW.z;
      V3 env = up > 0.f ? f_.env_side + (f_.env_up - f_.env_side) * std::min(1.f, up / 0.8f)
                        : f_.env_side + (f_.env_down - f_.env_side) * std::min(1.f, -up / 0.8f);
      for (int k = 0; k < f_.n_leds; ++k) {
        const V3 l = Normalized(f_.led[k].pos_C - d * th);
        const float a = std::max(0.f, Dot(rd, l));
        const float a2 = a * a, a4 = a2 * a2, a8 = a4 * a4, a16 = a8 * a8, a32 = a16 * a16;
        env += f_.led_bgr * (a32 * a32 * f_.led_power * 4000.f);
      }
      float R = 1.f;
      const float s2t = rho * rho * kWaterIor * kWaterIor;
      if (s2t < 1.f) {
        const float m = 1.f - std::sqrt(1.f - s2t);
        R = 0.02f + 0.98f * m * m * m * m * m;
      }
      const int srcx = std::clamp(static_cast<int>(std::lround(ucx + (x - ucx) * kDemag)), sx0, sx1 - 1);
      const int srcy = std::clamp(static_cast<int>(std::lround(ucy + (y - ucy) * kDemag)), sy0, sy1 - 1);
      const V3 behind = clean(srcx, srcy);
      const V3 through = behind * 0.75f + f_.env_up * 0.25f;
      const V3 col = env * R + through * (1.f - R);
      const V3 here = clean(x, y);
      Write(x, y, here + (col - here) * cov);
    }
  }
  return pixels;
}

}  // namespace stereodock::render
