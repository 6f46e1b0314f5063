// Stage 3 of a camera's image (docs/rendering.md "Code layout"): the reduced background
// interpolated to full size, as bilinear resizing would (x_src = (x + 0.5)/s - 0.5), with the
// sensor's noise added and the result saturated to 8 bit. Horizontally in floats at the
// reduced rows (DN × 4 in int16; SSE2 for background_scale 4, scalar otherwise), vertically
// in integers: (h0·w0 + h1·w1 + 64·noise + 32) / 64, with SSE2, AVX2 and AVX-512 kernels
// (the same integer steps, so the same bytes) and the scalar reference finishing each row.
#include <algorithm>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#endif

#include "stereodock/common/avx512_kernels.h"
#include "stereodock/common/cpu_features.h"
#include "stereodock/render/camera_pass.h"

namespace stereodock::render {

namespace {

// One output row of the vertical interpolation: (h0·w0 + h1·w1 + 64·noise + 32) / 64,
// saturated to 8 bit (h in DN × 4, weights in 1/16). Returns how many bytes it wrote (a
// multiple of the vector width); the caller finishes the row.
#if defined(__x86_64__) && defined(__GNUC__)
STEREODOCK_AVX2 int VerticalRowAvx2(const std::int16_t* h0, const std::int16_t* h1, std::int16_t w0, std::int16_t w1,
                                    const std::int8_t* nz, std::uint8_t* dst, int n) {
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
    // packus works within 128-bit lanes: restore the order.
    const __m256i packed = _mm256_permute4x64_epi64(_mm256_packus_epi16(v0, v1), 0xd8);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(dst + b), packed);
  }
  return b;
}
#endif

#if defined(__x86_64__) && defined(__GNUC__)
// VerticalRowAvx2 64 bytes at a time (AVX512BW, chosen at run time): the same integer steps.
STEREODOCK_AVX512_KERNELS_BEGIN  // GCC 12 bug 105593 (common/avx512_kernels.h)
__attribute__((target("avx512f,avx512bw"))) int VerticalRowAvx512(const std::int16_t* h0, const std::int16_t* h1,
                                                                std::int16_t w0, std::int16_t w1,
                                                                const std::int8_t* nz, std::uint8_t* dst, int n) {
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
    // packus works within 128-bit lanes: restore the order.
    _mm512_storeu_si512(dst + b, _mm512_permutexvar_epi64(order, _mm512_packus_epi16(v0, v1)));
  }
  return b;
}
STEREODOCK_AVX512_KERNELS_END
#endif

int VerticalRowSse2(const std::int16_t* h0, const std::int16_t* h1, std::int16_t w0, std::int16_t w1,
                    const std::int8_t* nz, std::uint8_t* dst, int n) {
  int b = 0;
#if defined(__SSE2__)
  const __m128i vw0 = _mm_set1_epi16(w0), vw1 = _mm_set1_epi16(w1), round = _mm_set1_epi16(32);
  for (; b + 16 <= n; b += 16) {
    const __m128i a0 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(h0 + b));
    const __m128i a1 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(h0 + b + 8));
    const __m128i c0 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(h1 + b));
    const __m128i c1 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(h1 + b + 8));
    const __m128i nn = _mm_loadu_si128(reinterpret_cast<const __m128i*>(nz + b));
    // int8 -> int16 (sign-extended), times 64.
    const __m128i n0 = _mm_slli_epi16(_mm_srai_epi16(_mm_unpacklo_epi8(nn, nn), 8), 6);
    const __m128i n1 = _mm_slli_epi16(_mm_srai_epi16(_mm_unpackhi_epi8(nn, nn), 8), 6);
    __m128i v0 = _mm_add_epi16(_mm_mullo_epi16(a0, vw0), _mm_mullo_epi16(c0, vw1));
    __m128i v1 = _mm_add_epi16(_mm_mullo_epi16(a1, vw0), _mm_mullo_epi16(c1, vw1));
    v0 = _mm_srai_epi16(_mm_add_epi16(_mm_add_epi16(v0, n0), round), 6);
    v1 = _mm_srai_epi16(_mm_add_epi16(_mm_add_epi16(v1, n1), round), 6);
    _mm_storeu_si128(reinterpret_cast<__m128i*>(dst + b), _mm_packus_epi16(v0, v1));
  }
#else
  (void)h0, (void)h1, (void)w0, (void)w1, (void)nz, (void)dst, (void)n;
#endif
  return b;
}

bool HasAvx512() { return stereodock::internal::CpuHasAvx512(); }

int VerticalRow(bool avx2, const std::int16_t* h0, const std::int16_t* h1, std::int16_t w0, std::int16_t w1,
                const std::int8_t* nz, std::uint8_t* dst, int n) {
#if defined(__x86_64__) && defined(__GNUC__)
  if (avx2) {
    const int b = HasAvx512() ? VerticalRowAvx512(h0, h1, w0, w1, nz, dst, n) : 0;
    return b + VerticalRowAvx2(h0 + b, h1 + b, w0, w1, nz + b, dst + b, n - b);
  }
#endif
  return VerticalRowSse2(h0, h1, w0, w1, nz, dst, n);
}

}  // namespace

void SceneRenderer::Impl::CameraPass::InterpolateToFullSize() {
  const int row_bytes = 3 * width_;
  sc_->wide_rows.resize(static_cast<std::size_t>(im_.reduced_h) * row_bytes);
  for (int i = 0; i < im_.reduced_h; ++i)
    WidenRow(&sc_->reduced_bgr[3 * static_cast<std::size_t>(i) * im_.reduced_w],
             &sc_->wide_rows[static_cast<std::size_t>(i) * row_bytes]);
  out_->create(height_, width_, CV_8UC3);
  static const std::int8_t kZeros[4096 * 3] = {};
  for (int y = 0; y < height_; ++y) {
    const std::int16_t* h0 = &sc_->wide_rows[static_cast<std::size_t>(im_.vinterp_row0[y]) * row_bytes];
    const std::int16_t* h1 = &sc_->wide_rows[static_cast<std::size_t>(im_.vinterp_row1[y]) * row_bytes];
    const std::int16_t w1 = im_.vinterp_w1[y], w0 = static_cast<std::int16_t>(16 - w1);
    const std::int8_t* nz = noisy_ ? NoiseRow(y) : kZeros;
    std::uint8_t* dst = out_->ptr<std::uint8_t>(y);
    const int b = VerticalRow(use_avx2_, h0, h1, w0, w1, nz, dst, row_bytes);
    for (int k = b; k < row_bytes; ++k) {
      const int v = (h0[k] * w0 + h1[k] * w1 + nz[k] * 64 + 32) >> 6;
      dst[k] = static_cast<std::uint8_t>(std::clamp(v, 0, 255));
    }
  }
}

void SceneRenderer::Impl::CameraPass::WidenRow(const float* src, std::int16_t* dst) const {
  int x = 0;
#if defined(__SSE2__)
  if (im_.background_scale == 4) {
    // Pixels 4j+2 .. 4j+9 lie between samples j, j+1, j+2 with weights 1/8, 3/8, 5/8,
    // 7/8: 24 values from 4 loads and shuffles per two intervals.
    for (; x < 2; ++x)
      for (int c = 0; c < 3; ++c) dst[3 * x + c] = static_cast<std::int16_t>(4.0f * src[c] + 0.5f);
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
    // Loads read 4 floats at 3j + 3: the last interval with a full load is j = reduced_w - 3.
    int j = 0;
    for (; j + 2 <= im_.reduced_w - 2; j += 2) {
      __m128i p[6];
      interval(src + 3 * j, &p[0], &p[1], &p[2]);
      interval(src + 3 * j + 3, &p[3], &p[4], &p[5]);
      std::int16_t* o = dst + 3 * (4 * j + 2);
      _mm_storeu_si128(reinterpret_cast<__m128i*>(o), _mm_packs_epi32(p[0], p[1]));
      _mm_storeu_si128(reinterpret_cast<__m128i*>(o + 8), _mm_packs_epi32(p[2], p[3]));
      _mm_storeu_si128(reinterpret_cast<__m128i*>(o + 16), _mm_packs_epi32(p[4], p[5]));
    }
    x = 4 * j + 2;
  }
#endif
  // The scalar reference (the rest of the row, or all of it).
  for (; x < width_; ++x) {
    const float* a = src + im_.hinterp_off0[x];
    const float* b = src + im_.hinterp_off1[x];
    const float t = im_.hinterp_w1[x] * (1.0f / 256.0f);
    for (int c = 0; c < 3; ++c) dst[3 * x + c] = static_cast<std::int16_t>(4.0f * (a[c] + (b[c] - a[c]) * t) + 0.5f);
  }
}

}  // namespace stereodock::render
