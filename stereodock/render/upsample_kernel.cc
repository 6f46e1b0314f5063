// The upsampling stage's row kernels (render/upsample_kernel.h): the scalar references and
// one Highway kernel each, compiled for every target of common/simd_targets.h
// (hwy/foreach_target.h re-includes this file once per target). Compiled with
// -ffp-contract=off (stereodock/CMakeLists.txt), so that the widening's two products and
// their sum round separately on every target, as in the reference.
//
// Widening: a vector of N float lanes holds the outputs 3 N / 12 = N / 4 intervals produce
// in 3 vectors; each output lane takes its two inputs from one load at sample j0 and one at
// sample j0 + 1 (TableLookupLanes with the same indices: pshufb, vpermps, NEON's tbl) and its
// weights from the output's pixel k. NearestInt rounds ties to even (cvtps2dq, NEON's
// fcvtns), DemoteTo saturates to int16 (packssdw, sqxtn). Blocks of N / 4 intervals while the
// loads stay inside src, then blocks of one interval in 4 lanes, then the reference.
//
// Vertical interpolation: 16-bit lanes, wrap-around products and sums (pmullw; within the
// contract they do not wrap), an arithmetic shift and DemoteTo's saturation to 8 bit
// (packuswb, sqxtun); a row's last bytes (fewer than a vector) through the reference.
#include "stereodock/common/simd_targets.h"
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "stereodock/render/upsample_kernel.cc"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include "stereodock/render/upsample_kernel.h"

#ifndef STEREODOCK_RENDER_UPSAMPLE_KERNEL_ONCE_
#define STEREODOCK_RENDER_UPSAMPLE_KERNEL_ONCE_
#include <algorithm>
#include <cmath>

namespace stereodock::render::internal {

// The weights of pixel k of an interval on its two samples, × 4 (DN × 4): (7 - 2 k) / 2 and
// (1 + 2 k) / 2, exact in float.
constexpr float kWeightA[4] = {3.5f, 2.5f, 1.5f, 0.5f};
constexpr float kWeightB[4] = {0.5f, 1.5f, 2.5f, 3.5f};

void WidenIntervalsX4Scalar(const float* src, int intervals, std::int16_t* dst) {
  for (int j = 0; j < intervals; ++j) {
    const float* a = src + 3 * j;
    std::int16_t* o = dst + 12 * j;
    for (int k = 0; k < 4; ++k) {
      for (int c = 0; c < 3; ++c) {
        const float r = a[c] * kWeightA[k] + a[3 + c] * kWeightB[k];
        const float rounded = std::clamp(std::nearbyint(r), -32768.0f, 32767.0f);  // ties to even
        o[3 * k + c] = static_cast<std::int16_t>(rounded);
      }
    }
  }
}

void VerticalRowScalar(const std::int16_t* h0, const std::int16_t* h1, std::int16_t w0, std::int16_t w1,
                       const std::int8_t* nz, std::uint8_t* dst, int n) {
  for (int k = 0; k < n; ++k) {
    const int v = (h0[k] * w0 + h1[k] * w1 + nz[k] * 64 + 32) >> 6;  // C++20: arithmetic shift
    dst[k] = static_cast<std::uint8_t>(std::clamp(v, 0, 255));
  }
}

}  // namespace stereodock::render::internal
#endif

HWY_BEFORE_NAMESPACE();
namespace stereodock::render::internal::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

#if HWY_TARGET != HWY_SCALAR && HWY_TARGET != HWY_EMU128
// The lookup indices and weights of a block's 3 output vectors of N float lanes (N / 4
// intervals): output lane i of vector v is o = v N + i, from interval o / 12, pixel
// o % 12 / 3 and channel o % 3, i.e. source float 3 (o / 12) + o % 3 of the block's two loads.
template <class DF>
struct WidenTables {
  explicit WidenTables(DF df) {
    const int n = static_cast<int>(hn::Lanes(df));
    for (int o = 0; o < 3 * n; ++o) {
      const int k = o % 12 / 3;
      index[o] = 3 * (o / 12) + o % 3;
      weight_a[o] = kWeightA[k];
      weight_b[o] = kWeightB[k];
    }
  }
  HWY_ALIGN std::int32_t index[3 * hn::MaxLanes(DF())];
  HWY_ALIGN float weight_a[3 * hn::MaxLanes(DF())];
  HWY_ALIGN float weight_b[3 * hn::MaxLanes(DF())];
};

// The N / 4 intervals at src into dst (3 N int16); reads N floats at src and at src + 3.
template <class DF>
HWY_INLINE void WidenBlock(DF df, const WidenTables<DF>& t, const float* HWY_RESTRICT src,
                           std::int16_t* HWY_RESTRICT dst) {
  const hn::Rebind<std::int16_t, DF> d16;
  const size_t n = hn::Lanes(df);
  const auto a = hn::LoadU(df, src);
  const auto b = hn::LoadU(df, src + 3);
  for (size_t v = 0; v < 3; ++v) {
    const auto idx = hn::SetTableIndices(df, t.index + v * n);
    const auto r = hn::Add(hn::Mul(hn::TableLookupLanes(a, idx), hn::Load(df, t.weight_a + v * n)),
                           hn::Mul(hn::TableLookupLanes(b, idx), hn::Load(df, t.weight_b + v * n)));
    hn::StoreU(hn::DemoteTo(d16, hn::NearestInt(r)), d16, dst + v * n);
  }
}
#endif

void WidenIntervalsX4Hwy(const float* src, int intervals, std::int16_t* dst) {
#if HWY_TARGET == HWY_SCALAR || HWY_TARGET == HWY_EMU128
  // Highway's fallback (CPUs without SSSE3) runs the reference (common/simd.h).
  WidenIntervalsX4Scalar(src, intervals, dst);
#else
  using DF = hn::ScalableTag<float>;
  const DF df;
  const int per_block = static_cast<int>(hn::Lanes(df)) / 4;
  static const WidenTables<DF> tables(df);
  int j = 0;
  // The block's loads read src[3 j, 3 j + 3 + N): inside src[0, 3 intervals + 3).
  for (; 3 * j + static_cast<int>(hn::Lanes(df)) <= 3 * intervals; j += per_block)
    WidenBlock(df, tables, src + 3 * j, dst + 12 * j);
  if constexpr (hn::MaxLanes(df) > 4) {
    using D4 = hn::FixedTag<float, 4>;
    const D4 d4;
    static const WidenTables<D4> tables4(d4);
    for (; 3 * j + 4 <= 3 * intervals; ++j) WidenBlock(d4, tables4, src + 3 * j, dst + 12 * j);
  }
  WidenIntervalsX4Scalar(src + 3 * j, intervals - j, dst + 12 * j);
#endif
}

void VerticalRowHwy(const std::int16_t* h0, const std::int16_t* h1, std::int16_t w0, std::int16_t w1,
                    const std::int8_t* nz, std::uint8_t* dst, int n) {
#if HWY_TARGET == HWY_SCALAR || HWY_TARGET == HWY_EMU128
  VerticalRowScalar(h0, h1, w0, w1, nz, dst, n);
#else
  const hn::ScalableTag<std::int16_t> d16;
  const hn::Rebind<std::int8_t, decltype(d16)> d8;
  const hn::Rebind<std::uint8_t, decltype(d16)> du8;
  const int lanes = static_cast<int>(hn::Lanes(d16));
  const auto vw0 = hn::Set(d16, w0), vw1 = hn::Set(d16, w1), round = hn::Set(d16, 32);
  int k = 0;
  for (; k + lanes <= n; k += lanes) {
    const auto noise = hn::ShiftLeft<6>(hn::PromoteTo(d16, hn::LoadU(d8, nz + k)));
    const auto sum = hn::Add(hn::Mul(hn::LoadU(d16, h0 + k), vw0), hn::Mul(hn::LoadU(d16, h1 + k), vw1));
    const auto v = hn::ShiftRight<6>(hn::Add(hn::Add(sum, noise), round));
    hn::StoreU(hn::DemoteTo(du8, v), du8, dst + k);
  }
  VerticalRowScalar(h0 + k, h1 + k, w0, w1, nz + k, dst + k, n - k);
#endif
}

}  // namespace stereodock::render::internal::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include "stereodock/common/simd.h"

namespace stereodock::render::internal {

HWY_EXPORT(WidenIntervalsX4Hwy);
HWY_EXPORT(VerticalRowHwy);

void WidenIntervalsX4(const float* src, int intervals, std::int16_t* dst) {
  if (simd::ActiveTarget() == simd::Target::kScalar) return WidenIntervalsX4Scalar(src, intervals, dst);
  HWY_DYNAMIC_DISPATCH(WidenIntervalsX4Hwy)(src, intervals, dst);
}

void VerticalRow(const std::int16_t* h0, const std::int16_t* h1, std::int16_t w0, std::int16_t w1,
                 const std::int8_t* nz, std::uint8_t* dst, int n) {
  if (simd::ActiveTarget() == simd::Target::kScalar) return VerticalRowScalar(h0, h1, w0, w1, nz, dst, n);
  HWY_DYNAMIC_DISPATCH(VerticalRowHwy)(h0, h1, w0, w1, nz, dst, n);
}

}  // namespace stereodock::render::internal
#endif  // HWY_ONCE
