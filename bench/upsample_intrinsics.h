// The hand-written SSE2 / AVX2 / AVX-512 kernels of the renderer's upsampling stage that
// render/upsample_kernel.cc (Highway, docs/simd.md) replaced, kept for bench/upsample_bench.cc's
// old-against-new rows until that comparison is accepted; the code as it was in
// render/upsample.cc at ba294ee (the 4 × widening's interval loop as a function of the row).
// Not used by the library.
#pragma once

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>

#include <algorithm>
#include <cstdint>

#include "stereodock/common/avx512_kernels.h"
#include "stereodock/common/cpu_features.h"

namespace stereodock::bench::upsample_intrinsics {

__attribute__((target("avx2"))) inline int VerticalRowAvx2(const std::int16_t* h0, const std::int16_t* h1,
                                                           std::int16_t w0, std::int16_t w1, const std::int8_t* nz,
                                                           std::uint8_t* dst, int n) {
  const __m256i vw0 = _mm256_set1_epi16(w0), vw1 = _mm256_set1_epi16(w1), round = _mm256_set1_epi16(32);
  int b = 0;
  for (; b + 32 <= n; b += 32) {
    const __m256i a0 = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(h0 + b));
    const __m256i a1 = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(h0 + b + 16));
    const __m256i c0 = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(h1 + b));
    const __m256i c1 = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(h1 + b + 16));
    const __m256i n0 = _mm256_slli_epi16(
        _mm256_cvtepi8_epi16(_mm_loadu_si128(reinterpret_cast<const __m128i*>(nz + b))), 6);
    const __m256i n1 = _mm256_slli_epi16(
        _mm256_cvtepi8_epi16(_mm_loadu_si128(reinterpret_cast<const __m128i*>(nz + b + 16))), 6);
    __m256i v0 = _mm256_add_epi16(_mm256_mullo_epi16(a0, vw0), _mm256_mullo_epi16(c0, vw1));
    __m256i v1 = _mm256_add_epi16(_mm256_mullo_epi16(a1, vw0), _mm256_mullo_epi16(c1, vw1));
    v0 = _mm256_srai_epi16(_mm256_add_epi16(_mm256_add_epi16(v0, n0), round), 6);
    v1 = _mm256_srai_epi16(_mm256_add_epi16(_mm256_add_epi16(v1, n1), round), 6);
    const __m256i packed = _mm256_permute4x64_epi64(_mm256_packus_epi16(v0, v1), 0xd8);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(dst + b), packed);
  }
  return b;
}

STEREODOCK_AVX512_KERNELS_BEGIN  // GCC 12 bug 105593 (common/avx512_kernels.h)
__attribute__((target("avx512f,avx512bw"))) inline int VerticalRowAvx512(const std::int16_t* h0,
                                                                         const std::int16_t* h1, std::int16_t w0,
                                                                         std::int16_t w1, const std::int8_t* nz,
                                                                         std::uint8_t* dst, int n) {
  const __m512i vw0 = _mm512_set1_epi16(w0), vw1 = _mm512_set1_epi16(w1), round = _mm512_set1_epi16(32);
  const __m512i order = _mm512_setr_epi64(0, 2, 4, 6, 1, 3, 5, 7);
  int b = 0;
  for (; b + 64 <= n; b += 64) {
    const __m512i a0 = _mm512_loadu_si512(h0 + b), a1 = _mm512_loadu_si512(h0 + b + 32);
    const __m512i c0 = _mm512_loadu_si512(h1 + b), c1 = _mm512_loadu_si512(h1 + b + 32);
    const __m512i n0 = _mm512_slli_epi16(
        _mm512_cvtepi8_epi16(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(nz + b))), 6);
    const __m512i n1 = _mm512_slli_epi16(
        _mm512_cvtepi8_epi16(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(nz + b + 32))), 6);
    __m512i v0 = _mm512_add_epi16(_mm512_mullo_epi16(a0, vw0), _mm512_mullo_epi16(c0, vw1));
    __m512i v1 = _mm512_add_epi16(_mm512_mullo_epi16(a1, vw0), _mm512_mullo_epi16(c1, vw1));
    v0 = _mm512_srai_epi16(_mm512_add_epi16(_mm512_add_epi16(v0, n0), round), 6);
    v1 = _mm512_srai_epi16(_mm512_add_epi16(_mm512_add_epi16(v1, n1), round), 6);
    _mm512_storeu_si512(dst + b, _mm512_permutexvar_epi64(order, _mm512_packus_epi16(v0, v1)));
  }
  return b;
}
STEREODOCK_AVX512_KERNELS_END

inline int VerticalRowSse2(const std::int16_t* h0, const std::int16_t* h1, std::int16_t w0, std::int16_t w1,
                           const std::int8_t* nz, std::uint8_t* dst, int n) {
  int b = 0;
  const __m128i vw0 = _mm_set1_epi16(w0), vw1 = _mm_set1_epi16(w1), round = _mm_set1_epi16(32);
  for (; b + 16 <= n; b += 16) {
    const __m128i a0 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(h0 + b));
    const __m128i a1 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(h0 + b + 8));
    const __m128i c0 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(h1 + b));
    const __m128i c1 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(h1 + b + 8));
    const __m128i nn = _mm_loadu_si128(reinterpret_cast<const __m128i*>(nz + b));
    const __m128i n0 = _mm_slli_epi16(_mm_srai_epi16(_mm_unpacklo_epi8(nn, nn), 8), 6);
    const __m128i n1 = _mm_slli_epi16(_mm_srai_epi16(_mm_unpackhi_epi8(nn, nn), 8), 6);
    __m128i v0 = _mm_add_epi16(_mm_mullo_epi16(a0, vw0), _mm_mullo_epi16(c0, vw1));
    __m128i v1 = _mm_add_epi16(_mm_mullo_epi16(a1, vw0), _mm_mullo_epi16(c1, vw1));
    v0 = _mm_srai_epi16(_mm_add_epi16(_mm_add_epi16(v0, n0), round), 6);
    v1 = _mm_srai_epi16(_mm_add_epi16(_mm_add_epi16(v1, n1), round), 6);
    _mm_storeu_si128(reinterpret_cast<__m128i*>(dst + b), _mm_packus_epi16(v0, v1));
  }
  return b;
}

/// 0 AVX-512 (+ AVX2 for the rest), 1 AVX2, 2 SSE2.
inline bool PathAvailable(int path) {
  if (path == 0) return stereodock::internal::CpuHasAvx2() && stereodock::internal::CpuHasAvx512();
  if (path == 1) return stereodock::internal::CpuHasAvx2();
  return true;
}
inline const char* PathName(int path) {
  return path == 0 ? "avx512 intrinsics" : path == 1 ? "avx2 intrinsics" : "sse2 intrinsics";
}

/// The old InterpolateToFullSize's row: the vector kernel of `path`, the scalar tail.
inline void VerticalRow(int path, const std::int16_t* h0, const std::int16_t* h1, std::int16_t w0, std::int16_t w1,
                        const std::int8_t* nz, std::uint8_t* dst, int n) {
  int b = 0;
  if (path <= 1) {
    b = path == 0 ? VerticalRowAvx512(h0, h1, w0, w1, nz, dst, n) : 0;
    b += VerticalRowAvx2(h0 + b, h1 + b, w0, w1, nz + b, dst + b, n - b);
  } else {
    b = VerticalRowSse2(h0, h1, w0, w1, nz, dst, n);
  }
  for (int k = b; k < n; ++k) {
    const int v = (h0[k] * w0 + h1[k] * w1 + nz[k] * 64 + 32) >> 6;
    dst[k] = static_cast<std::uint8_t>(std::clamp(v, 0, 255));
  }
}

/// The old WidenRow's SSE2 loop for background_scale 4: the intervals 0 .. J - 1 of a row of
/// reduced_w samples (J = the even count below reduced_w - 2) into dst (pixel 2 onwards);
/// returns J.
inline int WidenIntervalsX4Sse2(const float* src, int reduced_w, std::int16_t* dst_pixel2) {
  const __m128 k4 = _mm_set1_ps(4.0f / 8.0f);
  const __m128 wa0 = _mm_mul_ps(_mm_setr_ps(7, 7, 7, 5), k4), wb0 = _mm_mul_ps(_mm_setr_ps(1, 1, 1, 3), k4);
  const __m128 wa1 = _mm_mul_ps(_mm_setr_ps(5, 5, 3, 3), k4), wb1 = _mm_mul_ps(_mm_setr_ps(3, 3, 5, 5), k4);
  const __m128 wa2 = _mm_mul_ps(_mm_setr_ps(3, 1, 1, 1), k4), wb2 = _mm_mul_ps(_mm_setr_ps(5, 7, 7, 7), k4);
  auto interval = [&](const float* v, __m128i* o0, __m128i* o1, __m128i* o2) {
    const __m128 a = _mm_loadu_ps(v), b = _mm_loadu_ps(v + 3);
    const __m128 r0 = _mm_add_ps(_mm_mul_ps(_mm_shuffle_ps(a, a, _MM_SHUFFLE(0, 2, 1, 0)), wa0),
                                 _mm_mul_ps(_mm_shuffle_ps(b, b, _MM_SHUFFLE(0, 2, 1, 0)), wb0));
    const __m128 r1 = _mm_add_ps(_mm_mul_ps(_mm_shuffle_ps(a, a, _MM_SHUFFLE(1, 0, 2, 1)), wa1),
                                 _mm_mul_ps(_mm_shuffle_ps(b, b, _MM_SHUFFLE(1, 0, 2, 1)), wb1));
    const __m128 r2 = _mm_add_ps(_mm_mul_ps(_mm_shuffle_ps(a, a, _MM_SHUFFLE(2, 1, 0, 2)), wa2),
                                 _mm_mul_ps(_mm_shuffle_ps(b, b, _MM_SHUFFLE(2, 1, 0, 2)), wb2));
    *o0 = _mm_cvtps_epi32(r0);
    *o1 = _mm_cvtps_epi32(r1);
    *o2 = _mm_cvtps_epi32(r2);
  };
  int j = 0;
  for (; j + 2 <= reduced_w - 2; j += 2) {
    __m128i p[6];
    interval(src + 3 * j, &p[0], &p[1], &p[2]);
    interval(src + 3 * j + 3, &p[3], &p[4], &p[5]);
    std::int16_t* o = dst_pixel2 + 3 * (4 * j);
    _mm_storeu_si128(reinterpret_cast<__m128i*>(o), _mm_packs_epi32(p[0], p[1]));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(o + 8), _mm_packs_epi32(p[2], p[3]));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(o + 16), _mm_packs_epi32(p[4], p[5]));
  }
  return j;
}

}  // namespace stereodock::bench::upsample_intrinsics
#endif
