// Colour-code masks with a hue lookup table and saturation/value gates.
//
// A pixel's code is hue_table()[H] & gate, gate = (S >= s_min && V >= v_min), where H, S, V
// are exactly OpenCV's 8-bit COLOR_BGR2HSV_FULL values. With adapted gates (Adapt,
// UseGates; docs/colour.md) each channel is first white-balanced, x' = min(255, (x g + 64) >> 7)
// with g = gain × 128, H and V are those of the balanced colour and the saturation gate is
// the line d >= floor((a V + 256 b) / 2^15) itself (a second slope for the spheres in
// grey_bits). Rather than converting the whole image with cv::cvtColor and then reading the
// table (two passes, a 3-channel temporary, ~1.7 ms per 640x480 stereo pair on the benchmark
// machine), both steps are fused in one kernel written with Highway (vision/hue_kernel.cc,
// docs/simd.md), which evaluates OpenCV's integer formula exactly in float, on every SIMD
// target. An exhaustive test over all 2^24 colours compares the result with cv::cvtColor on
// every target, fixed and adapted gates (tests/vision/hue_masks_speed_equivalence_test.cc).
#include "stereodock/vision/hue_masks.h"

#include <algorithm>
#include <cmath>

#include "stereodock/common/check.h"
#include "stereodock/vision/mask_fields.h"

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
    kernel_.table[h] = bits;
  }
  // 8-bit S and V are round(255 * s); a pixel passes when its 8-bit value reaches the gate.
  for (const auto& sp : marker.spheres) sphere_hues_.emplace_back(sp.hue_deg, sp.hue_tol_deg);
  fixed_s_min_ = static_cast<std::uint8_t>(std::lround(255.0 * marker.saturation_min));
  fixed_v_min_ = static_cast<std::uint8_t>(std::lround(255.0 * marker.value_min));

  internal::BuildHueArcs(&kernel_);
  SetFixedSaturationGate();
}

void HueMasker::UseFixedGates() { SetFixedSaturationGate(); }

void HueMasker::SetFixedSaturationGate() {
  s_min_ = fixed_s_min_;
  v_min_ = fixed_v_min_;
  gates_ = FrameGates{};
  gates_.value_min = v_min_;
  gates_.saturation_slope = s_min_ / 255.0;
  internal::HueKernelParams& k = kernel_;
  k.balance = false;
  k.gain_q7 = {128, 128, 128};
  k.saturation = internal::SaturationTest::kOpenCv;
  k.line_a = k.line_b = k.grey_line_a = 0;
  k.grey_bits = 0;
  k.s_min = s_min_;
  k.v_min = v_min_;
  const std::array<int, 256>& sdiv = internal::SaturationDivisors();
  // S >= s_min is d >= dmin[V] for a non-decreasing step function dmin; look for a line
  // L(V) = floor((a V + 256 b) / 2^15) that takes the same decision for every d <= V.
  if (s_min_ == 0) {
    k.saturation = internal::SaturationTest::kNone;
  } else {
    std::array<int, 256> dmin{};
    for (int v = 0; v < 256; ++v) {
      int d = 0;
      while (d <= v && ((d * sdiv[v] + (1 << 11)) >> 12) < s_min_) ++d;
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
        k.saturation = internal::SaturationTest::kLine;
        k.line_a = static_cast<std::int16_t>(a);
        k.line_b = static_cast<std::int16_t>(lo);
        break;
      }
    }
    if (k.saturation == internal::SaturationTest::kLine) {  // the line must reproduce every decision
      for (int v = 0; v < 256; ++v) {
        const int line = (k.line_a * v + 256 * k.line_b) >> 15;  // C++20: arithmetic shift
        for (int d = 0; d <= v; ++d)
          STEREODOCK_CHECK((d >= line) == (((d * sdiv[v] + (1 << 11)) >> 12) >= s_min_));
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
      const std::array<int, 256>& hdiv = internal::HueDivisors();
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
            const int h = ((h_raw * hdiv[d] + (1 << 11)) >> 12) & 255;
            grey_like += (kernel_.table[h] & g.grey_bits) != 0;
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
  v_min_ = static_cast<std::uint8_t>(g.value_min);
  s_min_ = static_cast<std::uint8_t>(std::lround(255.0 * g.saturation_slope));
  internal::HueKernelParams& k = kernel_;
  k.balance = true;
  k.gain_q7 = g.gain_q7;
  k.saturation = internal::SaturationTest::kLine;
  k.line_a = static_cast<std::int16_t>(std::min(32767L, std::lround(32768.0 * g.saturation_slope)));
  k.line_b = static_cast<std::int16_t>(std::lround(128.0 * g.chroma_floor_dn));
  k.grey_line_a = static_cast<std::int16_t>(std::min(32767L, std::lround(32768.0 * g.grey_slope)));
  k.grey_bits = g.grey_bits;
  k.s_min = s_min_;
  k.v_min = v_min_;
}

void HueMasker::ComputeStereo(const cv::Mat& left_bgr, const cv::Mat& right_bgr, StereoCodes* codes) {
  const cv::Mat images[2] = {left_bgr, right_bgr};
  Adapt(images, 2);
  Compute(left_bgr, &codes->code[0]);
  Compute(right_bgr, &codes->code[1]);
}

void HueMasker::Compute(const cv::Mat& bgr, CodeImage* codes) {
  STEREODOCK_CHECK(bgr.type() == CV_8UC3);
  codes->create(bgr.size(), CV_8UC1);
  internal::CodeRows(kernel_, bgr.data, bgr.step, codes->data, codes->step, bgr.rows, bgr.cols);
}

cv::Mat SphereMask(const CodeImage& codes, int index) {
  cv::Mat mask;
  cv::Mat bit = codes & cv::Scalar(1u << index);
  cv::compare(bit, 0, mask, cv::CMP_GT);
  return mask;
}

}  // namespace stereodock::vision
