// Colour-code masks with a hue lookup table and saturation/value gates.
//
// A pixel's code is hue_table()[H] & gate, gate = (S >= s_min && V >= v_min), where H, S, V
// are exactly OpenCV's 8-bit COLOR_BGR2HSV_FULL values. With adapted gates (Adapt,
// UseGates; docs/colour.md) each channel is first white-balanced, x' = min(255, (x g + 64) >> 7)
// with g = gain × 128, H and V are those of the balanced colour and the saturation gate is
// the line d >= floor((a V + 256 b) / 2^15) itself (a second slope for the spheres in
// grey_bits); the SIMD path below takes the same steps. Rather than converting the whole
// image with cv::cvtColor and then reading the table (two passes, a 3-channel temporary,
// ~1.7 ms per 640x480 stereo pair on the benchmark machine), both steps are fused and done
// 16 pixels at a time with SSE2, the x86-64 baseline, or 32 at a time with AVX2 where the
// CPU has it (chosen at run time, as in the renderer; see "AVX2" below). OpenCV's integer
// formula (imgproc RGB2HSV_b, hsv_shift = 12, hue range 256) is
//   V = max(b, g, r),  d = V - min(b, g, r),  S = (d * sdiv[V] + 2^11) >> 12,
//   h' = g - b        if V == r,
//        b - r + 2 d  else if V == g,
//        r - g + 4 d  otherwise,
//   H = ((h' * hdiv[d] + 2^11) >> 12) mod 256,
//   sdiv[v] = round(255 * 2^12 / v),  hdiv[d] = round(256 * 2^12 / (6 d)),  both 0 at 0.
// The SIMD path evaluates it in float, exactly:
//  - the reciprocals are IEEE float divisions rounded to integers. The exact quotients lie at
//    least 1 / (2 v), resp. 1 / (12 d), from a half-integer, more than the division's
//    rounding error (< 0.07 / v, resp. < 0.021 / d), so the rounded values equal the tables;
//  - every later product and sum is an integer below 2^24, hence exact in float (d <= V
//    bounds d * sdiv[V] by 2^20 + 128; |h' * hdiv[d]| < 2^20);
//  - small integers enter and leave float through the bit pattern 0x4B000000 | k (the float
//    2^23 + k), which avoids conversion instructions, the bottleneck of a first version.
// The table lookup becomes comparisons: the table is split into runs of equal entries
// ("arcs"; one per sphere for tables built from hue windows).
// AVX2: the same steps on 32 pixels, bit-identical to SSE2. Pixels 0..15 sit in the low
// 128-bit lane of each register, 16..31 in the high one; AVX2's unpacks, packs and pmaddwd
// act within lanes, so each lane sees Code16's integer operations unchanged, and every
// 8-wide float operation is the 4-wide one on more lanes (IEEE single, round to nearest;
// target("avx2") does not enable FMA, so no multiply-add is contracted; it would be exact
// here too, every product being an integer below 2^24, but the operations stay SSE2's).
// Only the deinterleave differs (pshufb instead of the unpack shuffle; the same bytes).
// Rows take AVX2 for 32-pixel blocks, then at most one SSE2 16-pixel block, then scalar.
// An exhaustive test over all 2^24 colours compares the result with cv::cvtColor, through
// the AVX2 path and with the SSE2 path forced (HueMasker::ForceSse2), fixed and adapted
// gates (tests/vision/hue_masks_speed_equivalence_test.cc). Row tails and non-SSE2 builds
// use the same integer formula in scalar code.
#include "stereodock/vision/hue_masks.h"

#include <algorithm>
#include <cmath>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#endif

#include "stereodock/common/check.h"
#include "stereodock/vision/mask_fields.h"
#include "stereodock/common/avx512_kernels.h"
#include "stereodock/common/cpu_features.h"

namespace stereodock::vision {

double HueDistanceDeg(double a_deg, double b_deg) {
  double d = std::fmod(std::abs(a_deg - b_deg), 360.0);
  return d > 180.0 ? 360.0 - d : d;
}

bool MaskOptions::IsValid(std::string* why) const {
  // Every range is the field table's (mask_fields.cc).
  return params::CheckFields(MaskFields(), *this, why);
}

HueMasker::HueMasker(const marker::MarkerModel& marker, const MaskOptions& options) : options_(options) {
  std::string why;
  STEREODOCK_CHECK_MSG(marker.IsValid(&why), why);
  STEREODOCK_CHECK_MSG(options.IsValid(&why), why);
  for (int h = 0; h < 256; ++h) {
    const double hue = h * 360.0 / 256.0;
    std::uint8_t bits = 0;
    for (int i = 0; i < marker.size(); ++i) {
      if (HueDistanceDeg(hue, marker.spheres[i].hue_deg) <= marker.spheres[i].hue_tol_deg)
        bits |= static_cast<std::uint8_t>(1u << i);
    }
    hue_lut_[h] = bits;
  }
  // 8-bit S and V are round(255 * s); a pixel passes when its 8-bit value reaches the gate.
  for (const auto& sp : marker.spheres) sphere_hues_.emplace_back(sp.hue_deg, sp.hue_tol_deg);
  fixed_s_min_ = static_cast<std::uint8_t>(std::lround(255.0 * marker.saturation_min));
  fixed_v_min_ = static_cast<std::uint8_t>(std::lround(255.0 * marker.value_min));

  // OpenCV's tables (saturate_cast<int> of a double rounds to nearest).
  for (int i = 1; i < 256; ++i) {
    sdiv_[i] = static_cast<int>(std::lround((255 << 12) / (1.0 * i)));
    hdiv_[i] = static_cast<int>(std::lround((256 << 12) / (6.0 * i)));
  }
  SetFixedSaturationGate();
  BuildArcs();
}

void HueMasker::UseFixedGates() { SetFixedSaturationGate(); }

void HueMasker::SetFixedSaturationGate() {
  s_min_ = fixed_s_min_;
  v_min_ = fixed_v_min_;
  balanced_ = false;
  gains_q7_ = {128, 128, 128};
  gates_ = FrameGates{};
  gates_.value_min = v_min_;
  gates_.saturation_slope = s_min_ / 255.0;
  gate_s_ = GateS::kFloat;
  gate_a_ = gate_b_ = 0;
  // S >= s_min is d >= dmin[V] for a non-decreasing step function dmin; look for a line
  // L(V) = floor((a V + 256 b) / 2^15) that takes the same decision for every d <= V.
  if (s_min_ == 0) {
    gate_s_ = GateS::kNone;
  } else {
    std::array<int, 256> dmin{};
    for (int v = 0; v < 256; ++v) {
      int d = 0;
      while (d <= v && ((d * sdiv_[v] + (1 << 11)) >> 12) < s_min_) ++d;
      dmin[v] = d;  // v + 1: no d passes
    }
    auto floor_div = [](long n, long m) { return n >= 0 ? n / m : -((-n + m - 1) / m); };
    const int a_guess = static_cast<int>((s_min_ - 0.5) / 255.0 * 32768.0);
    for (int a = std::max(0, a_guess - 400); a <= std::min(32767, a_guess + 400); ++a) {
      // The feasible b for each V form an interval; intersect them.
      long lo = -32768, hi = 32767;
      for (int v = 0; v < 256 && lo <= hi; ++v) {
        const long t = dmin[v], av = long(a) * v;
        // Need L(V) <= 0 if every d passes, L(V) >= V + 1 if none does, else L(V) == t.
        if (t > 0) lo = std::max(lo, -floor_div(-(t * 32768 - av), 256));
        if (t <= v) hi = std::min(hi, floor_div((t + 1) * 32768 - av - 1, 256));
      }
      if (lo <= hi) {
        gate_s_ = GateS::kLinear;
        gate_a_ = static_cast<std::int16_t>(a);
        gate_b_ = static_cast<std::int16_t>(lo);
        break;
      }
    }
    if (gate_s_ == GateS::kLinear) {  // the line must reproduce every decision
      for (int v = 0; v < 256; ++v) {
        const int line = (gate_a_ * v + 256 * gate_b_) >> 15;  // C++20: arithmetic shift
        for (int d = 0; d <= v; ++d)
          STEREODOCK_CHECK((d >= line) == (((d * sdiv_[v] + (1 << 11)) >> 12) >= s_min_));
      }
    }
  }
}

namespace {
// Smallest k with at least fraction q of the histogram's mass in bins 0..k.
int HistogramQuantile(const std::array<int, 256>& hist, long total, double q) {
  const long target = std::max(1L, static_cast<long>(std::ceil(q * static_cast<double>(total))));
  long cum = 0;
  for (int k = 0; k < 256; ++k) {
    cum += hist[k];
    if (cum >= target) return k;
  }
  return 255;
}
inline int Balance(int x, int gain_q7) { return std::min(255, (x * gain_q7 + 64) >> 7); }
}  // namespace

void HueMasker::Adapt(const cv::Mat* images, int count) {
  if (!options_.adaptive) return;
  const int step = options_.stats_step_px;
  std::array<std::array<int, 256>, 3> hist{};
  std::array<int, 256> diff{};  // |G(x + 1) - G(x)| at the sample points
  long total = 0, pairs = 0;
  for (int k = 0; k < count; ++k) {
    const cv::Mat& im = images[k];
    STEREODOCK_CHECK(im.type() == CV_8UC3);
    for (int y = step / 2; y < im.rows; y += step) {
      const std::uint8_t* p = im.ptr<std::uint8_t>(y);
      for (int x = step / 2; x < im.cols; x += step) {
        ++hist[0][p[3 * x]];
        ++hist[1][p[3 * x + 1]];
        ++hist[2][p[3 * x + 2]];
        ++total;
        if (x + 1 < im.cols) {
          ++diff[std::abs(p[3 * x + 4] - p[3 * x + 1])];
          ++pairs;
        }
      }
    }
  }
  if (total == 0) return;
  FrameGates g;
  double mean = 0.0;
  for (int c = 0; c < 3; ++c) {
    g.water_bgr[c] = HistogramQuantile(hist[c], total, 0.5);
    mean += g.water_bgr[c] / 3.0;
  }
  int gmin = 255, gmax = 0;
  for (int c = 0; c < 3; ++c) {
    const double gain = std::clamp(std::pow(mean / std::max(1.0, g.water_bgr[c]), options_.white_balance_strength),
                                   1.0 / options_.max_gain, options_.max_gain);
    g.gain_q7[c] = std::clamp(static_cast<int>(std::lround(128.0 * gain)), 1, 255);
    gmin = std::min(gmin, g.gain_q7[c]);
    gmax = std::max(gmax, g.gain_q7[c]);
  }
  // The difference of two pixels with independent noise σ has median 0.954 σ (normal).
  // Integer differences: the median's bin centre, at least 0.5 DN.
  g.noise_sigma_dn = pairs ? std::max(0.5, HistogramQuantile(diff, pairs, 0.5) + 0.5) / 0.954 : 0.0;
  std::array<int, 256> vhist{};
  for (int k = 0; k < count; ++k) {
    const cv::Mat& im = images[k];
    for (int y = step / 2; y < im.rows; y += step) {
      const std::uint8_t* p = im.ptr<std::uint8_t>(y);
      for (int x = step / 2; x < im.cols; x += step)
        ++vhist[std::max({Balance(p[3 * x], g.gain_q7[0]), Balance(p[3 * x + 1], g.gain_q7[1]),
                          Balance(p[3 * x + 2], g.gain_q7[2])})];
    }
  }
  // A grey surface after the balance: saturation 1 - gmin / gmax, and a hue (the water's
  // opposite); the windows holding that hue need the steeper line.
  const double grey_saturation = 1.0 - static_cast<double>(gmin) / gmax;
  const double cap = std::max(options_.min_saturation, fixed_s_min_ / 255.0);
  g.saturation_slope = std::min({options_.min_saturation, cap, 0.99});
  g.grey_slope = std::min({std::max(options_.min_saturation, options_.grey_factor * grey_saturation), cap, 0.99});
  {
    const double b = g.gain_q7[0], gg = g.gain_q7[1], r = g.gain_q7[2];
    const double v = std::max({b, gg, r}), d = v - std::min({b, gg, r});
    double hue = 0.0;
    if (d > 0) {
      if (v == r) hue = 60.0 * std::fmod((gg - b) / d + 6.0, 6.0);
      else if (v == gg) hue = 60.0 * ((b - r) / d + 2.0);
      else hue = 60.0 * ((r - gg) / d + 4.0);
    }
    g.grey_hue_deg = hue;
    g.grey_bits = 0;
    for (int i = 0; i < static_cast<int>(sphere_hues_.size()); ++i)
      if (d > 0 && HueDistanceDeg(hue, sphere_hues_[i].first) <= sphere_hues_[i].second + options_.grey_hue_margin_deg)
        g.grey_bits |= static_cast<std::uint8_t>(1u << i);
  }
  g.chroma_floor_dn = std::min(255.0, std::max(options_.min_chroma_dn, options_.noise_factor * g.noise_sigma_dn));
  g.value_min = std::min<int>(fixed_v_min_, static_cast<int>(std::lround(options_.value_fraction *
                                                                         HistogramQuantile(vhist, total, 0.5))));
  // A neutral grey surface with no water in front of it (a backing plate, the station, an
  // occluder) takes the balance's full tint: saturation grey_saturation at the grey hue. The
  // lenient line above lets it through the grey-hue windows; if the samples show more such
  // grey-explainable pixels than the marker's spheres could cover, they are a surface, and
  // those windows take the line of a neutral grey: d >= grey_saturation V + beta.
  if (g.grey_bits != 0 && options_.grey_surface_area_fraction < 1.0) {
    const double strict = std::min({std::max(options_.min_saturation, grey_saturation), cap, 0.99});
    if (strict > g.grey_slope) {
      const int a_lenient = static_cast<int>(std::lround(32768.0 * g.grey_slope));
      const int a_strict = static_cast<int>(std::lround(32768.0 * strict));
      const int b = static_cast<int>(std::lround(128.0 * g.chroma_floor_dn));
      long grey_like = 0;
      for (int k = 0; k < count; ++k) {
        const cv::Mat& im = images[k];
        for (int y = step / 2; y < im.rows; y += step) {
          const std::uint8_t* p = im.ptr<std::uint8_t>(y);
          for (int x = step / 2; x < im.cols; x += step) {
            const int bb = Balance(p[3 * x], g.gain_q7[0]), gg = Balance(p[3 * x + 1], g.gain_q7[1]),
                      rr = Balance(p[3 * x + 2], g.gain_q7[2]);
            const int v = std::max({bb, gg, rr}), d = v - std::min({bb, gg, rr});
            if (v < g.value_min || d == 0) continue;
            if (d < ((a_lenient * v + 256 * b) >> 15) || d >= ((a_strict * v + 256 * b) >> 15)) continue;
            const int h_raw = v == rr ? gg - bb : v == gg ? bb - rr + 2 * d : rr - gg + 4 * d;
            const int h = ((h_raw * hdiv_[d] + (1 << 11)) >> 12) & 255;
            grey_like += (hue_lut_[h] & g.grey_bits) != 0;
          }
        }
      }
      g.grey_like_fraction = static_cast<double>(grey_like) / total;
      if (g.grey_like_fraction > options_.grey_surface_area_fraction) {
        g.grey_slope = strict;
        g.grey_surface = true;
      }
    }
  }
  UseGates(g);
}

void HueMasker::UseGates(const FrameGates& g) {
  STEREODOCK_CHECK(g.saturation_slope >= 0.0 && g.saturation_slope < 1.0);
  STEREODOCK_CHECK(g.grey_slope >= 0.0 && g.grey_slope < 1.0);
  STEREODOCK_CHECK(g.chroma_floor_dn >= 0.0 && g.chroma_floor_dn <= 255.0);
  STEREODOCK_CHECK(g.value_min >= 0 && g.value_min <= 255);
  for (int c = 0; c < 3; ++c) STEREODOCK_CHECK(g.gain_q7[c] >= 1 && g.gain_q7[c] <= 255);
  gates_ = g;
  gates_.adapted = true;
  gains_q7_ = g.gain_q7;
  balanced_ = true;
  v_min_ = static_cast<std::uint8_t>(g.value_min);
  s_min_ = static_cast<std::uint8_t>(std::lround(255.0 * g.saturation_slope));
  gate_s_ = GateS::kLinear;
  gate_a_ = static_cast<std::int16_t>(std::min(32767L, std::lround(32768.0 * g.saturation_slope)));
  gate_b_ = static_cast<std::int16_t>(std::lround(128.0 * g.chroma_floor_dn));
  grey_a_ = static_cast<std::int16_t>(std::min(32767L, std::lround(32768.0 * g.grey_slope)));
  grey_bits_ = g.grey_bits;
}

void HueMasker::ComputeStereo(const cv::Mat& left_bgr, const cv::Mat& right_bgr, StereoCodes* codes) {
  const cv::Mat images[2] = {left_bgr, right_bgr};
  Adapt(images, 2);
  Compute(left_bgr, &codes->code[0]);
  Compute(right_bgr, &codes->code[1]);
}

void HueMasker::BuildArcs() {
  // Runs of equal non-zero table entries, circular over the 256 bins.
  int start = 0;  // a bin where a run begins: its predecessor differs (or the table is flat)
  while (start < 256 && hue_lut_[start] == hue_lut_[(start + 255) % 256]) ++start;
  if (start == 256) {  // one value everywhere
    if (hue_lut_[0] != 0) arcs_[num_arcs_++] = {0, 255, hue_lut_[0]};
    use_arcs_ = true;
    return;
  }
  use_arcs_ = true;
  for (int k = 0; k < 256;) {
    const int lo = (start + k) % 256;
    int len = 1;
    while (k + len < 256 && hue_lut_[(start + k + len) % 256] == hue_lut_[lo]) ++len;
    if (hue_lut_[lo] != 0) {
      if (num_arcs_ == kMaxArcs) {
        use_arcs_ = false;  // a table this fragmented takes the scalar path
        break;
      }
      arcs_[num_arcs_++] = {static_cast<std::uint8_t>(lo), static_cast<std::uint8_t>(len - 1),
                            hue_lut_[lo]};
    }
    k += len;
  }
}

void HueMasker::ComputeRowScalar(const std::uint8_t* bgr, std::uint8_t* out, int n) const {
  for (int x = 0; x < n; ++x) {
    int b = bgr[3 * x], g = bgr[3 * x + 1], r = bgr[3 * x + 2];
    if (balanced_) {
      b = Balance(b, gains_q7_[0]);
      g = Balance(g, gains_q7_[1]);
      r = Balance(r, gains_q7_[2]);
    }
    const int v = std::max({b, g, r});
    const int d = v - std::min({b, g, r});
    // Adapted gates: the line is the gate; fixed: OpenCV's S (the line, where one exists,
    // takes the same decisions).
    std::uint8_t pass = 0xff;  // sphere bits whose gate the pixel passes
    if (balanced_) {
      const bool ok = d >= ((gate_a_ * v + 256 * gate_b_) >> 15);
      const bool ok_grey = d >= ((grey_a_ * v + 256 * gate_b_) >> 15);
      pass = static_cast<std::uint8_t>((ok ? ~grey_bits_ : 0) | (ok_grey ? grey_bits_ : 0));
    } else if (((d * sdiv_[v] + (1 << 11)) >> 12) < s_min_) {
      pass = 0;
    }
    if (!pass || v < v_min_) {
      out[x] = 0;
      continue;
    }
    const int h_raw = v == r ? g - b : v == g ? b - r + 2 * d : r - g + 4 * d;
    const int h = ((h_raw * hdiv_[d] + (1 << 11)) >> 12) & 255;  // & 255: +256 if negative
    out[x] = hue_lut_[h] & pass;
  }
}

#if defined(__SSE2__)
namespace {

// One step of the 3-way perfect shuffle; four steps turn 48 interleaved bytes b0 g0 r0 b1 ...
// held in (a, b, c) into the planes (b0..b15), (g0..g15), (r0..r15).
inline void Shuffle3(__m128i& a, __m128i& b, __m128i& c) {
  const __m128i a2 = _mm_unpacklo_epi8(a, _mm_unpackhi_epi64(b, b));
  const __m128i b2 = _mm_unpacklo_epi8(_mm_unpackhi_epi64(a, a), c);
  const __m128i c2 = _mm_unpacklo_epi8(b, _mm_unpackhi_epi64(c, c));
  a = a2;
  b = b2;
  c = c2;
}

// The float 2^23 + k, for 32-bit lanes holding 0x4B000000 | k, minus 2^23 + offset.
inline __m128 FromBits(__m128i bits, float offset) {
  return _mm_sub_ps(_mm_castsi128_ps(bits), _mm_set1_ps(8388608.0f + offset));
}

// Round to the nearest integer (ties to even, as cvRound), for 0 <= x < 2^22.
inline __m128 RoundToInteger(__m128 x) {
  const __m128 m = _mm_set1_ps(8388608.0f);
  return _mm_sub_ps(_mm_add_ps(x, m), m);
}

// How Code16 tests S >= s_min (HueMasker::GateS).
enum GateMode { kGateNone, kGateLinear, kGateFloat };

// H of 4 pixels, and (kGateFloat) the mask S >= s_min. Inputs are 32-bit lanes
// 0x4B000000 | k of h' + 1024, max(d, 1), d and max(V, 1).
template <int kGate>
inline void HueQuarter(__m128i h_bits, __m128i d1_bits, __m128i d_bits, __m128i v1_bits,
                       __m128 s_threshold, __m128i* hue, __m128i* s_ok) {
  // (2^20 / 6) / d instead of 2^20 / (6 d): two roundings, still < 0.016 / d from the
  // exact quotient, well inside the 1 / (12 d) that keeps the rounded value exact.
  const __m128 hdiv =
      RoundToInteger(_mm_div_ps(_mm_set1_ps(1048576.0f / 6.0f), FromBits(d1_bits, 0.0f)));
  // h' hdiv + 2^11 + 2^20 (makes it non-negative: mod 256 = & 255) + 2^23 (exposes the
  // integer in the mantissa bits) < 2^24.
  const __m128 q = _mm_add_ps(_mm_mul_ps(FromBits(h_bits, 1024.0f), hdiv),
                              _mm_set1_ps(2048.0f + 1048576.0f + 8388608.0f));
  *hue = _mm_and_si128(_mm_srli_epi32(_mm_castps_si128(q), 12), _mm_set1_epi32(255));
  if constexpr (kGate == kGateFloat) {
    const __m128 sdiv =
        RoundToInteger(_mm_div_ps(_mm_set1_ps(1044480.0f), FromBits(v1_bits, 0.0f)));
    // S >= s_min  <=>  d sdiv + 2^11 >= 2^12 s_min.
    *s_ok = _mm_castps_si128(_mm_cmpge_ps(_mm_mul_ps(FromBits(d_bits, 0.0f), sdiv), s_threshold));
  }
}

struct ArcConstants {
  __m128i lo, len_minus_1, bits;
};

struct GateConstants {
  __m128i gain_b, gain_g, gain_r;  // kBalance: white-balance gains × 128, 16-bit lanes
  __m128i v_min;       // V >= v_min
  __m128 s_threshold;  // kGateFloat: 2^12 s_min - 2^11
  __m128i line;        // kGateLinear: (a, b) pairs for pmaddwd on (V, 256)
  __m128i line_grey;   // kBalance: the line of the spheres in grey_bits
  __m128i grey_bits;   // kBalance: sphere bits whose window holds the balanced grey's hue
};

// min(255, (x · gain + 64) >> 7) for 16 bytes (x · gain + 64 < 2^16 for gain <= 255).
inline __m128i Balance16(__m128i x, __m128i gain) {
  const __m128i zero = _mm_setzero_si128(), half = _mm_set1_epi16(64);
  const __m128i lo = _mm_srli_epi16(_mm_add_epi16(_mm_mullo_epi16(_mm_unpacklo_epi8(x, zero), gain), half), 7);
  const __m128i hi = _mm_srli_epi16(_mm_add_epi16(_mm_mullo_epi16(_mm_unpackhi_epi8(x, zero), gain), half), 7);
  return _mm_packus_epi16(lo, hi);
}

// Codes of 16 pixels (48 bytes at `src`) into `dst`.
template <int kGate, bool kBalance>
inline void Code16(const std::uint8_t* src, std::uint8_t* dst, const ArcConstants* arcs,
                   int num_arcs, const GateConstants& k) {
  const __m128i zero = _mm_setzero_si128();
  const __m128i one = _mm_set1_epi8(1);
  const __m128i magic = _mm_set1_epi16(0x4B00);  // high half of the float 2^23
  __m128i b = _mm_loadu_si128(reinterpret_cast<const __m128i*>(src));
  __m128i g = _mm_loadu_si128(reinterpret_cast<const __m128i*>(src + 16));
  __m128i r = _mm_loadu_si128(reinterpret_cast<const __m128i*>(src + 32));
  Shuffle3(b, g, r);
  Shuffle3(b, g, r);
  Shuffle3(b, g, r);
  Shuffle3(b, g, r);
  if constexpr (kBalance) {
    b = Balance16(b, k.gain_b);
    g = Balance16(g, k.gain_g);
    r = Balance16(r, k.gain_r);
  }
  const __m128i v = _mm_max_epu8(_mm_max_epu8(b, g), r);
  const __m128i d = _mm_sub_epi8(v, _mm_min_epu8(_mm_min_epu8(b, g), r));
  // Divisors clamped to 1 in 8 bits (d = 0 gives h' = 0; V = 0 gives d = 0, so S = 0).
  const __m128i d1 = _mm_max_epu8(d, one);
  __m128i gate = _mm_cmpeq_epi8(_mm_max_epu8(v, k.v_min), v);  // V >= v_min
  const __m128i max_is_r = _mm_cmpeq_epi8(v, r), max_is_g = _mm_cmpeq_epi8(v, g);
  __m128i hue16[2], s_ok16[2], s_fail16[2], s_fail_grey16[2];
  for (int half = 0; half < 2; ++half) {
    // 8 pixels in 16-bit lanes: h' + 1024 (keeps it positive), then 4 at a time in floats.
    auto widen = [&](__m128i x) {
      return half ? _mm_unpackhi_epi8(x, zero) : _mm_unpacklo_epi8(x, zero);
    };
    auto widen_mask = [&](__m128i m) {
      return half ? _mm_unpackhi_epi8(m, m) : _mm_unpacklo_epi8(m, m);
    };
    const __m128i b16 = widen(b), g16 = widen(g), r16 = widen(r), d16 = widen(d);
    const __m128i is_r = widen_mask(max_is_r), is_g = widen_mask(max_is_g);
    const __m128i h_r = _mm_sub_epi16(g16, b16);
    const __m128i h_g = _mm_add_epi16(_mm_sub_epi16(b16, r16), _mm_slli_epi16(d16, 1));
    const __m128i h_b = _mm_add_epi16(_mm_sub_epi16(r16, g16), _mm_slli_epi16(d16, 2));
    const __m128i h_gb = _mm_or_si128(_mm_and_si128(is_g, h_g), _mm_andnot_si128(is_g, h_b));
    const __m128i h_raw = _mm_add_epi16(
        _mm_or_si128(_mm_and_si128(is_r, h_r), _mm_andnot_si128(is_r, h_gb)), _mm_set1_epi16(1024));
    const __m128i d1_16 = widen(d1);
    if constexpr (kGate == kGateLinear) {
      // S >= s_min  <=>  d >= floor((a V + 256 b) / 2^15)  (the line is in 16 bits).
      const __m128i v16 = widen(v), c256 = _mm_set1_epi16(256);
      const __m128i line = _mm_packs_epi32(
          _mm_srai_epi32(_mm_madd_epi16(_mm_unpacklo_epi16(v16, c256), k.line), 15),
          _mm_srai_epi32(_mm_madd_epi16(_mm_unpackhi_epi16(v16, c256), k.line), 15));
      s_fail16[half] = _mm_cmpgt_epi16(line, d16);  // S < s_min
      if constexpr (kBalance) {
        const __m128i line_grey = _mm_packs_epi32(
            _mm_srai_epi32(_mm_madd_epi16(_mm_unpacklo_epi16(v16, c256), k.line_grey), 15),
            _mm_srai_epi32(_mm_madd_epi16(_mm_unpackhi_epi16(v16, c256), k.line_grey), 15));
        s_fail_grey16[half] = _mm_cmpgt_epi16(line_grey, d16);
      }
    }
    const __m128i v1_16 = kGate == kGateFloat ? widen(_mm_max_epu8(v, one)) : zero;
    __m128i hue32[2], s_ok32[2] = {zero, zero};
    for (int q = 0; q < 2; ++q) {
      auto bits = [&](__m128i x) {
        return q ? _mm_unpackhi_epi16(x, magic) : _mm_unpacklo_epi16(x, magic);
      };
      HueQuarter<kGate>(bits(h_raw), bits(d1_16), kGate == kGateFloat ? bits(d16) : zero,
                        kGate == kGateFloat ? bits(v1_16) : zero, k.s_threshold, &hue32[q],
                        &s_ok32[q]);
    }
    hue16[half] = _mm_packs_epi32(hue32[0], hue32[1]);
    if constexpr (kGate == kGateFloat) s_ok16[half] = _mm_packs_epi32(s_ok32[0], s_ok32[1]);
  }
  const __m128i hue = _mm_packus_epi16(hue16[0], hue16[1]);
  if constexpr (kGate == kGateFloat)
    gate = _mm_and_si128(gate, _mm_packs_epi16(s_ok16[0], s_ok16[1]));
  if constexpr (kBalance) {
    // Bits of grey_bits pass the grey line, the others the main line.
    const __m128i pass = _mm_andnot_si128(_mm_packs_epi16(s_fail16[0], s_fail16[1]), gate);
    const __m128i pass_grey = _mm_andnot_si128(_mm_packs_epi16(s_fail_grey16[0], s_fail_grey16[1]), gate);
    gate = _mm_or_si128(_mm_andnot_si128(k.grey_bits, pass), _mm_and_si128(k.grey_bits, pass_grey));
  } else if constexpr (kGate == kGateLinear) {
    gate = _mm_andnot_si128(_mm_packs_epi16(s_fail16[0], s_fail16[1]), gate);
  }
  // Table lookup as arc tests: (H - lo) mod 256 <= len - 1, unsigned.
  __m128i code = zero;
  for (int a = 0; a < num_arcs; ++a) {
    const __m128i rel = _mm_sub_epi8(hue, arcs[a].lo);
    const __m128i in = _mm_cmpeq_epi8(_mm_min_epu8(rel, arcs[a].len_minus_1), rel);
    code = _mm_or_si128(code, _mm_and_si128(in, arcs[a].bits));
  }
  _mm_storeu_si128(reinterpret_cast<__m128i*>(dst), _mm_and_si128(code, gate));
}

#if defined(__x86_64__) && defined(__GNUC__)
// The AVX2 path: Code16's operations on 32 pixels, pixels 0..15 in the low 128-bit lane of
// every register and 16..31 in the high one. AVX2's unpack, pack and pmaddwd work within
// lanes, so each lane goes through exactly Code16's operations (same order, same constants;
// no FMA, as target("avx2") does not enable it), and the codes are the same bit for bit. The
// one lane-crossing step is the load, and the deinterleave uses pshufb instead of Shuffle3
// (fewer instructions; the same planes). Chosen at run time (HasAvx2), as in the renderer.
#define STEREODOCK_AVX2 __attribute__((target("avx2")))

bool HasAvx2() { return stereodock::internal::CpuHasAvx2(); }

struct ArcConstants256 {
  __m256i lo, len_minus_1, bits;
};

struct GateConstants256 {  // GateConstants, in both lanes
  __m256i gain_b, gain_g, gain_r, v_min, line, line_grey, grey_bits;
  __m256 s_threshold;
};

STEREODOCK_AVX2 void BroadcastConstants(const ArcConstants* arcs, int num_arcs, const GateConstants& k,
                                        ArcConstants256* arcs256, GateConstants256* k256) {
  for (int a = 0; a < num_arcs; ++a) {
    arcs256[a].lo = _mm256_broadcastsi128_si256(arcs[a].lo);
    arcs256[a].len_minus_1 = _mm256_broadcastsi128_si256(arcs[a].len_minus_1);
    arcs256[a].bits = _mm256_broadcastsi128_si256(arcs[a].bits);
  }
  k256->gain_b = _mm256_broadcastsi128_si256(k.gain_b);
  k256->gain_g = _mm256_broadcastsi128_si256(k.gain_g);
  k256->gain_r = _mm256_broadcastsi128_si256(k.gain_r);
  k256->v_min = _mm256_broadcastsi128_si256(k.v_min);
  k256->line = _mm256_broadcastsi128_si256(k.line);
  k256->line_grey = _mm256_broadcastsi128_si256(k.line_grey);
  k256->grey_bits = _mm256_broadcastsi128_si256(k.grey_bits);
  k256->s_threshold = _mm256_castsi256_ps(_mm256_broadcastsi128_si256(_mm_castps_si128(k.s_threshold)));
}

// pshufb masks of the deinterleave: byte i of plane p (0 b, 1 g, 2 r) of a 16-pixel lane is
// byte 3 i + p of its 48 bytes, i.e. byte 3 i + p - 16 s of their 16-byte part s (-128: none).
struct DeinterleaveMasks {
  alignas(32) std::int8_t m[3][3][32];
};
constexpr DeinterleaveMasks MakeDeinterleaveMasks() {
  DeinterleaveMasks t{};
  for (int p = 0; p < 3; ++p)
    for (int s = 0; s < 3; ++s)
      for (int i = 0; i < 32; ++i) {
        const int j = 3 * (i % 16) + p - 16 * s;
        t.m[p][s][i] = static_cast<std::int8_t>(j >= 0 && j < 16 ? j : -128);
      }
  return t;
}
constexpr DeinterleaveMasks kDeinterleave = MakeDeinterleaveMasks();

STEREODOCK_AVX2 inline __m256i Plane32(__m256i a, __m256i b, __m256i c, int p) {
  const __m256i* m = reinterpret_cast<const __m256i*>(kDeinterleave.m[p]);
  const __m256i from_a = _mm256_shuffle_epi8(a, _mm256_load_si256(m));
  const __m256i from_b = _mm256_shuffle_epi8(b, _mm256_load_si256(m + 1));
  const __m256i from_c = _mm256_shuffle_epi8(c, _mm256_load_si256(m + 2));
  return _mm256_or_si256(_mm256_or_si256(from_a, from_b), from_c);
}

STEREODOCK_AVX2 inline __m256i Load2x16(const std::uint8_t* lo, const std::uint8_t* hi) {
  return _mm256_inserti128_si256(_mm256_castsi128_si256(_mm_loadu_si128(reinterpret_cast<const __m128i*>(lo))),
                                 _mm_loadu_si128(reinterpret_cast<const __m128i*>(hi)), 1);
}

STEREODOCK_AVX2 inline __m256 FromBits8(__m256i bits, float offset) {
  return _mm256_sub_ps(_mm256_castsi256_ps(bits), _mm256_set1_ps(8388608.0f + offset));
}

STEREODOCK_AVX2 inline __m256 RoundToInteger8(__m256 x) {
  const __m256 m = _mm256_set1_ps(8388608.0f);
  return _mm256_sub_ps(_mm256_add_ps(x, m), m);
}

// HueQuarter on 8 pixels.
template <int kGate>
STEREODOCK_AVX2 inline void HueEighth(__m256i h_bits, __m256i d1_bits, __m256i d_bits, __m256i v1_bits,
                                      __m256 s_threshold, __m256i* hue, __m256i* s_ok) {
  const __m256 hdiv =
      RoundToInteger8(_mm256_div_ps(_mm256_set1_ps(1048576.0f / 6.0f), FromBits8(d1_bits, 0.0f)));
  const __m256 q = _mm256_add_ps(_mm256_mul_ps(FromBits8(h_bits, 1024.0f), hdiv),
                                 _mm256_set1_ps(2048.0f + 1048576.0f + 8388608.0f));
  *hue = _mm256_and_si256(_mm256_srli_epi32(_mm256_castps_si256(q), 12), _mm256_set1_epi32(255));
  if constexpr (kGate == kGateFloat) {
    const __m256 sdiv =
        RoundToInteger8(_mm256_div_ps(_mm256_set1_ps(1044480.0f), FromBits8(v1_bits, 0.0f)));
    *s_ok = _mm256_castps_si256(
        _mm256_cmp_ps(_mm256_mul_ps(FromBits8(d_bits, 0.0f), sdiv), s_threshold, _CMP_GE_OQ));
  }
}

STEREODOCK_AVX2 inline __m256i Balance32(__m256i x, __m256i gain) {
  const __m256i zero = _mm256_setzero_si256(), half = _mm256_set1_epi16(64);
  const __m256i lo =
      _mm256_srli_epi16(_mm256_add_epi16(_mm256_mullo_epi16(_mm256_unpacklo_epi8(x, zero), gain), half), 7);
  const __m256i hi =
      _mm256_srli_epi16(_mm256_add_epi16(_mm256_mullo_epi16(_mm256_unpackhi_epi8(x, zero), gain), half), 7);
  return _mm256_packus_epi16(lo, hi);
}

// Bytes of half `half` (0: low 8 of each lane) widened to 16 bits; masks stay all-ones/zero.
STEREODOCK_AVX2 inline __m256i Widen16(__m256i x, int half) {
  const __m256i zero = _mm256_setzero_si256();
  return half ? _mm256_unpackhi_epi8(x, zero) : _mm256_unpacklo_epi8(x, zero);
}
STEREODOCK_AVX2 inline __m256i WidenMask16(__m256i m, int half) {
  return half ? _mm256_unpackhi_epi8(m, m) : _mm256_unpacklo_epi8(m, m);
}
// 16-bit lanes of quarter `q` as the float bit patterns 0x4B000000 | k.
STEREODOCK_AVX2 inline __m256i Bits32(__m256i x, int q) {
  const __m256i magic = _mm256_set1_epi16(0x4B00);
  return q ? _mm256_unpackhi_epi16(x, magic) : _mm256_unpacklo_epi16(x, magic);
}
// floor((a V + 256 b) / 2^15) for (a, b) in `line`, 16-bit V.
STEREODOCK_AVX2 inline __m256i Line16(__m256i v16, __m256i line) {
  const __m256i c256 = _mm256_set1_epi16(256);
  return _mm256_packs_epi32(_mm256_srai_epi32(_mm256_madd_epi16(_mm256_unpacklo_epi16(v16, c256), line), 15),
                            _mm256_srai_epi32(_mm256_madd_epi16(_mm256_unpackhi_epi16(v16, c256), line), 15));
}

// Code16 on 32 pixels (96 bytes at `src`) into `dst`. (Always inlined: as a call per 32
// pixels, GCC reloaded every constant each time.)
template <int kGate, bool kBalance>
__attribute__((target("avx2"), always_inline)) inline void Code32(const std::uint8_t* src, std::uint8_t* dst,
                                                                  const ArcConstants256* arcs, int num_arcs,
                                                                  const GateConstants256& k) {
  const __m256i zero = _mm256_setzero_si256();
  const __m256i one = _mm256_set1_epi8(1);
  const __m256i p0 = Load2x16(src, src + 48), p1 = Load2x16(src + 16, src + 64),
                p2 = Load2x16(src + 32, src + 80);
  __m256i b = Plane32(p0, p1, p2, 0), g = Plane32(p0, p1, p2, 1), r = Plane32(p0, p1, p2, 2);
  if constexpr (kBalance) {
    b = Balance32(b, k.gain_b);
    g = Balance32(g, k.gain_g);
    r = Balance32(r, k.gain_r);
  }
  const __m256i v = _mm256_max_epu8(_mm256_max_epu8(b, g), r);
  const __m256i d = _mm256_sub_epi8(v, _mm256_min_epu8(_mm256_min_epu8(b, g), r));
  const __m256i d1 = _mm256_max_epu8(d, one);
  __m256i gate = _mm256_cmpeq_epi8(_mm256_max_epu8(v, k.v_min), v);
  const __m256i max_is_r = _mm256_cmpeq_epi8(v, r), max_is_g = _mm256_cmpeq_epi8(v, g);
  __m256i hue16[2], s_ok16[2], s_fail16[2], s_fail_grey16[2];
  for (int half = 0; half < 2; ++half) {
    const __m256i b16 = Widen16(b, half), g16 = Widen16(g, half), r16 = Widen16(r, half),
                  d16 = Widen16(d, half);
    const __m256i is_r = WidenMask16(max_is_r, half), is_g = WidenMask16(max_is_g, half);
    const __m256i h_r = _mm256_sub_epi16(g16, b16);
    const __m256i h_g = _mm256_add_epi16(_mm256_sub_epi16(b16, r16), _mm256_slli_epi16(d16, 1));
    const __m256i h_b = _mm256_add_epi16(_mm256_sub_epi16(r16, g16), _mm256_slli_epi16(d16, 2));
    const __m256i h_gb = _mm256_or_si256(_mm256_and_si256(is_g, h_g), _mm256_andnot_si256(is_g, h_b));
    const __m256i h_raw = _mm256_add_epi16(
        _mm256_or_si256(_mm256_and_si256(is_r, h_r), _mm256_andnot_si256(is_r, h_gb)), _mm256_set1_epi16(1024));
    const __m256i d1_16 = Widen16(d1, half);
    if constexpr (kGate == kGateLinear) {
      const __m256i v16 = Widen16(v, half);
      s_fail16[half] = _mm256_cmpgt_epi16(Line16(v16, k.line), d16);
      if constexpr (kBalance) s_fail_grey16[half] = _mm256_cmpgt_epi16(Line16(v16, k.line_grey), d16);
    }
    const __m256i v1_16 = kGate == kGateFloat ? Widen16(_mm256_max_epu8(v, one), half) : zero;
    __m256i hue32[2], s_ok32[2] = {zero, zero};
    for (int q = 0; q < 2; ++q) {
      HueEighth<kGate>(Bits32(h_raw, q), Bits32(d1_16, q), kGate == kGateFloat ? Bits32(d16, q) : zero,
                       kGate == kGateFloat ? Bits32(v1_16, q) : zero, k.s_threshold, &hue32[q], &s_ok32[q]);
    }
    hue16[half] = _mm256_packs_epi32(hue32[0], hue32[1]);
    if constexpr (kGate == kGateFloat) s_ok16[half] = _mm256_packs_epi32(s_ok32[0], s_ok32[1]);
  }
  const __m256i hue = _mm256_packus_epi16(hue16[0], hue16[1]);
  if constexpr (kGate == kGateFloat) gate = _mm256_and_si256(gate, _mm256_packs_epi16(s_ok16[0], s_ok16[1]));
  if constexpr (kBalance) {
    const __m256i pass = _mm256_andnot_si256(_mm256_packs_epi16(s_fail16[0], s_fail16[1]), gate);
    const __m256i pass_grey = _mm256_andnot_si256(_mm256_packs_epi16(s_fail_grey16[0], s_fail_grey16[1]), gate);
    gate = _mm256_or_si256(_mm256_andnot_si256(k.grey_bits, pass), _mm256_and_si256(k.grey_bits, pass_grey));
  } else if constexpr (kGate == kGateLinear) {
    gate = _mm256_andnot_si256(_mm256_packs_epi16(s_fail16[0], s_fail16[1]), gate);
  }
  __m256i code = zero;
  for (int a = 0; a < num_arcs; ++a) {
    const __m256i rel = _mm256_sub_epi8(hue, arcs[a].lo);
    const __m256i in = _mm256_cmpeq_epi8(_mm256_min_epu8(rel, arcs[a].len_minus_1), rel);
    code = _mm256_or_si256(code, _mm256_and_si256(in, arcs[a].bits));
  }
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(dst), _mm256_and_si256(code, gate));
}

// Codes of the first n / 32 * 32 pixels of a row; returns how many.
template <int kGate, bool kBalance>
STEREODOCK_AVX2 int CodeRowAvx2(const std::uint8_t* src, std::uint8_t* dst, int n, const ArcConstants256* arcs,
                                int num_arcs, const GateConstants256& k) {
  int x = 0;
  for (; x + 32 <= n; x += 32) Code32<kGate, kBalance>(src + 3 * x, dst + x, arcs, num_arcs, k);
  return x;
}
#undef STEREODOCK_AVX2

// The AVX-512 path (AVX512F/BW/DQ, chosen at run time like the AVX2 one): Code16's operations
// on 64 pixels, 16 in each 128-bit lane. AVX-512's unpack, pack, pshufb and pmaddwd work
// within lanes as AVX2's do, and its compares give mask registers, which are turned back into
// all-ones/zero bytes (vpmovm2*) so that every step is the AVX2 step's: the same codes.
#define STEREODOCK_AVX512 __attribute__((target("avx512f,avx512bw,avx512dq")))
STEREODOCK_AVX512_KERNELS_BEGIN  // GCC 12 bug 105593 (common/avx512_kernels.h)

bool HasAvx512() { return stereodock::internal::CpuHasAvx512(); }

struct ArcConstants512 {
  __m512i lo, len_minus_1, bits;
};

struct GateConstants512 {  // GateConstants, in all four lanes
  __m512i gain_b, gain_g, gain_r, v_min, line, line_grey, grey_bits;
  __m512 s_threshold;
};

// A 128-bit constant in all four lanes. (Through memory: GCC 12's _mm512_broadcast_i32x4
// trips -Wuninitialized in its own header.)
STEREODOCK_AVX512 inline __m512i Lanes4(__m128i x) {
  alignas(64) __m128i t[4] = {x, x, x, x};
  return _mm512_load_si512(t);
}

// kDeinterleave's masks in all four lanes.
struct DeinterleaveMasks512 {
  alignas(64) std::int8_t m[3][3][64];
};
constexpr DeinterleaveMasks512 MakeDeinterleaveMasks512() {
  DeinterleaveMasks512 t{};
  for (int p = 0; p < 3; ++p)
    for (int s = 0; s < 3; ++s)
      for (int i = 0; i < 64; ++i) t.m[p][s][i] = kDeinterleave.m[p][s][i % 16];
  return t;
}
constexpr DeinterleaveMasks512 kDeinterleave512 = MakeDeinterleaveMasks512();

STEREODOCK_AVX512 void BroadcastConstants512(const ArcConstants* arcs, int num_arcs, const GateConstants& k,
                                             ArcConstants512* arcs512, GateConstants512* k512) {
  for (int a = 0; a < num_arcs; ++a) {
    arcs512[a].lo = Lanes4(arcs[a].lo);
    arcs512[a].len_minus_1 = Lanes4(arcs[a].len_minus_1);
    arcs512[a].bits = Lanes4(arcs[a].bits);
  }
  k512->gain_b = Lanes4(k.gain_b);
  k512->gain_g = Lanes4(k.gain_g);
  k512->gain_r = Lanes4(k.gain_r);
  k512->v_min = Lanes4(k.v_min);
  k512->line = Lanes4(k.line);
  k512->line_grey = Lanes4(k.line_grey);
  k512->grey_bits = Lanes4(k.grey_bits);
  k512->s_threshold = _mm512_castsi512_ps(Lanes4(_mm_castps_si128(k.s_threshold)));
}

STEREODOCK_AVX512 inline __m512i Plane64(__m512i a, __m512i b, __m512i c, int p) {
  const std::int8_t(*m)[64] = kDeinterleave512.m[p];
  const __m512i from_a = _mm512_shuffle_epi8(a, _mm512_load_si512(m[0]));
  const __m512i from_b = _mm512_shuffle_epi8(b, _mm512_load_si512(m[1]));
  const __m512i from_c = _mm512_shuffle_epi8(c, _mm512_load_si512(m[2]));
  return _mm512_or_si512(_mm512_or_si512(from_a, from_b), from_c);
}

// 16 bytes from each of p, p + 48, p + 96, p + 144 (one per lane).
STEREODOCK_AVX512 inline __m512i Load4x16(const std::uint8_t* p) {
  auto at = [](const std::uint8_t* q) { return _mm_loadu_si128(reinterpret_cast<const __m128i*>(q)); };
  __m512i v = _mm512_castsi128_si512(at(p));
  v = _mm512_inserti32x4(v, at(p + 48), 1);
  v = _mm512_inserti32x4(v, at(p + 96), 2);
  return _mm512_inserti32x4(v, at(p + 144), 3);
}

STEREODOCK_AVX512 inline __m512 FromBits16(__m512i bits, float offset) {
  return _mm512_sub_ps(_mm512_castsi512_ps(bits), _mm512_set1_ps(8388608.0f + offset));
}

STEREODOCK_AVX512 inline __m512 RoundToInteger16(__m512 x) {
  const __m512 m = _mm512_set1_ps(8388608.0f);
  return _mm512_sub_ps(_mm512_add_ps(x, m), m);
}

// HueEighth on 16 pixels.
template <int kGate>
STEREODOCK_AVX512 inline void HueSixteenth(__m512i h_bits, __m512i d1_bits, __m512i d_bits, __m512i v1_bits,
                                           __m512 s_threshold, __m512i* hue, __m512i* s_ok) {
  const __m512 hdiv =
      RoundToInteger16(_mm512_div_ps(_mm512_set1_ps(1048576.0f / 6.0f), FromBits16(d1_bits, 0.0f)));
  const __m512 q = _mm512_add_ps(_mm512_mul_ps(FromBits16(h_bits, 1024.0f), hdiv),
                                 _mm512_set1_ps(2048.0f + 1048576.0f + 8388608.0f));
  *hue = _mm512_and_si512(_mm512_srli_epi32(_mm512_castps_si512(q), 12), _mm512_set1_epi32(255));
  if constexpr (kGate == kGateFloat) {
    const __m512 sdiv =
        RoundToInteger16(_mm512_div_ps(_mm512_set1_ps(1044480.0f), FromBits16(v1_bits, 0.0f)));
    *s_ok = _mm512_movm_epi32(
        _mm512_cmp_ps_mask(_mm512_mul_ps(FromBits16(d_bits, 0.0f), sdiv), s_threshold, _CMP_GE_OQ));
  }
}

STEREODOCK_AVX512 inline __m512i Balance64(__m512i x, __m512i gain) {
  const __m512i zero = _mm512_setzero_si512(), half = _mm512_set1_epi16(64);
  const __m512i lo =
      _mm512_srli_epi16(_mm512_add_epi16(_mm512_mullo_epi16(_mm512_unpacklo_epi8(x, zero), gain), half), 7);
  const __m512i hi =
      _mm512_srli_epi16(_mm512_add_epi16(_mm512_mullo_epi16(_mm512_unpackhi_epi8(x, zero), gain), half), 7);
  return _mm512_packus_epi16(lo, hi);
}

STEREODOCK_AVX512 inline __m512i Widen16x(__m512i x, int half) {
  const __m512i zero = _mm512_setzero_si512();
  return half ? _mm512_unpackhi_epi8(x, zero) : _mm512_unpacklo_epi8(x, zero);
}
STEREODOCK_AVX512 inline __m512i WidenMask16x(__m512i m, int half) {
  return half ? _mm512_unpackhi_epi8(m, m) : _mm512_unpacklo_epi8(m, m);
}
STEREODOCK_AVX512 inline __m512i Bits32x(__m512i x, int q) {
  const __m512i magic = _mm512_set1_epi16(0x4B00);
  return q ? _mm512_unpackhi_epi16(x, magic) : _mm512_unpacklo_epi16(x, magic);
}
STEREODOCK_AVX512 inline __m512i Line16x(__m512i v16, __m512i line) {
  const __m512i c256 = _mm512_set1_epi16(256);
  return _mm512_packs_epi32(_mm512_srai_epi32(_mm512_madd_epi16(_mm512_unpacklo_epi16(v16, c256), line), 15),
                            _mm512_srai_epi32(_mm512_madd_epi16(_mm512_unpackhi_epi16(v16, c256), line), 15));
}
STEREODOCK_AVX512 inline __m512i Eq8(__m512i a, __m512i b) { return _mm512_movm_epi8(_mm512_cmpeq_epi8_mask(a, b)); }
STEREODOCK_AVX512 inline __m512i Gt16(__m512i a, __m512i b) { return _mm512_movm_epi16(_mm512_cmpgt_epi16_mask(a, b)); }

// Code32 on 64 pixels (192 bytes at `src`) into `dst`.
template <int kGate, bool kBalance>
__attribute__((target("avx512f,avx512bw,avx512dq"), always_inline)) inline void Code64(
    const std::uint8_t* src, std::uint8_t* dst, const ArcConstants512* arcs, int num_arcs, const GateConstants512& k) {
  const __m512i zero = _mm512_setzero_si512();
  const __m512i one = _mm512_set1_epi8(1);
  const __m512i p0 = Load4x16(src), p1 = Load4x16(src + 16), p2 = Load4x16(src + 32);
  __m512i b = Plane64(p0, p1, p2, 0), g = Plane64(p0, p1, p2, 1), r = Plane64(p0, p1, p2, 2);
  if constexpr (kBalance) {
    b = Balance64(b, k.gain_b);
    g = Balance64(g, k.gain_g);
    r = Balance64(r, k.gain_r);
  }
  const __m512i v = _mm512_max_epu8(_mm512_max_epu8(b, g), r);
  const __m512i d = _mm512_sub_epi8(v, _mm512_min_epu8(_mm512_min_epu8(b, g), r));
  const __m512i d1 = _mm512_max_epu8(d, one);
  __m512i gate = Eq8(_mm512_max_epu8(v, k.v_min), v);
  const __m512i max_is_r = Eq8(v, r), max_is_g = Eq8(v, g);
  __m512i hue16[2], s_ok16[2], s_fail16[2], s_fail_grey16[2];
  for (int half = 0; half < 2; ++half) {
    const __m512i b16 = Widen16x(b, half), g16 = Widen16x(g, half), r16 = Widen16x(r, half),
                  d16 = Widen16x(d, half);
    const __m512i is_r = WidenMask16x(max_is_r, half), is_g = WidenMask16x(max_is_g, half);
    const __m512i h_r = _mm512_sub_epi16(g16, b16);
    const __m512i h_g = _mm512_add_epi16(_mm512_sub_epi16(b16, r16), _mm512_slli_epi16(d16, 1));
    const __m512i h_b = _mm512_add_epi16(_mm512_sub_epi16(r16, g16), _mm512_slli_epi16(d16, 2));
    const __m512i h_gb = _mm512_or_si512(_mm512_and_si512(is_g, h_g), _mm512_andnot_si512(is_g, h_b));
    const __m512i h_raw = _mm512_add_epi16(
        _mm512_or_si512(_mm512_and_si512(is_r, h_r), _mm512_andnot_si512(is_r, h_gb)), _mm512_set1_epi16(1024));
    const __m512i d1_16 = Widen16x(d1, half);
    if constexpr (kGate == kGateLinear) {
      const __m512i v16 = Widen16x(v, half);
      s_fail16[half] = Gt16(Line16x(v16, k.line), d16);
      if constexpr (kBalance) s_fail_grey16[half] = Gt16(Line16x(v16, k.line_grey), d16);
    }
    const __m512i v1_16 = kGate == kGateFloat ? Widen16x(_mm512_max_epu8(v, one), half) : zero;
    __m512i hue32[2], s_ok32[2] = {zero, zero};
    for (int q = 0; q < 2; ++q) {
      HueSixteenth<kGate>(Bits32x(h_raw, q), Bits32x(d1_16, q), kGate == kGateFloat ? Bits32x(d16, q) : zero,
                          kGate == kGateFloat ? Bits32x(v1_16, q) : zero, k.s_threshold, &hue32[q], &s_ok32[q]);
    }
    hue16[half] = _mm512_packs_epi32(hue32[0], hue32[1]);
    if constexpr (kGate == kGateFloat) s_ok16[half] = _mm512_packs_epi32(s_ok32[0], s_ok32[1]);
  }
  const __m512i hue = _mm512_packus_epi16(hue16[0], hue16[1]);
  if constexpr (kGate == kGateFloat) gate = _mm512_and_si512(gate, _mm512_packs_epi16(s_ok16[0], s_ok16[1]));
  if constexpr (kBalance) {
    const __m512i pass = _mm512_andnot_si512(_mm512_packs_epi16(s_fail16[0], s_fail16[1]), gate);
    const __m512i pass_grey = _mm512_andnot_si512(_mm512_packs_epi16(s_fail_grey16[0], s_fail_grey16[1]), gate);
    gate = _mm512_or_si512(_mm512_andnot_si512(k.grey_bits, pass), _mm512_and_si512(k.grey_bits, pass_grey));
  } else if constexpr (kGate == kGateLinear) {
    gate = _mm512_andnot_si512(_mm512_packs_epi16(s_fail16[0], s_fail16[1]), gate);
  }
  __m512i code = zero;
  for (int a = 0; a < num_arcs; ++a) {
    const __m512i rel = _mm512_sub_epi8(hue, arcs[a].lo);
    const __m512i in = Eq8(_mm512_min_epu8(rel, arcs[a].len_minus_1), rel);
    code = _mm512_or_si512(code, _mm512_and_si512(in, arcs[a].bits));
  }
  _mm512_storeu_si512(reinterpret_cast<void*>(dst), _mm512_and_si512(code, gate));
}

// Codes of the first n / 64 * 64 pixels of a row; returns how many.
template <int kGate, bool kBalance>
STEREODOCK_AVX512 int CodeRowAvx512(const std::uint8_t* src, std::uint8_t* dst, int n, const ArcConstants512* arcs,
                                    int num_arcs, const GateConstants512& k) {
  int x = 0;
  for (; x + 64 <= n; x += 64) Code64<kGate, kBalance>(src + 3 * x, dst + x, arcs, num_arcs, k);
  return x;
}
STEREODOCK_AVX512_KERNELS_END
#undef STEREODOCK_AVX512
#endif  // __x86_64__ && __GNUC__

// Everything Compute's SIMD rows need.
struct SimdConstants {
  const ArcConstants* arcs;
  int num_arcs;
  GateConstants k;
#if defined(__x86_64__) && defined(__GNUC__)
  bool avx2;
  const ArcConstants256* arcs256;
  const GateConstants256* k256;
  bool avx512;
  const ArcConstants512* arcs512;
  const GateConstants512* k512;
#endif
};

// Codes of the first n / 16 * 16 pixels of a row: 64 at a time with AVX-512 and 32 at a
// time with AVX2 when chosen, then 16 at a time with SSE2. Returns how many; the caller does
// the rest in scalar code.
template <int kGate, bool kBalance>
int CodeRowSimd(const std::uint8_t* src, std::uint8_t* dst, int n, const SimdConstants& c) {
  int x = 0;
#if defined(__x86_64__) && defined(__GNUC__)
  if (c.avx512) x = CodeRowAvx512<kGate, kBalance>(src, dst, n, c.arcs512, c.num_arcs, *c.k512);
  if (c.avx2) x += CodeRowAvx2<kGate, kBalance>(src + 3 * x, dst + x, n - x, c.arcs256, c.num_arcs, *c.k256);
#endif
  for (; x + 16 <= n; x += 16) Code16<kGate, kBalance>(src + 3 * x, dst + x, c.arcs, c.num_arcs, c.k);
  return x;
}

}  // namespace
#endif  // __SSE2__

bool HueMasker::UsesAvx2() const {
#if defined(__SSE2__) && defined(__x86_64__) && defined(__GNUC__)
  return !force_sse2_ && HasAvx2();
#else
  return false;
#endif
}

bool HueMasker::UsesAvx512() const {
#if defined(__SSE2__) && defined(__x86_64__) && defined(__GNUC__)
  return UsesAvx2() && !force_avx2_ && HasAvx512();
#else
  return false;
#endif
}

void HueMasker::Compute(const cv::Mat& bgr, CodeImage* codes) {
  STEREODOCK_CHECK(bgr.type() == CV_8UC3);
  codes->create(bgr.size(), CV_8UC1);
  const int width = bgr.cols;
#if defined(__SSE2__)
  if (use_arcs_) {
    ArcConstants arcs[kMaxArcs];
    for (int k = 0; k < num_arcs_; ++k) {
      arcs[k].lo = _mm_set1_epi8(static_cast<char>(arcs_[k].lo));
      arcs[k].len_minus_1 = _mm_set1_epi8(static_cast<char>(arcs_[k].len_minus_1));
      arcs[k].bits = _mm_set1_epi8(static_cast<char>(arcs_[k].bits));
    }
    SimdConstants c;
    c.arcs = arcs;
    c.num_arcs = num_arcs_;
    GateConstants& k = c.k;
    k.gain_b = _mm_set1_epi16(static_cast<short>(gains_q7_[0]));
    k.gain_g = _mm_set1_epi16(static_cast<short>(gains_q7_[1]));
    k.gain_r = _mm_set1_epi16(static_cast<short>(gains_q7_[2]));
    k.v_min = _mm_set1_epi8(static_cast<char>(v_min_));
    k.s_threshold = _mm_set1_ps(4096.0f * s_min_ - 2048.0f);
    k.line = _mm_set1_epi32(static_cast<std::uint16_t>(gate_a_) |
                            (static_cast<std::uint32_t>(static_cast<std::uint16_t>(gate_b_)) << 16));
    k.line_grey = _mm_set1_epi32(static_cast<std::uint16_t>(grey_a_) |
                                 (static_cast<std::uint32_t>(static_cast<std::uint16_t>(gate_b_)) << 16));
    k.grey_bits = _mm_set1_epi8(static_cast<char>(grey_bits_));
#if defined(__x86_64__) && defined(__GNUC__)
    ArcConstants256 arcs256[kMaxArcs];
    GateConstants256 k256;
    c.avx2 = UsesAvx2();
    if (c.avx2) BroadcastConstants(arcs, num_arcs_, k, arcs256, &k256);
    c.arcs256 = arcs256;
    c.k256 = &k256;
    ArcConstants512 arcs512[kMaxArcs];
    GateConstants512 k512;
    c.avx512 = UsesAvx512();
    if (c.avx512) BroadcastConstants512(arcs, num_arcs_, k, arcs512, &k512);
    c.arcs512 = arcs512;
    c.k512 = &k512;
#endif
    for (int y = 0; y < bgr.rows; ++y) {
      const std::uint8_t* src = bgr.ptr<std::uint8_t>(y);
      std::uint8_t* dst = codes->ptr<std::uint8_t>(y);
      int x = 0;
      if (balanced_) {
        x = CodeRowSimd<kGateLinear, true>(src, dst, width, c);
      } else {
        switch (gate_s_) {
          case GateS::kNone:
            x = CodeRowSimd<kGateNone, false>(src, dst, width, c);
            break;
          case GateS::kLinear:
            x = CodeRowSimd<kGateLinear, false>(src, dst, width, c);
            break;
          case GateS::kFloat:
            x = CodeRowSimd<kGateFloat, false>(src, dst, width, c);
            break;
        }
      }
      ComputeRowScalar(src + 3 * x, dst + x, width - x);
    }
    return;
  }
#endif
  for (int y = 0; y < bgr.rows; ++y)
    ComputeRowScalar(bgr.ptr<std::uint8_t>(y), codes->ptr<std::uint8_t>(y), width);
}

cv::Mat SphereMask(const CodeImage& codes, int index) {
  cv::Mat mask;
  cv::Mat bit = codes & cv::Scalar(1u << index);
  cv::compare(bit, 0, mask, cv::CMP_GT);
  return mask;
}

}  // namespace stereodock::vision
