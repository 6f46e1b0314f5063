// The colour-code kernel (vision/hue_kernel.h): the scalar reference and one Highway kernel,
// compiled for every target of common/simd_targets.h (hwy/foreach_target.h re-includes this
// file once per target).
//
// The reference is OpenCV's integer formula (imgproc RGB2HSV_b, hsv_shift = 12, hue range 256)
//   V = max(b, g, r),  d = V - min(b, g, r),  S = (d * sdiv[V] + 2^11) >> 12,
//   h' = g - b        if V == r,
//        b - r + 2 d  else if V == g,
//        r - g + 4 d  otherwise,
//   H = ((h' * hdiv[d] + 2^11) >> 12) mod 256,
// then code = table[H] & gate. The kernel evaluates it in float, exactly (the proof that
// made the hand-written SSE2 kernel this replaced bit-exact, docs/benchmarks.md):
//  - the reciprocals are IEEE float divisions rounded to integers. The exact quotients lie at
//    least 1 / (2 v), resp. 1 / (12 d), from a half-integer, more than the division's
//    rounding error (< 0.07 / v, resp. < 0.021 / d; for hdiv, (2^20 / 6) / d has two
//    roundings, still < 0.016 / d), so the rounded values equal the tables;
//  - every later product and sum is an integer below 2^24, hence exact in float (d <= V
//    bounds d * sdiv[V] by 2^20 + 128; |h' * hdiv[d]| < 2^20), so that GCC's contraction of
//    h' hdiv + c into an FMA on the targets that have one (C++'s default -ffp-contract=fast)
//    changes nothing;
//  - small integers enter and leave float through the bit pattern 0x4B000000 | k (the float
//    2^23 + k), which avoids conversion instructions.
// The table lookup becomes comparisons with the table's runs of equal entries (arcs).
//
// Lanes: a vector holds N pixels as bytes (LoadInterleaved3 deinterleaves B, G, R). Every
// wider step keeps each pixel in place: the even and odd bytes of 16-bit lanes are the two
// halves of the 16-bit work (h', the saturation lines), the low and high 16 bits of 32-bit
// lanes the four quarters of the float work, and the results are shifted back into their
// bytes. No pack or unpack, whose lane orders differ between x86 and NEON, so the same code
// is right on every target. A row's last N - 1 pixels or fewer go through one vector on a
// zero-padded copy.
#include "stereodock/common/simd_targets.h"
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "stereodock/vision/hue_kernel.cc"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include "stereodock/vision/hue_kernel.h"

#ifndef STEREODOCK_VISION_HUE_KERNEL_ONCE_
#define STEREODOCK_VISION_HUE_KERNEL_ONCE_
#include <algorithm>
#include <cmath>
#include <cstring>

namespace stereodock::vision::internal {

const std::array<int, 256>& SaturationDivisors() {
  static const std::array<int, 256> t = [] {
    std::array<int, 256> s{};
    for (int i = 1; i < 256; ++i) s[i] = static_cast<int>(std::lround((255 << 12) / (1.0 * i)));
    return s;
  }();
  return t;
}

const std::array<int, 256>& HueDivisors() {
  static const std::array<int, 256> t = [] {
    std::array<int, 256> h{};
    for (int i = 1; i < 256; ++i) h[i] = static_cast<int>(std::lround((256 << 12) / (6.0 * i)));
    return h;
  }();
  return t;
}

void BuildHueArcs(HueKernelParams* p) {
  const std::array<std::uint8_t, 256>& t = p->table;
  p->num_arcs = 0;
  p->use_arcs = true;
  // Runs of equal non-zero table entries, circular over the 256 bins.
  int start = 0;  // a bin where a run begins: its predecessor differs (or the table is flat)
  while (start < 256 && t[start] == t[(start + 255) % 256]) ++start;
  if (start == 256) {  // one value everywhere
    if (t[0] != 0) p->arcs[p->num_arcs++] = {0, 255, t[0]};
    return;
  }
  for (int k = 0; k < 256;) {
    const int lo = (start + k) % 256;
    int len = 1;
    while (k + len < 256 && t[(start + k + len) % 256] == t[lo]) ++len;
    if (t[lo] != 0) {
      if (p->num_arcs == kMaxHueArcs) {
        p->use_arcs = false;  // a table this fragmented takes the reference
        p->num_arcs = 0;
        return;
      }
      p->arcs[p->num_arcs++] = {static_cast<std::uint8_t>(lo), static_cast<std::uint8_t>(len - 1), t[lo]};
    }
    k += len;
  }
}

namespace {
inline int Balance(int x, int gain_q7) { return std::min(255, (x * gain_q7 + 64) >> 7); }

void CodeRowScalar(const HueKernelParams& p, const std::uint8_t* bgr, std::uint8_t* out, int n) {
  const std::array<int, 256>& sdiv = SaturationDivisors();
  const std::array<int, 256>& hdiv = HueDivisors();
  for (int x = 0; x < n; ++x) {
    int b = bgr[3 * x], g = bgr[3 * x + 1], r = bgr[3 * x + 2];
    if (p.balance) {
      b = Balance(b, p.gain_q7[0]);
      g = Balance(g, p.gain_q7[1]);
      r = Balance(r, p.gain_q7[2]);
    }
    const int v = std::max({b, g, r});
    const int d = v - std::min({b, g, r});
    std::uint8_t pass = 0xff;  // sphere bits whose gate the pixel passes
    switch (p.saturation) {
      case SaturationTest::kNone:
        break;
      case SaturationTest::kLine: {
        const bool ok = d >= ((p.line_a * v + 256 * p.line_b) >> 15);  // C++20: arithmetic shift
        const bool ok_grey = d >= ((p.grey_line_a * v + 256 * p.line_b) >> 15);
        pass = static_cast<std::uint8_t>((ok ? ~p.grey_bits : 0) | (ok_grey ? p.grey_bits : 0));
        break;
      }
      case SaturationTest::kOpenCv:
        if (((d * sdiv[v] + (1 << 11)) >> 12) < p.s_min) pass = 0;
        break;
    }
    if (!pass || v < p.v_min) {
      out[x] = 0;
      continue;
    }
    const int h_raw = v == r ? g - b : v == g ? b - r + 2 * d : r - g + 4 * d;
    const int h = ((h_raw * hdiv[d] + (1 << 11)) >> 12) & 255;  // & 255: +256 if negative
    out[x] = p.table[h] & pass;
  }
}
}  // namespace

void CodeRowsScalar(const HueKernelParams& p, const std::uint8_t* bgr, std::size_t bgr_step, std::uint8_t* codes,
                    std::size_t codes_step, int rows, int width) {
  for (int y = 0; y < rows; ++y) CodeRowScalar(p, bgr + y * bgr_step, codes + y * codes_step, width);
}

}  // namespace stereodock::vision::internal
#endif

HWY_BEFORE_NAMESPACE();
namespace stereodock::vision::internal::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

#if HWY_TARGET != HWY_SCALAR && HWY_TARGET != HWY_EMU128
using D8 = hn::ScalableTag<std::uint8_t>;
using D16 = hn::Repartition<std::uint16_t, D8>;
using DI16 = hn::Repartition<std::int16_t, D8>;
using D32 = hn::Repartition<std::uint32_t, D8>;
using DI32 = hn::Repartition<std::int32_t, D8>;
using DF = hn::Repartition<float, D8>;
using V8 = hn::Vec<D8>;
using V16 = hn::Vec<D16>;
using V32 = hn::Vec<D32>;
using VF = hn::Vec<DF>;

// The parameters as vectors, set once per call. (The constructor is written out: an
// implicit one is compiled without the target's attributes on aarch64, where GCC then
// refuses to inline the vectors' constructors.)
struct Constants {
  explicit Constants(const HueKernelParams& p);

  V16 gain_b, gain_g, gain_r;  // white balance: 128 gain in 16-bit lanes
  V8 v_min, grey_bits;
  // kLine: the slopes a, and 256 b = 2^15 B1 + B0 (BelowLine).
  hn::Vec<DI16> line_a, grey_a, line_b1;
  V16 line_b0;
  VF s_threshold;  // kOpenCv: 2^12 s_min - 2^11
  V8 arc_lo[kMaxHueArcs], arc_len[kMaxHueArcs], arc_bits[kMaxHueArcs];
  int num_arcs;
};

Constants::Constants(const HueKernelParams& p) {
  Constants* k = this;
  const D8 d8;
  const D16 d16;
  k->gain_b = hn::Set(d16, static_cast<std::uint16_t>(128 * p.gain_q7[0]));
  k->gain_g = hn::Set(d16, static_cast<std::uint16_t>(128 * p.gain_q7[1]));
  k->gain_r = hn::Set(d16, static_cast<std::uint16_t>(128 * p.gain_q7[2]));
  k->v_min = hn::Set(d8, p.v_min);
  k->grey_bits = hn::Set(d8, p.grey_bits);
  const DI16 di16;
  k->line_a = hn::Set(di16, p.line_a);
  k->grey_a = hn::Set(di16, p.grey_line_a);
  k->line_b1 = hn::Set(di16, static_cast<std::int16_t>(p.line_b >> 7));  // C++20: arithmetic shift
  k->line_b0 = hn::Set(d16, static_cast<std::uint16_t>(256 * (p.line_b & 127)));
  k->s_threshold = hn::Set(DF(), 4096.0f * p.s_min - 2048.0f);
  k->num_arcs = p.num_arcs;
  for (int i = 0; i < p.num_arcs; ++i) {
    k->arc_lo[i] = hn::Set(d8, p.arcs[i].lo);
    k->arc_len[i] = hn::Set(d8, p.arcs[i].len_minus_1);
    k->arc_bits[i] = hn::Set(d8, p.arcs[i].bits);
  }
}

// The even (kOdd = 0) or odd bytes of x in 16-bit lanes.
template <int kOdd>
HWY_INLINE V16 Half(V8 x) {
  const D16 d16;
  if constexpr (kOdd) return hn::ShiftRight<8>(hn::BitCast(d16, x));
  return hn::And(hn::BitCast(d16, x), hn::Set(d16, 0xFF));
}

// The low (kHigh = 0) or high 16 bits of x's 32-bit lanes.
template <int kHigh>
HWY_INLINE V32 Quarter(V16 x) {
  const D32 d32;
  if constexpr (kHigh) return hn::ShiftRight<16>(hn::BitCast(d32, x));
  return hn::And(hn::BitCast(d32, x), hn::Set(d32, 0xFFFF));
}

// min(255, (x · gain + 64) >> 7) of every byte, gain_x128 = 128 gain: the rounded
// fixed-point product (2 x · 128 gain + 2^14) >> 15 (pmulhrsw, NEON's vqrdmulh) is exactly
// floor((x gain + 64) / 128), and both factors fit in 15 bits.
HWY_INLINE V8 Balance(V8 x, V16 gain_x128) {
  const D8 d8;
  const D16 d16;
  const DI16 di16;
  const auto x16 = hn::BitCast(d16, x);
  const auto two_x_mask = hn::Set(d16, 0x01FE);
  const auto g = hn::BitCast(di16, gain_x128);
  const auto max = hn::Set(di16, 255);
  const auto even = hn::Min(hn::MulFixedPoint15(hn::BitCast(di16, hn::And(hn::ShiftLeft<1>(x16), two_x_mask)), g), max);
  const auto odd = hn::Min(hn::MulFixedPoint15(hn::BitCast(di16, hn::And(hn::ShiftRight<7>(x16), two_x_mask)), g), max);
  return hn::BitCast(d8, hn::Or(even, hn::ShiftLeft<8>(odd)));
}

// The float 2^23 + k of 32-bit lanes k < 2^16, minus 2^23 + offset.
HWY_INLINE VF FromBits(V32 k, float offset) {
  const DF df;
  return hn::Sub(hn::BitCast(df, hn::Or(k, hn::Set(D32(), 0x4B000000u))), hn::Set(df, 8388608.0f + offset));
}

// Round to the nearest integer (ties to even, as cvRound), for 0 <= x < 2^22.
HWY_INLINE VF RoundToInteger(VF x) {
  const auto m = hn::Set(DF(), 8388608.0f);
  return hn::Sub(hn::Add(x, m), m);
}

// A quarter's h' + 1024 and max(d, 1) to the float h' hdiv + 2^11 + 2^20 (non-negative: mod
// 256 is & 255) + 2^23 (the integer in the mantissa bits), as bits: H is bits 12..19.
HWY_INLINE V32 HueBits(V32 h_plus_1024, V32 d1) {
  const DF df;
  const VF hdiv = RoundToInteger(hn::Div(hn::Set(df, 1048576.0f / 6.0f), FromBits(d1, 0.0f)));
  const VF q = hn::Add(hn::Mul(FromBits(h_plus_1024, 1024.0f), hdiv), hn::Set(df, 2048.0f + 1048576.0f + 8388608.0f));
  return hn::BitCast(D32(), q);
}

// A quarter's S >= s_min: d sdiv[V] + 2^11 >= 2^12 s_min (all-ones lanes where it holds).
HWY_INLINE V32 SaturationOk(V32 d, V32 v1, VF threshold) {
  const DF df;
  const VF sdiv = RoundToInteger(hn::Div(hn::Set(df, 1044480.0f), FromBits(v1, 0.0f)));
  return hn::BitCast(D32(), hn::VecFromMask(df, hn::Ge(hn::Mul(FromBits(d, 0.0f), sdiv), threshold)));
}

// d < floor((a V + 256 b) / 2^15) (the pixel fails the line) in 16-bit lanes: with
// Q = floor(a V / 2^15) = MulHigh(a, 2 V), R = a V mod 2^15 and 256 b = 2^15 B1 + B0
// (0 <= B0 < 2^15), the line is Q + B1 + [R + B0 >= 2^15] (R + B0 < 2^16). d - B1 is
// shared by both lines.
HWY_INLINE hn::Mask<DI16> BelowLine(hn::Vec<DI16> two_v, hn::Vec<DI16> v, hn::Vec<DI16> a, V16 b0,
                                    hn::Vec<DI16> d_minus_b1) {
  const D16 d16;
  const DI16 di16;
  const auto q = hn::MulHigh(a, two_v);
  const V16 r = hn::And(hn::BitCast(d16, hn::Mul(a, v)), hn::Set(d16, 0x7FFF));
  const V16 carry = hn::ShiftRight<15>(hn::Add(r, b0));
  return hn::Gt(hn::Add(q, hn::BitCast(di16, carry)), d_minus_b1);
}

// One half's results, in 16-bit lanes: the hue in the low byte, the gates' masks. (A
// written-out constructor, as Constants'.)
struct HalfResult {
  HWY_INLINE HalfResult() {}
  V16 hue, s_ok, fail, fail_grey;
};

template <int kOdd, SaturationTest kS, bool kGrey>
HWY_INLINE HalfResult HalfCodes(V8 b, V8 g, V8 r, V8 v, V8 d, V8 d1, V8 v1, const Constants& k) {
  const D16 d16;
  const D32 d32;
  const DI16 di16;
  const V16 b16 = Half<kOdd>(b), g16 = Half<kOdd>(g), r16 = Half<kOdd>(r), v16 = Half<kOdd>(v), d16v = Half<kOdd>(d);
  // h' + 1024 (in 16-bit wrap-around arithmetic; the result is positive).
  const V16 h_r = hn::Sub(g16, b16);
  const V16 h_g = hn::Add(hn::Sub(b16, r16), hn::ShiftLeft<1>(d16v));
  const V16 h_b = hn::Add(hn::Sub(r16, g16), hn::ShiftLeft<2>(d16v));
  const V16 h = hn::Add(hn::IfThenElse(hn::Eq(v16, r16), h_r, hn::IfThenElse(hn::Eq(v16, g16), h_g, h_b)),
                        hn::Set(d16, 1024));
  const V16 d1_16 = Half<kOdd>(d1);
  HalfResult out;
  const V32 q0 = HueBits(Quarter<0>(h), Quarter<0>(d1_16));
  const V32 q1 = HueBits(Quarter<1>(h), Quarter<1>(d1_16));
  out.hue = hn::BitCast(d16, hn::Or(hn::And(hn::ShiftRight<12>(q0), hn::Set(d32, 0xFF)),
                                    hn::And(hn::ShiftLeft<4>(q1), hn::Set(d32, 0xFF0000))));
  if constexpr (kS == SaturationTest::kOpenCv) {
    const V16 v1_16 = Half<kOdd>(v1);
    const V32 m0 = SaturationOk(Quarter<0>(d16v), Quarter<0>(v1_16), k.s_threshold);
    const V32 m1 = SaturationOk(Quarter<1>(d16v), Quarter<1>(v1_16), k.s_threshold);
    out.s_ok = hn::BitCast(d16, hn::Or(hn::And(m0, hn::Set(d32, 0xFF)), hn::And(m1, hn::Set(d32, 0xFF0000))));
  }
  if constexpr (kS == SaturationTest::kLine) {
    const auto vi = hn::BitCast(di16, v16);
    const auto two_v = hn::ShiftLeft<1>(vi);
    const auto d_minus_b1 = hn::Sub(hn::BitCast(di16, d16v), k.line_b1);
    out.fail = hn::BitCast(d16, hn::VecFromMask(di16, BelowLine(two_v, vi, k.line_a, k.line_b0, d_minus_b1)));
    if constexpr (kGrey)
      out.fail_grey = hn::BitCast(d16, hn::VecFromMask(di16, BelowLine(two_v, vi, k.grey_a, k.line_b0, d_minus_b1)));
  }
  return out;
}

// Byte masks from the two halves' 16-bit masks (all-ones or zero lanes).
HWY_INLINE V8 JoinMasks(V16 even, V16 odd) {
  const D16 d16;
  return hn::BitCast(D8(), hn::Or(hn::And(even, hn::Set(d16, 0x00FF)), hn::And(odd, hn::Set(d16, 0xFF00))));
}

// Codes of one vector of pixels (3 N bytes at src) into dst.
template <SaturationTest kS, bool kBalance, bool kGrey>
HWY_INLINE void CodeVector(const std::uint8_t* HWY_RESTRICT src, std::uint8_t* HWY_RESTRICT dst, const Constants& k) {
  const D8 d8;
  V8 b, g, r;
  hn::LoadInterleaved3(d8, src, b, g, r);
  if constexpr (kBalance) {
    b = Balance(b, k.gain_b);
    g = Balance(g, k.gain_g);
    r = Balance(r, k.gain_r);
  }
  const V8 one = hn::Set(d8, 1);
  const V8 v = hn::Max(hn::Max(b, g), r);
  const V8 d = hn::Sub(v, hn::Min(hn::Min(b, g), r));
  // Divisors clamped to 1 (d = 0 gives h' = 0; V = 0 gives d = 0, so S = 0).
  const V8 d1 = hn::Max(d, one);
  const V8 v1 = kS == SaturationTest::kOpenCv ? hn::Max(v, one) : one;
  V8 gate = hn::VecFromMask(d8, hn::Eq(hn::Max(v, k.v_min), v));  // V >= v_min
  const HalfResult e = HalfCodes<0, kS, kGrey>(b, g, r, v, d, d1, v1, k);
  const HalfResult o = HalfCodes<1, kS, kGrey>(b, g, r, v, d, d1, v1, k);
  const V8 hue = hn::BitCast(d8, hn::Or(e.hue, hn::ShiftLeft<8>(o.hue)));
  if constexpr (kS == SaturationTest::kOpenCv) gate = hn::And(gate, hn::BitCast(d8, hn::Or(e.s_ok, hn::ShiftLeft<8>(o.s_ok))));
  if constexpr (kS == SaturationTest::kLine) {
    const V8 pass = hn::AndNot(JoinMasks(e.fail, o.fail), gate);
    if constexpr (kGrey) {
      // The spheres of grey_bits pass the grey line, the others the main line.
      const V8 pass_grey = hn::AndNot(JoinMasks(e.fail_grey, o.fail_grey), gate);
      gate = hn::Or(hn::AndNot(k.grey_bits, pass), hn::And(k.grey_bits, pass_grey));
    } else {
      gate = pass;
    }
  }
  // The table lookup as arc tests: (H - lo) mod 256 <= len - 1, unsigned.
  V8 code = hn::Zero(d8);
  for (int a = 0; a < k.num_arcs; ++a) {
    const V8 rel = hn::Sub(hue, k.arc_lo[a]);
#if HWY_TARGET == HWY_AVX3 || HWY_TARGET == HWY_AVX3_DL
    // An unsigned compare is one instruction here (two elsewhere, where min + equal is).
    code = hn::Or(code, hn::IfThenZeroElse(hn::Gt(rel, k.arc_len[a]), k.arc_bits[a]));
#else
    code = hn::Or(code, hn::IfThenElseZero(hn::Eq(hn::Min(rel, k.arc_len[a]), rel), k.arc_bits[a]));
#endif
  }
  hn::StoreU(hn::And(code, gate), d8, dst);
}

template <SaturationTest kS, bool kBalance, bool kGrey>
void CodeRowsT(const Constants& k, const std::uint8_t* bgr, std::size_t bgr_step, std::uint8_t* codes,
               std::size_t codes_step, int rows, int width) {
  const D8 d8;
  const int n = static_cast<int>(hn::Lanes(d8));
  // A row's last pixels (fewer than n) through one vector on a zero-padded copy.
  HWY_ALIGN std::uint8_t tail_src[3 * hn::MaxLanes(d8)] = {};
  HWY_ALIGN std::uint8_t tail_dst[hn::MaxLanes(d8)];
  for (int y = 0; y < rows; ++y) {
    const std::uint8_t* src = bgr + y * bgr_step;
    std::uint8_t* dst = codes + y * codes_step;
    int x = 0;
    for (; x + n <= width; x += n) CodeVector<kS, kBalance, kGrey>(src + 3 * x, dst + x, k);
    if (x < width) {
      std::memcpy(tail_src, src + 3 * x, 3 * static_cast<std::size_t>(width - x));
      CodeVector<kS, kBalance, kGrey>(tail_src, tail_dst, k);
      std::memcpy(dst + x, tail_dst, static_cast<std::size_t>(width - x));
    }
  }
}
#endif

void CodeRowsHwy(const HueKernelParams* p, const std::uint8_t* bgr, std::size_t bgr_step, std::uint8_t* codes,
                 std::size_t codes_step, int rows, int width) {
#if HWY_TARGET == HWY_SCALAR || HWY_TARGET == HWY_EMU128
  // Highway's fallback (CPUs without SSSE3) runs the reference (common/simd.h).
  CodeRowsScalar(*p, bgr, bgr_step, codes, codes_step, rows, width);
#else
  if (!p->use_arcs) return CodeRowsScalar(*p, bgr, bgr_step, codes, codes_step, rows, width);
  const Constants k(*p);
  const bool grey = p->grey_bits != 0;
  switch (p->saturation) {
    case SaturationTest::kNone:
      return p->balance ? CodeRowsT<SaturationTest::kNone, true, false>(k, bgr, bgr_step, codes, codes_step, rows, width)
                        : CodeRowsT<SaturationTest::kNone, false, false>(k, bgr, bgr_step, codes, codes_step, rows, width);
    case SaturationTest::kOpenCv:
      return p->balance
                 ? CodeRowsT<SaturationTest::kOpenCv, true, false>(k, bgr, bgr_step, codes, codes_step, rows, width)
                 : CodeRowsT<SaturationTest::kOpenCv, false, false>(k, bgr, bgr_step, codes, codes_step, rows, width);
    case SaturationTest::kLine:
      if (grey)
        return p->balance
                   ? CodeRowsT<SaturationTest::kLine, true, true>(k, bgr, bgr_step, codes, codes_step, rows, width)
                   : CodeRowsT<SaturationTest::kLine, false, true>(k, bgr, bgr_step, codes, codes_step, rows, width);
      return p->balance
                 ? CodeRowsT<SaturationTest::kLine, true, false>(k, bgr, bgr_step, codes, codes_step, rows, width)
                 : CodeRowsT<SaturationTest::kLine, false, false>(k, bgr, bgr_step, codes, codes_step, rows, width);
  }
#endif
}

}  // namespace stereodock::vision::internal::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include "stereodock/common/simd.h"

namespace stereodock::vision::internal {

HWY_EXPORT(CodeRowsHwy);

void CodeRows(const HueKernelParams& p, const std::uint8_t* bgr, std::size_t bgr_step, std::uint8_t* codes,
              std::size_t codes_step, int rows, int width) {
  if (simd::ActiveTarget() == simd::Target::kScalar) return CodeRowsScalar(p, bgr, bgr_step, codes, codes_step, rows, width);
  HWY_DYNAMIC_DISPATCH(CodeRowsHwy)(&p, bgr, bgr_step, codes, codes_step, rows, width);
}

}  // namespace stereodock::vision::internal
#endif  // HWY_ONCE
