// Small AVX2 helpers of the scene renderer's 8-lane kernels (internal): selects, dot
// products, the compare-and-select forms of std::clamp / min / max (so that a kernel does the
// scalar code's operations and gives its values), the transmittance table, the LED beam and
// the Phong lobe. The kernels are chosen at run time (HasAvx2); no FMA anywhere.
#pragma once

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#endif

#include "stereodock/common/cpu_features.h"
#include "stereodock/render/scene_frame.h"

namespace stereodock::render::internal {

inline bool HasAvx2() { return stereodock::internal::CpuHasAvx2(); }

#if defined(__x86_64__) && defined(__GNUC__)
// (Helpers instead of lambdas: a lambda would not inherit the target attribute.)
#define STEREODOCK_AVX2 __attribute__((target("avx2")))

// Every lane v.
STEREODOCK_AVX2 inline __m256 Splat8(float v) { return _mm256_set1_ps(v); }
// Per lane m ? x : y (m all ones or zero).
STEREODOCK_AVX2 inline __m256 Sel8(__m256 m, __m256 x, __m256 y) { return _mm256_blendv_ps(y, x, m); }
// Offsets (3 floats an entry) of the transmittance table entries of distances d (Trans).
STEREODOCK_AVX2 inline __m256i TransIndex8(__m256 d, __m256 tscale, __m256i tlast) {
  __m256i i = _mm256_cvttps_epi32(_mm256_mul_ps(d, tscale));
  i = _mm256_min_epi32(_mm256_max_epi32(i, _mm256_setzero_si256()), tlast);
  return _mm256_mullo_epi32(i, _mm256_set1_epi32(3));
}
STEREODOCK_AVX2 inline __m256 Dot8(__m256 ax, __m256 ay, __m256 az, __m256 bx, __m256 by, __m256 bz) {
  return _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(ax, bx), _mm256_mul_ps(ay, by)), _mm256_mul_ps(az, bz));
}
// std::clamp(v, lo, hi): (v < lo) ? lo : (hi < v) ? hi : v.
STEREODOCK_AVX2 inline __m256 Clamp8(__m256 v, __m256 lo, __m256 hi) {
  return Sel8(_mm256_cmp_ps(v, lo, _CMP_LT_OQ), lo, Sel8(_mm256_cmp_ps(hi, v, _CMP_LT_OQ), hi, v));
}
// std::max(0.f, v): (0 < v) ? v : 0.
STEREODOCK_AVX2 inline __m256 Max0(__m256 v) {
  const __m256 zero = _mm256_setzero_ps();
  return Sel8(_mm256_cmp_ps(zero, v, _CMP_LT_OQ), v, zero);
}

// std::min(a, b): (b < a) ? b : a;  std::max(a, b): (a < b) ? b : a.
STEREODOCK_AVX2 inline __m256 Min8(__m256 a, __m256 b) { return Sel8(_mm256_cmp_ps(b, a, _CMP_LT_OQ), b, a); }
STEREODOCK_AVX2 inline __m256 Max8(__m256 a, __m256 b) { return Sel8(_mm256_cmp_ps(a, b, _CMP_LT_OQ), b, a); }

// The transmittance table entry of each lane's distance (Trans), per channel.
STEREODOCK_AVX2 inline void Trans8(const float* Tf, __m256 d, __m256i tlast, __m256* tb, __m256* tg, __m256* tr) {
  const __m256i i = TransIndex8(d, _mm256_set1_ps(1.0f / kLutStep), tlast);
  *tb = _mm256_i32gather_ps(Tf, i, 4);
  *tg = _mm256_i32gather_ps(Tf + 1, i, 4);
  *tr = _mm256_i32gather_ps(Tf + 2, i, 4);
}
// Impl::Beam of the directions (x, y, z).
STEREODOCK_AVX2 inline __m256 Beam8(__m256 x, __m256 y, __m256 z, const V3& axis, float inv_se) {
  const __m256 one = _mm256_set1_ps(1.f);
  const __m256 ca = Dot8(x, y, z, _mm256_set1_ps(axis.x), _mm256_set1_ps(axis.y), _mm256_set1_ps(axis.z));
  const __m256 g = _mm256_sub_ps(one, _mm256_mul_ps(_mm256_sub_ps(one, ca), _mm256_set1_ps(inv_se)));
  return _mm256_and_ps(_mm256_cmp_ps(g, _mm256_setzero_ps(), _CMP_GT_OQ), _mm256_mul_ps(g, g));
}
// Impl::Phong.
STEREODOCK_AVX2 inline __m256 Phong8(__m256 x, __m256 shin) {
  return _mm256_div_ps(x, _mm256_add_ps(_mm256_sub_ps(shin, _mm256_mul_ps(shin, x)), x));
}

#endif

}  // namespace stereodock::render::internal
