// The water between the camera and a surface (docs/rendering.md "Light and water model"):
// the transmittance table exp(-c·d), and L_cam = B + (L - B)·T(t) with B the backscatter plus
// the LEDs' veil; the scalar code (Impl::Water) and its 8-lane AVX2 kernel for B (WaterVeil8).
#include <cmath>
#include <vector>

#include "stereodock/render/scene_impl.h"
#include "stereodock/render/scene_lanes.h"

namespace stereodock::render {

using internal::BuildTransmittance;
using internal::kLutMax;
using internal::kLutStep;
namespace internal {

void BuildTransmittance(const cv::Vec3d& c, std::vector<V3>* lut) {
  const int n = static_cast<int>(kLutMax / kLutStep) + 1;
  // One entry more than indexed (a copy of the last): 4-wide loads of an entry's 3 floats.
  lut->resize(n + 1);
  // Recurrence in double: T(k+1) = T(k) · exp(-c·step).
  double q[3], t[3] = {1.0, 1.0, 1.0};
  for (int k = 0; k < 3; ++k) q[k] = std::exp(-c[k] * kLutStep);
  for (int i = 0; i < n; ++i) {
    (*lut)[i] = V3(static_cast<float>(t[0]), static_cast<float>(t[1]), static_cast<float>(t[2]));
    for (int k = 0; k < 3; ++k) t[k] *= q[k];
  }
  (*lut)[n] = (*lut)[n - 1];
}


#if defined(__x86_64__) && defined(__GNUC__)
STEREODOCK_AVX2 void WaterVeil8(const CameraFrame& f, __m256 dx, __m256 dy, __m256 dz, float beam_inv_se,
                                __m256* Bb, __m256* Bg, __m256* Br) {
  *Bb = _mm256_set1_ps(f.backscatter.x), *Bg = _mm256_set1_ps(f.backscatter.y), *Br = _mm256_set1_ps(f.backscatter.z);
  if (!(f.led_veil > 0.f)) return;
  __m256 b = _mm256_setzero_ps();
  for (int i = 0; i < f.n_leds; ++i) b = _mm256_add_ps(b, Beam8(dx, dy, dz, f.led[i].axis_C, beam_inv_se));
  const __m256 v = _mm256_mul_ps(_mm256_set1_ps(f.led_veil * 0.5f), b);
  *Bb = _mm256_add_ps(*Bb, _mm256_mul_ps(_mm256_set1_ps(f.led_bgr.x), v));
  *Bg = _mm256_add_ps(*Bg, _mm256_mul_ps(_mm256_set1_ps(f.led_bgr.y), v));
  *Br = _mm256_add_ps(*Br, _mm256_mul_ps(_mm256_set1_ps(f.led_bgr.z), v));
}
#endif

}  // namespace internal

V3 SceneRenderer::Impl::Water(const CameraFrame& f, const V3& L, float t, const V3& d_C) const {
  V3 B = f.backscatter;
  if (f.led_veil > 0.f) {
    float beam = 0.f;
    for (int k = 0; k < f.n_leds; ++k) beam += Beam(d_C, f.led[k].axis_C);
    B += f.led_bgr * (f.led_veil * 0.5f * beam);
  }
  const V3& Tt = f.Trans(t);
  return B + (L - B) * Tt;
}

}  // namespace stereodock::render
