// The upsampling stage's row kernels (render/upsample_kernel.h): the scalar references and
// one Highway kernel each, compiled for every target of common/simd_targets.h
// (hwy/foreach_target.h re-includes this file once per target). Compiled with
// -ffp-contract=off (stereodock/CMakeLists.txt), so that the widening's two products and
// their sum round separately on every target, as in the reference.
//
// Widening: a vector of N float lanes holds the outputs 3 N / 12 = N / 4 intervals produce
// in 3 vectors; each output lane takes its two inputs from one load at sample j0 and one at
// sample j0 + 1 (TableLookupLanes with the same indices: pshufb, vpermps, NEON's tbl) and its
// weights from the output's pixel k. The sum is rounded to an integer with ties to even by
// adding 1.5 · 2^23 (its bits are then those of 1.5 · 2^23 plus the integer; |r| < 2^22),
// as in the reference; DemoteTo saturates to int16 (packssdw, sqxtn). Blocks of N / 4
// intervals while the loads stay inside src (with 4 lanes, pairs of blocks demoted
// together), then blocks of one interval in 4 lanes, then the reference.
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
#include <bit>

namespace stereodock::render::internal {

// The weights of pixel k of an interval on its two samples, × 4 (DN × 4): (7 - 2 k) / 2 and
// (1 + 2 k) / 2, exact in float.
constexpr float kWeightA[4] = {3.5f, 2.5f, 1.5f, 0.5f};
constexpr float kWeightB[4] = {0.5f, 1.5f, 2.5f, 3.5f};
constexpr float kRoundingBias = 12582912.0f;  // 1.5 · 2^23
constexpr std::int32_t kRoundingBits = 0x4B400000;  // its bits

void WidenIntervalsX4Scalar(const float* src, int intervals, std::int16_t* dst) {
  for (int j = 0; j < intervals; ++j) {
    const float* a = src + 3 * j;
    std::int16_t* o = dst + 12 * j;
    for (int k = 0; k < 4; ++k) {
      for (int c = 0; c < 3; ++c) {
        // Rounded to the nearest integer with ties to even by the sum's rounding: for
        // |r| < 2^22 the float r + 1.5 · 2^23 has the bits kRoundingBits + round(r).
        const float r = a[c] * kWeightA[k] + a[3 + c] * kWeightB[k];
        const int rounded = std::bit_cast<std::int32_t>(r + kRoundingBias) - kRoundingBits;
        o[3 * k + c] = static_cast<std::int16_t>(std::clamp(rounded, -32768, 32767));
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

template <class DF>
using IndicesOf = decltype(hn::SetTableIndices(DF(), static_cast<const std::int32_t*>(nullptr)));

// The block's output vector v (3 N outputs of N / 4 intervals, from the loads a at the
// block's first sample and b one sample on), rounded as the reference: the bits of
// r + 1.5 · 2^23 less those of 1.5 · 2^23 (|r| < 2^22; NearestInt would add a fix-up of
// out-of-range lanes).
template <class DF>
HWY_INLINE hn::Vec<hn::RebindToSigned<DF>> WidenVector(hn::Vec<DF> a, hn::Vec<DF> b, IndicesOf<DF> idx, hn::Vec<DF> wa,
                                                       hn::Vec<DF> wb) {
  const DF df;
  const hn::RebindToSigned<DF> di;
  const auto r = hn::Add(hn::Mul(hn::TableLookupLanes(a, idx), wa), hn::Mul(hn::TableLookupLanes(b, idx), wb));
  return hn::Sub(hn::BitCast(di, hn::Add(r, hn::Set(df, kRoundingBias))), hn::Set(di, kRoundingBits));
}

// The N / 4 intervals at src into dst (3 N int16); reads N floats at src and at src + 3.
template <class DF>
HWY_INLINE void WidenBlock(DF df, const IndicesOf<DF> (&idx)[3], const hn::Vec<DF> (&wa)[3],
                           const hn::Vec<DF> (&wb)[3], const float* HWY_RESTRICT src, std::int16_t* HWY_RESTRICT dst) {
  const hn::Rebind<std::int16_t, DF> d16;
  const size_t n = hn::Lanes(df);
  const auto a = hn::LoadU(df, src);
  const auto b = hn::LoadU(df, src + 3);
  for (size_t v = 0; v < 3; ++v) hn::StoreU(hn::DemoteTo(d16, WidenVector<DF>(a, b, idx[v], wa[v], wb[v])), d16, dst + v * n);
}

// Two 4-lane blocks (intervals j, j + 1 at src) into dst (24 int16), their 6 vectors
// demoted in pairs: ReorderDemote2To keeps the order of 128-bit vectors (packssdw, NEON's
// sqxtn + sqxtn2; the equivalence harness checks it on every target).
template <class D4>
HWY_INLINE void WidenPair(D4 d4, const IndicesOf<D4> (&idx)[3], const hn::Vec<D4> (&wa)[3], const hn::Vec<D4> (&wb)[3],
                          const float* HWY_RESTRICT src, std::int16_t* HWY_RESTRICT dst) {
  const hn::Repartition<std::int16_t, D4> d16;
  const auto a0 = hn::LoadU(d4, src), b0 = hn::LoadU(d4, src + 3), b1 = hn::LoadU(d4, src + 6);
  const auto r0 = WidenVector<D4>(a0, b0, idx[0], wa[0], wb[0]);
  const auto r1 = WidenVector<D4>(a0, b0, idx[1], wa[1], wb[1]);
  const auto r2 = WidenVector<D4>(a0, b0, idx[2], wa[2], wb[2]);
  const auto r3 = WidenVector<D4>(b0, b1, idx[0], wa[0], wb[0]);
  const auto r4 = WidenVector<D4>(b0, b1, idx[1], wa[1], wb[1]);
  const auto r5 = WidenVector<D4>(b0, b1, idx[2], wa[2], wb[2]);
  hn::StoreU(hn::ReorderDemote2To(d16, r0, r1), d16, dst);
  hn::StoreU(hn::ReorderDemote2To(d16, r2, r3), d16, dst + 8);
  hn::StoreU(hn::ReorderDemote2To(d16, r4, r5), d16, dst + 16);
}

// Blocks of N / 4 intervals from interval j while their loads stay inside src[0, 3
// intervals + 3) (they read src[3 j, 3 j + 3 + N)); returns the first interval not done.
template <class DF>
HWY_INLINE int WidenBlocks(DF df, const float* HWY_RESTRICT src, int j, int intervals, std::int16_t* HWY_RESTRICT dst) {
  static const WidenTables<DF> t(df);
  const size_t n = hn::Lanes(df);
  const IndicesOf<DF> idx[3] = {hn::SetTableIndices(df, t.index), hn::SetTableIndices(df, t.index + n),
                                  hn::SetTableIndices(df, t.index + 2 * n)};
  const hn::Vec<DF> wa[3] = {hn::Load(df, t.weight_a), hn::Load(df, t.weight_a + n), hn::Load(df, t.weight_a + 2 * n)};
  const hn::Vec<DF> wb[3] = {hn::Load(df, t.weight_b), hn::Load(df, t.weight_b + n), hn::Load(df, t.weight_b + 2 * n)};
  if constexpr (hn::MaxLanes(df) == 4)
    for (; 3 * (j + 1) + 4 <= 3 * intervals; j += 2) WidenPair(df, idx, wa, wb, src + 3 * j, dst + 12 * j);
  for (; 3 * j + static_cast<int>(n) <= 3 * intervals; j += static_cast<int>(n) / 4)
    WidenBlock(df, idx, wa, wb, src + 3 * j, dst + 12 * j);
  return j;
}
#endif

void WidenIntervalsX4Hwy(const float* src, int intervals, std::int16_t* dst) {
#if HWY_TARGET == HWY_SCALAR || HWY_TARGET == HWY_EMU128
  // Highway's fallback (CPUs without SSSE3) runs the reference (common/simd.h).
  WidenIntervalsX4Scalar(src, intervals, dst);
#else
  const hn::ScalableTag<float> df;
  int j = WidenBlocks(df, src, 0, intervals, dst);
  if constexpr (hn::MaxLanes(df) > 4) j = WidenBlocks(hn::FixedTag<float, 4>(), src, j, intervals, dst);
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
  auto one = [&](int k) {
    const auto noise = hn::ShiftLeft<6>(hn::PromoteTo(d16, hn::LoadU(d8, nz + k)));
    const auto sum = hn::Add(hn::Mul(hn::LoadU(d16, h0 + k), vw0), hn::Mul(hn::LoadU(d16, h1 + k), vw1));
    const auto v = hn::ShiftRight<6>(hn::Add(hn::Add(sum, noise), round));
    hn::StoreU(hn::DemoteTo(du8, v), du8, dst + k);
  };
  int k = 0;
  for (; k + 2 * lanes <= n; k += 2 * lanes) {
    one(k);
    one(k + lanes);
  }
  for (; k + lanes <= n; k += lanes) one(k);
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
