// The frame guard's digest kernel (estimation/frame_digest.h): the scalar reference and one
// Highway kernel, compiled for every target of common/simd_targets.h (hwy/foreach_target.h
// re-includes this file once per target). The eight FNV lanes are the u64 lanes of
// 64 / (8 · lanes) vectors (four on 128-bit targets, two with AVX2, one with AVX-512), the
// products as in MulFnvPrime; the byte sum rides along with
// SumsOf8 (psadbw, NEON's pairwise adds). Unsigned 64-bit products keep their low half on
// every target, so every target gives the reference's bits.
#include "stereodock/common/simd_targets.h"
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "stereodock/estimation/frame_digest.cc"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include "stereodock/estimation/frame_digest.h"

#ifndef STEREODOCK_ESTIMATION_FRAME_DIGEST_ONCE_
#define STEREODOCK_ESTIMATION_FRAME_DIGEST_ONCE_
#include <bit>
#include <cstring>

namespace stereodock::estimation::internal {
namespace {
constexpr std::uint64_t kFnvPrime = 1099511628211ull;
constexpr int kLanes = 8;

void InitLanes(std::uint64_t* h) {
  for (int k = 0; k < kLanes; ++k) h[k] = 1469598103934665603ull + 0x9e3779b97f4a7c15ull * k;
}

// A row's tail (after its 64-byte blocks) into lane 0, and its bytes into the total.
void DigestTail(const unsigned char* p, std::size_t n, std::uint64_t* h, std::uint64_t* total) {
  for (std::size_t i = 0; i < n; ++i) {
    h[0] = (h[0] ^ p[i]) * kFnvPrime;
    *total += p[i];
  }
}

// The sum of a word's eight bytes: pairs into four 16-bit fields (at most 510 each), then
// those folded.
std::uint64_t ByteSum(std::uint64_t w) {
  constexpr std::uint64_t kLow = 0x00ff00ff00ff00ffull;
  std::uint64_t s = (w & kLow) + ((w >> 8) & kLow);
  s += s >> 32;
  s += s >> 16;
  return s & 0xffff;
}

FrameDigest Fold(const std::uint64_t* h, std::uint64_t total) {
  FrameDigest d;
  d.hash = h[0];
  for (int k = 1; k < kLanes; ++k) d.hash = (d.hash ^ h[k]) * kFnvPrime;
  d.total = total;
  return d;
}
}  // namespace

FrameDigest DigestRowsScalar(const unsigned char* data, std::size_t stride_bytes, int rows, std::size_t row_bytes) {
  std::uint64_t h[kLanes];
  InitLanes(h);
  std::uint64_t total = 0;
  for (int y = 0; y < rows; ++y) {
    const unsigned char* p = data + static_cast<std::size_t>(y) * stride_bytes;
    std::size_t i = 0;
    for (; i + 8 * kLanes <= row_bytes; i += 8 * kLanes) {
      std::uint64_t w[kLanes];
      static_assert(std::endian::native == std::endian::little, "the digest reads little-endian words");
      std::memcpy(w, p + i, sizeof w);
      for (int k = 0; k < kLanes; ++k) h[k] = (h[k] ^ w[k]) * kFnvPrime;
      for (int k = 0; k < kLanes; ++k) total += ByteSum(w[k]);
    }
    DigestTail(p + i, row_bytes - i, h, &total);
  }
  return Fold(h, total);
}

}  // namespace stereodock::estimation::internal
#endif

HWY_BEFORE_NAMESPACE();
namespace stereodock::estimation::internal::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

#if HWY_TARGET != HWY_SCALAR && HWY_TARGET != HWY_EMU128
// x · kFnvPrime (mod 2^64) of each u64 lane. AVX-512 DQ multiplies 64-bit lanes in one
// instruction (vpmullq); elsewhere (SSSE3 to AVX2, NEON) two 32-bit multiplies suffice, since
// kFnvPrime = 2^40 + 0x1b3: x · P = (x << 40) + lo(x) · 0x1b3 + (hi(x) · 0x1b3 << 32).
template <class D>
hn::Vec<D> MulFnvPrime(D d, hn::Vec<D> x) {
  static_assert(kFnvPrime == (1ull << 40) + 0x1b3);
#if HWY_TARGET == HWY_AVX3 || HWY_TARGET == HWY_AVX3_DL
  return hn::Mul(x, hn::Set(d, kFnvPrime));
#else
  const hn::Repartition<std::uint32_t, D> d32;
  const auto c = hn::BitCast(d32, hn::Set(d, 0x1b3ull));  // 0x1b3 in the even u32 lanes
  const auto lo = hn::MulEven(hn::BitCast(d32, x), c);
  const auto hi = hn::MulEven(hn::BitCast(d32, hn::ShiftRight<32>(x)), c);
  return hn::Add(hn::Add(hn::ShiftLeft<40>(x), lo), hn::ShiftLeft<32>(hi));
#endif
}

// The lanes in 8 / (u64 lanes of a vector) vectors: the reference's h[0..7] in order.
FrameDigest DigestLanes(const unsigned char* data, std::size_t stride_bytes, int rows, std::size_t row_bytes) {
  const hn::CappedTag<std::uint64_t, kLanes> d64;
  const hn::Repartition<std::uint8_t, decltype(d64)> d8;
  constexpr std::size_t kN = hn::MaxLanes(d64);
  constexpr std::size_t kVecs = kLanes / kN;
  static_assert(kVecs * kN == kLanes);
  std::uint64_t h[kLanes];
  InitLanes(h);
  using V = hn::Vec<decltype(d64)>;
  V hv[kVecs];
  for (std::size_t k = 0; k < kVecs; ++k) hv[k] = hn::LoadU(d64, h + k * kN);
  std::uint64_t total = 0;
  for (int y = 0; y < rows; ++y) {
    const unsigned char* p = data + static_cast<std::size_t>(y) * stride_bytes;
    V sum = hn::Zero(d64);
    std::size_t i = 0;
    for (; i + 8 * kLanes <= row_bytes; i += 8 * kLanes) {
      for (std::size_t k = 0; k < kVecs; ++k) {
        const auto bytes = hn::LoadU(d8, p + i + 8 * kN * k);
        hv[k] = MulFnvPrime(d64, hn::Xor(hv[k], hn::BitCast(d64, bytes)));
        sum = hn::Add(sum, hn::SumsOf8(bytes));
      }
    }
    total += hn::GetLane(hn::SumOfLanes(d64, sum));
    if (i < row_bytes) {  // the tail goes into lane 0
      hn::StoreU(hv[0], d64, h);
      DigestTail(p + i, row_bytes - i, h, &total);
      hv[0] = hn::LoadU(d64, h);
    }
  }
  for (std::size_t k = 0; k < kVecs; ++k) hn::StoreU(hv[k], d64, h + k * kN);
  return Fold(h, total);
}

#endif

// The lanes in scalar registers, the byte sum in vectors: SSSE3 to AVX2 and NEON, where the
// eight scalar multiplies are faster than MulFnvPrime's vector steps (docs/simd.md).
FrameDigest DigestScalarLanes(const unsigned char* data, std::size_t stride_bytes, int rows, std::size_t row_bytes) {
  const hn::CappedTag<std::uint8_t, 16> d8;
  const hn::Repartition<std::uint64_t, decltype(d8)> d64;
  std::uint64_t h[kLanes];
  InitLanes(h);
  std::uint64_t total = 0;
  for (int y = 0; y < rows; ++y) {
    const unsigned char* p = data + static_cast<std::size_t>(y) * stride_bytes;
    auto sum = hn::Zero(d64);
    std::size_t i = 0;
    for (; i + 8 * kLanes <= row_bytes; i += 8 * kLanes) {
      std::uint64_t w[kLanes];
      std::memcpy(w, p + i, sizeof w);
      for (int k = 0; k < kLanes; ++k) {
        h[k] = (h[k] ^ w[k]) * kFnvPrime;
        // Keeps GCC's vectoriser from turning the eight products into emulated 64-bit vector
        // multiplies (five times slower with AVX2 on the benchmark machine).
        __asm__("" : "+r"(h[k]));
      }
      for (int k = 0; k < 4; ++k) sum = hn::Add(sum, hn::SumsOf8(hn::LoadU(d8, p + i + 16 * k)));
    }
    total += hn::GetLane(hn::SumOfLanes(d64, sum));
    DigestTail(p + i, row_bytes - i, h, &total);
  }
  return Fold(h, total);
}

FrameDigest DigestRowsHwy(const unsigned char* data, std::size_t stride_bytes, int rows, std::size_t row_bytes) {
#if HWY_TARGET == HWY_SCALAR || HWY_TARGET == HWY_EMU128
  // Highway's fallback (CPUs without SSSE3) runs the reference (common/simd.h).
  return DigestRowsScalar(data, stride_bytes, rows, row_bytes);
#else
#if HWY_TARGET == HWY_AVX3 || HWY_TARGET == HWY_AVX3_DL
  return DigestLanes(data, stride_bytes, rows, row_bytes);
#else
  return DigestScalarLanes(data, stride_bytes, rows, row_bytes);
#endif
#endif
}

}  // namespace stereodock::estimation::internal::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include "stereodock/common/simd.h"

namespace stereodock::estimation::internal {

HWY_EXPORT(DigestRowsHwy);

FrameDigest DigestRows(const unsigned char* data, std::size_t stride_bytes, int rows, std::size_t row_bytes) {
  if (simd::ActiveTarget() == simd::Target::kScalar) return DigestRowsScalar(data, stride_bytes, rows, row_bytes);
  return HWY_DYNAMIC_DISPATCH(DigestRowsHwy)(data, stride_bytes, rows, row_bytes);
}

}  // namespace stereodock::estimation::internal
#endif  // HWY_ONCE
