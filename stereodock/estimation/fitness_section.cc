// The fitness's section sum (estimation/fitness_section.h): the scalar reference and one
// Highway kernel compiled for every target of common/simd_targets.h. Pass 1 turns a chunk of
// points into byte offsets (and on-raster masks) with vector float steps, the same IEEE
// operations as the reference in the same order (separate multiplies and adds: this file is
// compiled with -ffp-contract=off, stereodock/CMakeLists.txt); pass 2 gathers the bytes with scalar
// loads. The sum is an integer, the same on every target.
#include "stereodock/common/simd_targets.h"
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "stereodock/estimation/fitness_section.cc"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include "stereodock/estimation/fitness_section.h"

#ifndef STEREODOCK_ESTIMATION_FITNESS_SECTION_ONCE_
#define STEREODOCK_ESTIMATION_FITNESS_SECTION_ONCE_
#include <algorithm>

namespace stereodock::estimation::internal {
namespace {
// Points per batch of byte offsets; bounds the scratch arrays on the stack.
constexpr int kChunk = 64;
static_assert(kChunk % kSectionPadding == 0);

// Pass 2: sum of code bytes & mask (& keep with clipping) at `count` offsets. Summing
// byte & bit (and shifting once at the end) saves a shift per point over testing the bit;
// four independent sums keep the loads in flight.
template <bool kClip>
HWY_INLINE std::uint32_t Gather(const std::uint8_t* data, const std::int32_t* offset, const std::int32_t* keep, int count,
                     std::uint32_t mask) {
  std::uint32_t s0 = 0, s1 = 0, s2 = 0, s3 = 0;
  const int full = count & ~3;
  int j = 0;
  for (; j < full; j += 4) {
    if constexpr (kClip) {
      s0 += data[offset[j]] & mask & keep[j];
      s1 += data[offset[j + 1]] & mask & keep[j + 1];
      s2 += data[offset[j + 2]] & mask & keep[j + 2];
      s3 += data[offset[j + 3]] & mask & keep[j + 3];
    } else {
      s0 += data[offset[j]] & mask;
      s1 += data[offset[j + 1]] & mask;
      s2 += data[offset[j + 2]] & mask;
      s3 += data[offset[j + 3]] & mask;
    }
  }
  for (; j < count; ++j) s0 += data[offset[j]] & mask & (kClip ? keep[j] : 0xFF);
  return (s0 + s1) + (s2 + s3);
}

template <bool kClip>
std::uint32_t SumSectionScalarT(const SectionMap& m, const float* pu, const float* pv, int n, const CodeRaster& code,
                                std::uint32_t mask) {
  const int x_lo = -m.x0, x_hi = code.width - m.x0, y_lo = -m.y0, y_hi = code.height - m.y0;
  const int base = m.y0 * code.step + m.x0;
  std::int32_t offset[kChunk], keep[kChunk];
  std::uint32_t sum = 0;
  for (int first = 0; first < n; first += kChunk) {
    const int count = std::min(kChunk, n - first);
    const float* u = pu + first;
    const float* v = pv + first;
    for (int j = 0; j < count; ++j) {
      const int ix = static_cast<int>(m.ox + (m.m00 * u[j] + m.m01 * v[j]));
      const int iy = static_cast<int>(m.oy + (m.m10 * u[j] + m.m11 * v[j]));
      const bool on = ix >= x_lo && ix < x_hi && iy >= y_lo && iy < y_hi;
      offset[j] = (!kClip || on) ? base + iy * code.step + ix : 0;
      keep[j] = on ? 0xFF : 0;
    }
    sum += Gather<kClip>(code.data, offset, keep, count, mask);
  }
  return sum;
}
}  // namespace

void SumSectionsScalar(const SectionJob* jobs, int num_jobs, const SectionPoints* sections, int num_sections,
                       std::uint32_t* sums) {
  for (int j = 0; j < num_jobs; ++j) {
    const SectionJob& job = jobs[j];
    for (int k = 0; k < num_sections; ++k) {
      const SectionPoints& p = sections[k];
      sums[j * num_sections + k] = job.clip ? SumSectionScalarT<true>(job.map, p.u, p.v, p.n, job.code, job.mask)
                                            : SumSectionScalarT<false>(job.map, p.u, p.v, p.n, job.code, job.mask);
    }
  }
}

}  // namespace stereodock::estimation::internal
#endif

HWY_BEFORE_NAMESPACE();
namespace stereodock::estimation::internal::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

#if HWY_TARGET != HWY_SCALAR && HWY_TARGET != HWY_EMU128
// trunc(x) for 0 <= x < 2^23. On x86 the bare cvttps2dq: Highway 1.0.3's ConvertTo also
// fixes up overflows (none can occur here) at four instructions a vector, which made pass 1
// slower than the hand-written SSE2 code (docs/simd.md; later Highway versions have
// ConvertInRangeTo for this). NEON's conversion saturates by itself.
#if HWY_TARGET == HWY_SSSE3 || HWY_TARGET == HWY_SSE4
template <class DI, class VF>
HWY_INLINE hn::Vec<DI> TruncToInt(DI /*di*/, VF x) {
  return hn::Vec<DI>{_mm_cvttps_epi32(x.raw)};
}
#elif HWY_TARGET == HWY_AVX2
template <class DI, class VF>
HWY_INLINE hn::Vec<DI> TruncToInt(DI /*di*/, VF x) {
  return hn::Vec<DI>{_mm256_cvttps_epi32(x.raw)};
}
#elif HWY_TARGET == HWY_AVX3 || HWY_TARGET == HWY_AVX3_DL
template <class DI, class VF>
HWY_INLINE hn::Vec<DI> TruncToInt(DI /*di*/, VF x) {
  return hn::Vec<DI>{_mm512_cvttps_epi32(x.raw)};
}
#else
template <class DI, class VF>
HWY_INLINE hn::Vec<DI> TruncToInt(DI di, VF x) {
  return hn::ConvertTo(di, x);
}
#endif

template <bool kClip>
HWY_INLINE std::uint32_t SumSectionT(const SectionMap& m, const float* pu, const float* pv, int n, const CodeRaster& code,
                          std::uint32_t mask) {
  const hn::CappedTag<float, kSectionPadding> df;
  const hn::RebindToSigned<decltype(df)> di;
  constexpr int kN = static_cast<int>(hn::MaxLanes(df));
  static_assert(kSectionPadding % kN == 0);
  const int x_lo = -m.x0, x_hi = code.width - m.x0, y_lo = -m.y0, y_hi = code.height - m.y0;
  const auto ox = hn::Set(df, m.ox), oy = hn::Set(df, m.oy);
  const auto m00 = hn::Set(df, m.m00), m01 = hn::Set(df, m.m01);
  const auto m10 = hn::Set(df, m.m10), m11 = hn::Set(df, m.m11);
  const hn::Repartition<std::int16_t, decltype(di)> di16;
  const auto weights = hn::BitCast(di16, hn::Set(di, 1 | (code.step << 16)));
  const auto base = hn::Set(di, m.y0 * code.step + m.x0);
  const auto xlo = hn::Set(di, x_lo - 1), xhi = hn::Set(di, x_hi);
  const auto ylo = hn::Set(di, y_lo - 1), yhi = hn::Set(di, y_hi);
  const auto byte = hn::Set(di, 0xFF);
  HWY_ALIGN std::int32_t offset[kChunk];
  HWY_ALIGN std::int32_t keep[kChunk];
  std::uint32_t sum = 0;
  for (int first = 0; first < n; first += kChunk) {
    const int count = std::min(kChunk, n - first);
    const float* u = pu + first;
    const float* v = pv + first;
    for (int j = 0; j < count; j += kN) {  // (u, v are padded to a multiple of kN points)
      const auto uj = hn::LoadU(df, u + j), vj = hn::LoadU(df, v + j);
      const auto x = hn::Add(ox, hn::Add(hn::Mul(m00, uj), hn::Mul(m01, vj)));
      const auto y = hn::Add(oy, hn::Add(hn::Mul(m10, uj), hn::Mul(m11, vj)));
      const auto ix = TruncToInt(di, x), iy = TruncToInt(di, y);
      // ix + iy · step with one 16-bit multiply-add (pmaddwd on x86) on the pairs (ix, iy)
      // and (1, step): 0 <= ix, iy, step < 2^15.
      auto odd = hn::Zero(di);
      const auto even = hn::ReorderWidenMulAccumulate(di, hn::BitCast(di16, hn::Or(ix, hn::ShiftLeft<16>(iy))),
                                                      weights, hn::Zero(di), odd);
      auto off = hn::Add(base, hn::RearrangeToOddPlusEven(even, odd));
      if constexpr (kClip) {
        const auto on = hn::And(hn::And(hn::Gt(ix, xlo), hn::Gt(xhi, ix)), hn::And(hn::Gt(iy, ylo), hn::Gt(yhi, iy)));
        off = hn::IfThenElseZero(on, off);  // off-raster points read byte 0, then get masked
        hn::Store(hn::IfThenElseZero(on, byte), di, keep + j);
      }
      hn::Store(off, di, offset + j);
    }
    sum += Gather<kClip>(code.data, offset, keep, count, mask);
  }
  return sum;
}
#endif

void SumSectionsHwy(const SectionJob* jobs, int num_jobs, const SectionPoints* sections, int num_sections,
                    std::uint32_t* sums) {
#if HWY_TARGET == HWY_SCALAR || HWY_TARGET == HWY_EMU128
  // Highway's fallback (CPUs without SSSE3) runs the reference (common/simd.h).
  SumSectionsScalar(jobs, num_jobs, sections, num_sections, sums);
#else
  for (int j = 0; j < num_jobs; ++j) {
    const SectionJob& job = jobs[j];
    for (int k = 0; k < num_sections; ++k) {
      const SectionPoints& p = sections[k];
      sums[j * num_sections + k] = job.clip ? SumSectionT<true>(job.map, p.u, p.v, p.n, job.code, job.mask)
                                            : SumSectionT<false>(job.map, p.u, p.v, p.n, job.code, job.mask);
    }
  }
#endif
}

}  // namespace stereodock::estimation::internal::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include "stereodock/common/simd.h"

namespace stereodock::estimation::internal {

HWY_EXPORT(SumSectionsHwy);

void SumSections(const SectionJob* jobs, int num_jobs, const SectionPoints* sections, int num_sections,
                 std::uint32_t* sums) {
  if (simd::ActiveTarget() == simd::Target::kScalar) return SumSectionsScalar(jobs, num_jobs, sections, num_sections, sums);
  HWY_DYNAMIC_DISPATCH(SumSectionsHwy)(jobs, num_jobs, sections, num_sections, sums);
}

}  // namespace stereodock::estimation::internal
#endif  // HWY_ONCE
