// The decision prototype's xsimd kernel (docs/simd.md "Choosing the library"): one row of the
// frame guard's digest (eight FNV-1a lanes over 64-bit words, and the byte sum) written once
// as a template on the xsimd architecture, instantiated per architecture in a file compiled
// with that architecture's flags (simd_choice_xsimd_*.cc), as xsimd's dispatch model asks.
#pragma once

#include <cstddef>
#include <cstdint>

namespace stereodock::bench {

/// Digest steps of one row in 64-byte blocks; returns how many bytes it took, h (8 lanes)
/// and total updated as the scalar steps would.
using DigestRowFn = std::size_t (*)(const unsigned char* p, std::size_t row_bytes, std::uint64_t* h,
                                    std::uint64_t* total);

/// Per architecture; nullptr where this build or CPU lacks it.
DigestRowFn XsimdDigestRowSse2();
DigestRowFn XsimdDigestRowAvx2();
DigestRowFn XsimdDigestRowAvx512();

}  // namespace stereodock::bench

#if defined(STEREODOCK_XSIMD_KERNEL)
#include <xsimd/xsimd.hpp>

namespace stereodock::bench {

template <class Arch>
std::size_t XsimdDigestRow(const unsigned char* p, std::size_t row_bytes, std::uint64_t* h, std::uint64_t* total) {
  using B = xsimd::batch<std::uint64_t, Arch>;
  constexpr std::size_t kN = B::size;
  constexpr std::size_t kVecs = 8 / kN;
  B hv[kVecs];
  for (std::size_t k = 0; k < kVecs; ++k) hv[k] = B::load_unaligned(h + k * kN);
  const B prime(1099511628211ull);
  const B low_bytes(0x00ff00ff00ff00ffull), low16(0xffffull);
  // xsimd 8.1 has no sum of absolute differences: bytes are added pairwise into 16-bit fields
  // (at most 510 · kVecs a block, so flushed every 32 blocks) and folded into 64 bits.
  B sum16(0ull), sum(0ull);
  auto flush = [&] {
    sum += (sum16 & low16) + ((sum16 >> 16) & low16) + ((sum16 >> 32) & low16) + (sum16 >> 48);
    sum16 = B(0ull);
  };
  std::size_t i = 0;
  int blocks = 0;
  for (; i + 64 <= row_bytes; i += 64) {
    for (std::size_t k = 0; k < kVecs; ++k) {
      const B w = B::load_unaligned(reinterpret_cast<const std::uint64_t*>(p + i + 8 * kN * k));
      hv[k] = (hv[k] ^ w) * prime;
      sum16 += (w & low_bytes) + ((w >> 8) & low_bytes);
    }
    if (++blocks == 32) {
      flush();
      blocks = 0;
    }
  }
  flush();
  for (std::size_t k = 0; k < kVecs; ++k) hv[k].store_unaligned(h + k * kN);
  *total += xsimd::hadd(sum);
  return i;
}

}  // namespace stereodock::bench
#endif
