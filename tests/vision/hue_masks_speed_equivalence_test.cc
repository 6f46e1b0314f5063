// HueMasker::Compute computes OpenCV's 8-bit HSV_FULL itself, fused with the table lookup,
// in one kernel written for every SIMD target (vision/hue_kernel.h, common/simd.h). Its
// contract, code = hue_table()[H] & (S >= s_min && V >= v_min) with H, S, V from
// cv::cvtColor(COLOR_BGR2HSV_FULL), is checked here on every one of the 2^24 BGR colours on
// every target this build and CPU have (simd::ScopedTarget; the scalar target is the kernel's
// reference), with row tails on the default target, for markers whose hue windows,
// wrap-around and gates differ. tests/common/simd_equivalence_test.cc compares the targets
// with the reference byte for byte on random parameters.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "stereodock/common/simd.h"
#include "stereodock/vision/hue_masks.h"

namespace stereodock::vision {
namespace {

// All 2^24 colours in row-major order, `width` pixels per row; the last row is padded
// with colour 0.
cv::Mat AllColours(int width) {
  const long n = 1L << 24;
  const int rows = static_cast<int>((n + width - 1) / width);
  cv::Mat im(rows, width, CV_8UC3, cv::Scalar(0, 0, 0));
  for (long c = 0; c < n; ++c) {
    std::uint8_t* p = im.ptr<std::uint8_t>(static_cast<int>(c / width)) + 3 * (c % width);
    p[0] = static_cast<std::uint8_t>(c & 255);          // b
    p[1] = static_cast<std::uint8_t>((c >> 8) & 255);   // g
    p[2] = static_cast<std::uint8_t>((c >> 16) & 255);  // r
  }
  return im;
}

// The contract, from OpenCV's conversion.
cv::Mat ExpectedCodes(const HueMasker& masker, const cv::Mat& hsv) {
  cv::Mat out(hsv.size(), CV_8UC1);
  const auto& table = masker.hue_table();
  for (int y = 0; y < hsv.rows; ++y) {
    const std::uint8_t* p = hsv.ptr<std::uint8_t>(y);
    std::uint8_t* o = out.ptr<std::uint8_t>(y);
    for (int x = 0; x < hsv.cols; ++x) {
      const bool gate =
          p[3 * x + 1] >= masker.saturation_min_u8() && p[3 * x + 2] >= masker.value_min_u8();
      o[x] = gate ? table[p[3 * x]] : 0;
    }
  }
  return out;
}

marker::MarkerModel Marker(double s_min, double v_min, std::vector<std::pair<double, double>> hues) {
  marker::MarkerModel m = marker::MarkerModel::Default();
  m.saturation_min = s_min;
  m.value_min = v_min;
  m.spheres.resize(hues.size(), m.spheres[0]);
  for (std::size_t i = 0; i < hues.size(); ++i) {
    // (Fixed names: GCC 12 warns falsely, -Wrestrict, on "s" + std::to_string(i) at -O3.)
    static const char* const kNames[] = {"s0", "s1", "s2", "s3", "s4", "s5", "s6", "s7"};
    m.spheres[i].name = kNames[i];
    m.spheres[i].hue_deg = hues[i].first;
    m.spheres[i].hue_tol_deg = hues[i].second;
    m.spheres[i].center_M = geometry::Vec3(0.0, 0.1 * i, 0.0);
  }
  return m;
}

// Markers exercising the gates at their extremes and tables with wrap-around, overlapping
// windows (entries with several bits), a window covering every hue, and 8 spheres.
std::vector<marker::MarkerModel> Markers() {
  std::vector<marker::MarkerModel> out = {marker::MarkerModel::Default()};
  const std::vector<std::pair<double, double>> rgb = {{0, 20}, {120, 25}, {240, 25}};
  // S gates: none (0), a verified line (1, 89 = 0.35, 254, 255), float reciprocals (9 and
  // 128, whose decisions no such line reproduces).
  for (double s : {0.0, 1.0 / 255, 9.0 / 255, 0.5, 254.0 / 255, 1.0})
    out.push_back(Marker(s, 0.15, rgb));
  for (double v : {0.0, 1.0 / 255, 1.0}) out.push_back(Marker(0.35, v, rgb));
  out.push_back(Marker(0.0, 0.0, {{350, 30}, {10, 40}, {180, 180}}));
  out.push_back(Marker(0.2, 0.1, {{0, 22.5}, {45, 22.5}, {90, 22.5}, {135, 22.5}, {180, 22.5},
                                  {225, 22.5}, {270, 22.5}, {315, 10}}));
  out.push_back(Marker(0.6, 0.3, {{359, 0.5}, {200, 0.1}}));
  return out;
}

// (row width, SIMD target name or "default"): the width decides how many pixels a row's
// tail has; the target is forced for the test (simd::ScopedTarget), "default" keeps the
// process's (the best available, or STEREODOCK_SIMD's).
class HueMasksSpeedEquivalenceTest : public ::testing::TestWithParam<std::tuple<int, std::string>> {
 protected:
  void SetUp() override {
    const std::string& name = std::get<1>(GetParam());
    if (name == "default") return;
    simd::Target t;
    ASSERT_TRUE(simd::ParseTarget(name, &t)) << name;
    if (!simd::IsAvailable(t)) GTEST_SKIP() << "SIMD target " << name << " not available on this build and CPU";
    scoped_.emplace(t);
  }
  void TearDown() override { scoped_.reset(); }
  int Width() const { return std::get<0>(GetParam()); }

 private:
  std::optional<simd::ScopedTarget> scoped_;
};

TEST_P(HueMasksSpeedEquivalenceTest, EveryColourMatchesCvtColor) {
  const cv::Mat bgr = AllColours(Width());
  cv::Mat hsv;
  cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV_FULL);
  for (const marker::MarkerModel& m : Markers()) {
    HueMasker masker(m);
    cv::Mat codes;
    masker.Compute(bgr, &codes);
    const cv::Mat expected = ExpectedCodes(masker, hsv);
    ASSERT_EQ(codes.size(), expected.size());
    const int mismatches = cv::countNonZero(codes != expected);
    EXPECT_EQ(mismatches, 0) << "s_min " << int(masker.saturation_min_u8()) << " v_min "
                             << int(masker.value_min_u8()) << " spheres " << m.size() << " target "
                             << simd::TargetName(simd::ActiveTarget());
  }
}

// Adapted gates (docs/colour.md): each channel white-balanced, min(255, (x · gain + 64) >> 7),
// then OpenCV's hue of the balanced colour, and d >= floor((a V + 256 b) / 2^15) on the
// balanced d = max - min, V = max, with the grey line for the spheres in grey_bits.
cv::Mat ExpectedAdaptedCodes(const HueMasker& masker, const cv::Mat& bgr) {
  const FrameGates& g = masker.gates();
  cv::Mat balanced(bgr.size(), CV_8UC3);
  for (int y = 0; y < bgr.rows; ++y)
    for (int x = 0; x < bgr.cols * 3; ++x)
      balanced.ptr<std::uint8_t>(y)[x] = static_cast<std::uint8_t>(
          std::min(255, (bgr.ptr<std::uint8_t>(y)[x] * g.gain_q7[x % 3] + 64) >> 7));
  cv::Mat hsv;
  cv::cvtColor(balanced, hsv, cv::COLOR_BGR2HSV_FULL);
  const int a = static_cast<int>(std::min(32767L, std::lround(32768.0 * g.saturation_slope)));
  const int a_grey = static_cast<int>(std::min(32767L, std::lround(32768.0 * g.grey_slope)));
  const int b = static_cast<int>(std::lround(128.0 * g.chroma_floor_dn));
  cv::Mat out(bgr.size(), CV_8UC1);
  const auto& table = masker.hue_table();
  for (int y = 0; y < bgr.rows; ++y) {
    const std::uint8_t* p = balanced.ptr<std::uint8_t>(y);
    const std::uint8_t* h = hsv.ptr<std::uint8_t>(y);
    std::uint8_t* o = out.ptr<std::uint8_t>(y);
    for (int x = 0; x < bgr.cols; ++x) {
      const int v = std::max({p[3 * x], p[3 * x + 1], p[3 * x + 2]});
      const int d = v - std::min({p[3 * x], p[3 * x + 1], p[3 * x + 2]});
      const bool ok = d >= (a * v + 256 * b) >> 15, ok_grey = d >= (a_grey * v + 256 * b) >> 15;
      const int pass = (ok ? ~g.grey_bits : 0) | (ok_grey ? g.grey_bits : 0);
      o[x] = v >= g.value_min ? static_cast<std::uint8_t>(table[h[3 * x]] & pass) : 0;
    }
  }
  return out;
}

TEST_P(HueMasksSpeedEquivalenceTest, EveryColourMatchesTheAdaptedContract) {
  const cv::Mat bgr = AllColours(Width());
  HueMasker masker(marker::MarkerModel::Default());
  // Gains below, at and above 1 (up to the largest, 255/128), shallow and steep lines, one
  // or two grey spheres.
  std::vector<FrameGates> settings(3);
  settings[0].gain_q7 = {121, 124, 147};
  settings[0].saturation_slope = 0.06;
  settings[0].grey_slope = 0.11;
  settings[0].grey_bits = 0b001;
  settings[0].chroma_floor_dn = 6.0;
  settings[0].value_min = 31;
  settings[1].gain_q7 = {128, 128, 128};
  settings[1].saturation_slope = 0.35;
  settings[1].grey_slope = 0.35;
  settings[1].chroma_floor_dn = 0.0;
  settings[1].value_min = 38;
  settings[2].gain_q7 = {255, 1, 200};
  settings[2].saturation_slope = 0.0;
  settings[2].grey_slope = 0.9;
  settings[2].grey_bits = 0b110;
  settings[2].chroma_floor_dn = 255.0;
  settings[2].value_min = 0;
  for (const FrameGates& g : settings) {
    masker.UseGates(g);
    cv::Mat codes;
    masker.Compute(bgr, &codes);
    const cv::Mat expected = ExpectedAdaptedCodes(masker, bgr);
    EXPECT_EQ(cv::countNonZero(codes != expected), 0)
        << "gains " << g.gain_q7[0] << "," << g.gain_q7[1] << "," << g.gain_q7[2] << " slope " << g.saturation_slope
        << " target " << simd::TargetName(simd::ActiveTarget());
  }
  // UseFixedGates restores the fixed contract exactly.
  masker.UseFixedGates();
  cv::Mat codes, hsv;
  masker.Compute(bgr, &codes);
  cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV_FULL);
  EXPECT_EQ(cv::countNonZero(codes != ExpectedCodes(masker, hsv)), 0);
}

// "4096avx2", "4093default" etc. (Appending: GCC 12 warns falsely, -Wrestrict, on "W" + std::to_string.)
std::string ParamName(const ::testing::TestParamInfo<std::tuple<int, std::string>>& param_info) {
  std::string name = std::to_string(std::get<0>(param_info.param));
  name += std::get<1>(param_info.param);
  return name;
}

// 4096: whole vectors on every target (the scalar target: the kernel's reference); 15 and
// 4093 (tails of 15, 13, 29 or 61 pixels on 16-, 32- and 64-byte vectors) on the default.
INSTANTIATE_TEST_SUITE_P(Widths, HueMasksSpeedEquivalenceTest,
                         ::testing::Values(std::make_tuple(4096, "avx512"), std::make_tuple(4096, "avx2"),
                                           std::make_tuple(4096, "sse4"), std::make_tuple(4096, "ssse3"),
                                           std::make_tuple(4096, "neon"), std::make_tuple(4096, "scalar"),
                                           std::make_tuple(15, "default"), std::make_tuple(4093, "default")),
                         ParamName);

// Every target gives the scalar target's codes on random images of every width 1..200 (every
// split into vectors and a tail), in views at odd offsets, with the fixed gates of several
// markers and with random adapted gates.
TEST(HueMasksSpeedTest, EveryTargetAgreesWithTheReferenceOnEveryWidth) {
  std::mt19937 rng(12345);
  cv::Mat big(9, 3 + 200 + 5, CV_8UC3);
  cv::randu(big, 0, 256);
  std::vector<HueMasker> maskers;
  for (const marker::MarkerModel& m : Markers()) maskers.emplace_back(m);
  for (int t = 0; t < 6; ++t) {
    HueMasker adapted(marker::MarkerModel::Default());
    FrameGates g;
    for (int c = 0; c < 3; ++c) g.gain_q7[c] = std::uniform_int_distribution<int>(1, 255)(rng);
    g.saturation_slope = std::uniform_real_distribution<double>(0.0, 0.9)(rng);
    g.grey_slope = std::uniform_real_distribution<double>(0.0, 0.9)(rng);
    g.grey_bits = static_cast<std::uint8_t>(std::uniform_int_distribution<int>(0, 7)(rng));
    g.chroma_floor_dn = std::uniform_real_distribution<double>(0.0, 40.0)(rng);
    g.value_min = std::uniform_int_distribution<int>(0, 80)(rng);
    adapted.UseGates(g);
    maskers.push_back(adapted);
  }
  for (HueMasker& masker : maskers) {
    for (int width = 1; width <= 200; ++width) {
      const cv::Mat view = big(cv::Rect(3, 1, width, 7));
      cv::Mat want;
      {
        simd::ScopedTarget scalar(simd::Target::kScalar);
        masker.Compute(view, &want);
      }
      for (const simd::Target t : simd::AvailableTargets()) {
        simd::ScopedTarget scoped(t);
        cv::Mat got;
        masker.Compute(view, &got);
        ASSERT_EQ(cv::countNonZero(got != want), 0)
            << "width " << width << " adapted " << masker.gates().adapted << " target " << simd::TargetName(t);
      }
    }
  }
}

TEST(HueMasksSpeedTest, ViewsIntoLargerImagesAndOddSizes) {
  HueMasker masker(marker::MarkerModel::Default());
  cv::Mat big(53, 211, CV_8UC3);
  cv::randu(big, 0, 256);
  for (const cv::Rect roi : {cv::Rect(0, 0, 211, 53), cv::Rect(3, 1, 17, 5), cv::Rect(7, 9, 1, 1),
                             cv::Rect(5, 2, 200, 50), cv::Rect(0, 0, 16, 1)}) {
    const cv::Mat view = big(roi);
    cv::Mat hsv, codes;
    cv::cvtColor(view, hsv, cv::COLOR_BGR2HSV_FULL);
    masker.Compute(view, &codes);
    EXPECT_EQ(cv::countNonZero(codes != ExpectedCodes(masker, hsv)), 0) << roi;
  }
  cv::Mat empty(0, 0, CV_8UC3), codes;
  masker.Compute(empty, &codes);
  EXPECT_TRUE(codes.empty());
}

}  // namespace
}  // namespace stereodock::vision
