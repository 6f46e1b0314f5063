// Camera response (render/camera_response.h): the tone curves keep black and white, put
// mid-grey where their formulas say, gains act on the linear signal before the curve, and
// the identity response leaves an image alone.
#include "stereodock/render/camera_response.h"

#include <gtest/gtest.h>

#include <random>

namespace stereodock::render {
namespace {

TEST(CameraResponseTest, CurvesKeepBlackAndWhiteAndAreMonotone) {
  for (ToneCurve c : {ToneCurve::kLinear, ToneCurve::kSrgb, ToneCurve::kGamma}) {
    for (double g : {1.8, 2.2, 2.6}) {
      CameraResponse r;
      r.curve = c;
      r.gamma = g;
      const auto t = ResponseTable(r);
      for (int ch = 0; ch < 3; ++ch) {
        EXPECT_EQ(t[ch][0], 0) << ToneCurveName(c);
        EXPECT_EQ(t[ch][255], 255) << ToneCurveName(c);
        for (int v = 1; v < 256; ++v) ASSERT_GE(t[ch][v], t[ch][v - 1]) << ToneCurveName(c) << " " << v;
        if (c != ToneCurve::kLinear) {  // encoding brightens (near white by less than the rounding)
          for (int v = 1; v < 200; ++v) ASSERT_GT(t[ch][v], v) << ToneCurveName(c) << " " << v;
        }
      }
    }
  }
}

TEST(CameraResponseTest, MidGreyLandsWhereTheFormulasSay) {
  CameraResponse r;
  r.curve = ToneCurve::kGamma;
  r.gamma = 2.0;
  // 255 sqrt(64/255) = 127.75.
  EXPECT_EQ(ResponseTable(r)[1][64], 128);
  r.gamma = 2.2;
  // 18 % grey: 46/255 = 0.1804, 0.1804^(1/2.2) = exp(ln 0.1804 / 2.2) = exp(-0.7785) = 0.4591: 117.07.
  EXPECT_EQ(ResponseTable(r)[0][46], 117);
  r.curve = ToneCurve::kSrgb;
  // IEC 61966-2-1: 1/255 = 0.00392 is above the knee (0.0031308): 1.055 · 0.00392^(1/2.4) - 0.055
  // = 0.04985: 12.7. 128/255 = 0.50196: 1.055 · 0.75038 - 0.055 = 0.73665: 187.85.
  EXPECT_EQ(ResponseTable(r)[2][1], 13);
  EXPECT_EQ(ResponseTable(r)[2][128], 188);
  // The knee: 12.92 · 0.0031308 = 0.040450 and 1.055 · 0.0031308^(1/2.4) - 0.055 agree.
  EXPECT_NEAR(EncodeTone(ToneCurve::kSrgb, 0, 0.0031308), EncodeTone(ToneCurve::kSrgb, 0, 0.0031309), 2e-6);  // slope 12.92
}

TEST(CameraResponseTest, GainsScaleTheLinearSignalBeforeTheCurve) {
  CameraResponse r;
  r.gain_bgr = {0.5, 1.0, 1.7};
  const auto t = ResponseTable(r);
  for (int v = 0; v < 256; ++v) {
    EXPECT_EQ(t[0][v], std::lround(0.5 * v)) << v;
    EXPECT_EQ(t[1][v], v);
    EXPECT_EQ(t[2][v], std::min(255L, std::lround(1.7 * v))) << v;
  }
  r.curve = ToneCurve::kGamma;
  r.gamma = 2.2;
  const auto tg = ResponseTable(r);
  EXPECT_EQ(tg[0][200], std::lround(255.0 * std::pow(100.0 / 255.0, 1.0 / 2.2)));  // gain first, then the curve
  const cv::Vec3d w = WarmerGains(0.1);
  EXPECT_DOUBLE_EQ(w[0], 0.9);
  EXPECT_DOUBLE_EQ(w[1], 1.0);
  EXPECT_DOUBLE_EQ(w[2], 1.1);
}

TEST(CameraResponseTest, ApplyUsesTheTablePerChannelAndIdentityLeavesTheImage) {
  cv::Mat img(37, 53, CV_8UC3);
  std::mt19937_64 rng(2);
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x)
      img.at<cv::Vec3b>(y, x) = cv::Vec3b(rng() & 255, rng() & 255, rng() & 255);
  cv::Mat same = img.clone();
  ApplyCameraResponse(CameraResponse{}, &same);
  EXPECT_EQ(cv::norm(same, img, cv::NORM_INF), 0.0);
  CameraResponse r;
  r.curve = ToneCurve::kSrgb;
  r.gain_bgr = WarmerGains(0.2);
  EXPECT_FALSE(r.IsIdentity());
  const auto t = ResponseTable(r);
  cv::Mat out = img.clone();
  ApplyCameraResponse(r, &out);
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x)
      for (int c = 0; c < 3; ++c) ASSERT_EQ(out.at<cv::Vec3b>(y, x)[c], t[c][img.at<cv::Vec3b>(y, x)[c]]);
}

TEST(CameraResponseTest, InvalidResponsesAreRejected) {
  CameraResponse r;
  std::string why;
  EXPECT_TRUE(r.IsValid(&why));
  r.curve = ToneCurve::kGamma;
  r.gamma = 0.0;
  EXPECT_FALSE(r.IsValid(&why));
  EXPECT_NE(why.find("gamma"), std::string::npos);
  r = CameraResponse{};
  r.gain_bgr[1] = NAN;
  EXPECT_FALSE(r.IsValid(&why));
  EXPECT_NE(why.find("gain"), std::string::npos);
}

}  // namespace
}  // namespace stereodock::render
