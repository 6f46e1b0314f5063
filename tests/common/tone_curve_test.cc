// Tone curves (common/tone_curve.h): decoding inverts encoding, the decoding table, the parser.
#include "stereodock/common/tone_curve.h"

#include <gtest/gtest.h>

#include <random>

namespace stereodock {
namespace {

TEST(ToneCurveTest, DecodingInvertsEncodingOnEveryCurve) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0), g(0.4, 4.0);
  for (int k = 0; k < 2000; ++k) {
    const double x = u(rng), gamma = g(rng);
    for (ToneCurve c : {ToneCurve::kLinear, ToneCurve::kSrgb, ToneCurve::kGamma})
      EXPECT_NEAR(DecodeTone(c, gamma, EncodeTone(c, gamma, x)), x, 1e-12) << ToneCurveName(c) << " " << x;
  }
  // Encoding brightens the mid-tones: the linear mean of black and white encodes above half.
  EXPECT_GT(EncodeTone(ToneCurve::kSrgb, 2.2, 0.5), 0.7);
  EXPECT_NEAR(EncodeTone(ToneCurve::kGamma, 2.0, 0.25), 0.5, 1e-12);
}

TEST(ToneCurveTest, TheDecodingTableIsMonotoneAndKeepsTheEnds) {
  for (const char* text : {"linear", "srgb", "gamma", "gamma:0.5", "gamma:3"}) {
    const auto r = ParseToneResponse(text);
    ASSERT_TRUE(r.has_value()) << text;
    const LinearizingTable t = LinearizingTableOf(*r);
    EXPECT_EQ(t[0], 0.0f) << text;
    EXPECT_NEAR(t[255], 255.0f, 1e-4) << text;
    for (int v = 1; v < 256; ++v) EXPECT_GT(t[v], t[v - 1]) << text << " at " << v;
  }
  const LinearizingTable lin = LinearizingTableOf(ToneResponse{});
  for (int v = 0; v < 256; ++v) EXPECT_EQ(lin[v], static_cast<float>(v));
}

TEST(ToneCurveTest, TheParserReadsTheNamesAndAGammaAndRejectsTheRest) {
  EXPECT_EQ(ParseToneResponse("srgb")->curve, ToneCurve::kSrgb);
  EXPECT_EQ(ParseToneResponse("linear")->curve, ToneCurve::kLinear);
  EXPECT_DOUBLE_EQ(ParseToneResponse("gamma")->gamma, 2.2);
  EXPECT_DOUBLE_EQ(ParseToneResponse("gamma:1.8")->gamma, 1.8);
  EXPECT_EQ(ParseToneResponse("gamma:1.8")->ToString(), "gamma 1.8");
  for (const char* bad : {"", "sRGB", "gamma:", "gamma:0.1", "gamma:6", "gamma:2x", "gamma 2.2", "log"})
    EXPECT_FALSE(ParseToneResponse(bad).has_value()) << bad;
}

}  // namespace
}  // namespace stereodock
