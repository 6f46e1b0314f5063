// Colour-code masks: pure colours, hue wrap-around at 360°, saturation and value gates, and
// agreement with an exact double-precision HSV classification over many random colours.
#include "stereodock/vision/hue_masks.h"

#include <random>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

namespace stereodock::vision {
namespace {

std::uint8_t CodeOf(HueMasker& masker, int b, int g, int r) {
  cv::Mat px(1, 1, CV_8UC3, cv::Scalar(b, g, r)), code;
  masker.Compute(px, &code);
  return code.at<std::uint8_t>(0, 0);
}

struct Hsv {
  double h_deg, s, v;
};
Hsv ExactHsv(int b, int g, int r) {
  const double R = r / 255.0, G = g / 255.0, B = b / 255.0;
  const double mx = std::max({R, G, B}), mn = std::min({R, G, B}), d = mx - mn;
  double h = 0.0;
  if (d > 0) {
    if (mx == R) h = 60.0 * std::fmod((G - B) / d + 6.0, 6.0);
    else if (mx == G) h = 60.0 * ((B - R) / d + 2.0);
    else h = 60.0 * ((R - G) / d + 4.0);
  }
  return {h, mx > 0 ? d / mx : 0.0, mx};
}

TEST(HueMasksTest, PureColoursSetTheirSphereBit) {
  HueMasker masker(marker::MarkerModel::Default());
  EXPECT_EQ(CodeOf(masker, 30, 30, 200), 0b001);   // red
  EXPECT_EQ(CodeOf(masker, 30, 200, 30), 0b010);   // green
  EXPECT_EQ(CodeOf(masker, 200, 30, 30), 0b100);   // blue
  EXPECT_EQ(CodeOf(masker, 110, 95, 40), 0);       // water (hue ~193°)
}

TEST(HueMasksTest, HueWindowWrapsAroundZero) {
  HueMasker masker(marker::MarkerModel::Default());  // red: 0 ± 20°
  // hue 350° (r high, b a bit above g) and hue 10° both red; hue 30° is not.
  EXPECT_EQ(CodeOf(masker, 70, 30, 240), 0b001);   // ~350°
  EXPECT_EQ(CodeOf(masker, 30, 70, 240), 0b001);   // ~10°
  EXPECT_EQ(CodeOf(masker, 30, 135, 240), 0);      // ~30°
}

TEST(HueMasksTest, SaturationAndValueGatesRejectGreyAndDark) {
  HueMasker masker(marker::MarkerModel::Default());  // s >= 0.35, v >= 0.15
  EXPECT_EQ(CodeOf(masker, 150, 150, 200), 0);      // s = 0.25: greyish red
  EXPECT_EQ(CodeOf(masker, 5, 5, 30), 0);           // v = 0.12: too dark
  EXPECT_EQ(CodeOf(masker, 10, 10, 60), 0b001);     // v = 0.24, s = 0.83
}

TEST(HueMasksTest, AgreesWithExactHsvAwayFromBoundaries) {
  const auto marker = marker::MarkerModel::Default();
  HueMasker masker(marker);
  std::mt19937_64 rng(8);
  std::uniform_int_distribution<int> c(0, 255);
  cv::Mat img(200, 200, CV_8UC3), code;
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) img.at<cv::Vec3b>(y, x) = cv::Vec3b(c(rng), c(rng), c(rng));
  masker.Compute(img, &code);
  int compared = 0;
  for (int y = 0; y < img.rows; ++y) {
    for (int x = 0; x < img.cols; ++x) {
      const cv::Vec3b p = img.at<cv::Vec3b>(y, x);
      const Hsv hsv = ExactHsv(p[0], p[1], p[2]);
      // Skip colours within one quantisation step of a gate or a hue window edge.
      if (std::abs(hsv.s - marker.saturation_min) < 2.0 / 255 ||
          std::abs(hsv.v - marker.value_min) < 2.0 / 255)
        continue;
      bool near_edge = false;
      std::uint8_t expected = 0;
      for (int i = 0; i < marker.size(); ++i) {
        const double d = HueDistanceDeg(hsv.h_deg, marker.spheres[i].hue_deg);
        near_edge |= std::abs(d - marker.spheres[i].hue_tol_deg) < 1.5;
        if (d <= marker.spheres[i].hue_tol_deg && hsv.s >= marker.saturation_min &&
            hsv.v >= marker.value_min)
          expected |= static_cast<std::uint8_t>(1u << i);
      }
      if (near_edge) continue;
      ++compared;
      ASSERT_EQ(code.at<std::uint8_t>(y, x), expected)
          << "bgr " << int(p[0]) << "," << int(p[1]) << "," << int(p[2]) << " hue " << hsv.h_deg;
    }
  }
  EXPECT_GT(compared, 30000);
}

TEST(HueMasksTest, HueTableCoversEachWindow) {
  const auto marker = marker::MarkerModel::Default();
  HueMasker masker(marker);
  for (int i = 0; i < marker.size(); ++i) {
    int bins = 0;
    for (auto e : masker.hue_table()) bins += (e >> i) & 1;
    // window of 2·tol degrees at 256/360 bins per degree, ±1 bin
    const double expected = 2 * marker.spheres[i].hue_tol_deg * 256.0 / 360.0;
    EXPECT_NEAR(bins, expected, 1.5) << marker.spheres[i].name;
  }
}

TEST(HueMasksTest, SphereMaskExtractsOneBit) {
  cv::Mat code(2, 2, CV_8UC1);
  code.at<std::uint8_t>(0, 0) = 0b101;
  code.at<std::uint8_t>(0, 1) = 0b010;
  code.at<std::uint8_t>(1, 0) = 0;
  code.at<std::uint8_t>(1, 1) = 0b100;
  const cv::Mat m2 = SphereMask(code, 2);
  EXPECT_EQ(m2.at<std::uint8_t>(0, 0), 255);
  EXPECT_EQ(m2.at<std::uint8_t>(0, 1), 0);
  EXPECT_EQ(m2.at<std::uint8_t>(1, 1), 255);
}

// Adapt (docs/colour.md) on a frame of milky-cyan water with a faint red, green and blue patch:
// the water turns grey, the patches keep their hue and pass the adapted gates (the fixed
// saturation gate rejects all three), a grey surface in the water stays out of every mask.
TEST(HueMasksTest, AdaptWhiteBalancesTheWaterAndKeepsFaintSpheres) {
  cv::Mat im(120, 160, CV_8UC3, cv::Scalar(126, 126, 108));  // τ = 1 water colour (B G R)
  im(cv::Rect(10, 10, 20, 20)).setTo(cv::Scalar(111, 113, 132));  // faint red, S 0.16
  im(cv::Rect(50, 10, 20, 20)).setTo(cv::Scalar(118, 140, 104));  // faint green
  im(cv::Rect(90, 10, 20, 20)).setTo(cv::Scalar(142, 112, 104));   // faint blue
  // A light grey surface (150 DN) half veiled by the water: (150 + water) / 2.
  im(cv::Rect(10, 60, 20, 20)).setTo(cv::Scalar(138, 138, 129));
  HueMasker masker(marker::MarkerModel::Default(), MaskOptions{});
  cv::Mat fixed_codes;
  masker.Compute(im, &fixed_codes);
  EXPECT_EQ(cv::countNonZero(fixed_codes), 0);
  StereoCodes codes;
  masker.ComputeStereo(im, im, &codes);
  const FrameGates& g = masker.gates();
  EXPECT_TRUE(g.adapted);
  EXPECT_NEAR(g.water_bgr[0], 126, 0.5);
  EXPECT_NEAR(g.water_bgr[2], 108, 0.5);
  // The balanced water is nearly grey: red gain above blue and green.
  EXPECT_GT(g.gain_q7[2], g.gain_q7[0]);
  EXPECT_GT(g.gain_q7[2], g.gain_q7[1]);
  // A grey surface turns reddish under that balance: the red window takes the steeper line.
  EXPECT_EQ(g.grey_bits, 0b001);
  EXPECT_GE(g.grey_slope, g.saturation_slope);
  for (int c = 0; c < 2; ++c) {
    EXPECT_EQ(codes.code[c].at<std::uint8_t>(20, 20), 0b001);
    EXPECT_EQ(codes.code[c].at<std::uint8_t>(20, 60), 0b010);
    EXPECT_EQ(codes.code[c].at<std::uint8_t>(20, 100), 0b100);
    EXPECT_EQ(codes.code[c].at<std::uint8_t>(70, 20), 0);   // grey
    EXPECT_EQ(codes.code[c].at<std::uint8_t>(100, 100), 0); // water
  }
  masker.UseFixedGates();
  EXPECT_FALSE(masker.gates().adapted);
  cv::Mat again;
  masker.Compute(im, &again);
  EXPECT_EQ(cv::countNonZero(again), 0);
}

// A neutral grey surface with no water in front (a backing plate, docs/colour.md "Grey
// surfaces") takes the balance's full tint. Over many seeded scenes (water colour, plate grey
// level and size, sphere colour and size, noise): a plate larger than the area bound stays out
// of every mask while a red sphere on it stays in; with the rule off the plate turns red, and
// a plate smaller than the bound leaves the lenient line in force.
TEST(HueMasksTest, AGreySurfaceLargerThanASphereIsNotTakenForTheGreyHueColour) {
  std::mt19937_64 rng(20261224);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int plates_red_without_rule = 0;
  const int scenes = 60;
  for (int k = 0; k < scenes; ++k) {
    // Pale cyan pool water, as in clear water with tiles behind.
    const double wb = 160 + 40 * u(rng), wg = wb - 5 - 10 * u(rng), wr = wb - 30 - 20 * u(rng);
    cv::Mat im(240, 320, CV_8UC3, cv::Scalar(wb, wg, wr));
    const int grey = static_cast<int>(70 + 90 * u(rng));
    const int pw = static_cast<int>(120 + 80 * u(rng)), ph = static_cast<int>(90 + 60 * u(rng));
    const cv::Rect plate(20, 20, pw, ph);
    im(plate).setTo(cv::Scalar(grey, grey, grey));
    const int r = static_cast<int>(5 + 10 * u(rng));
    const cv::Point centre(20 + pw / 2, 20 + ph / 2);
    const double v = 150 + 80 * u(rng), sat = 0.5 + 0.4 * u(rng);
    cv::circle(im, centre, r, cv::Scalar(v * (1 - sat), v * (1 - sat), v), cv::FILLED);
    cv::Mat noise(im.size(), CV_16SC3);
    cv::randn(noise, 0, 2.0 * u(rng));
    cv::Mat im16;
    im.convertTo(im16, CV_16SC3);
    im16 += noise;
    im16.convertTo(im, CV_8UC3);
    auto red_on_plate = [&](const StereoCodes& codes) {
      cv::Mat m = SphereMask(codes.code[0], 0)(plate).clone();
      cv::circle(m, centre - plate.tl(), r + 3, cv::Scalar(0), cv::FILLED);
      return cv::countNonZero(m) / static_cast<double>(plate.area());
    };
    MaskOptions o;
    HueMasker masker(marker::MarkerModel::Default(), o);
    StereoCodes codes;
    masker.ComputeStereo(im, im, &codes);
    ASSERT_EQ(masker.gates().grey_bits, 0b001) << k;
    EXPECT_TRUE(masker.gates().grey_surface) << k;
    EXPECT_LT(red_on_plate(codes), 0.01) << "scene " << k << " grey " << grey;
    EXPECT_EQ(codes.code[0].at<std::uint8_t>(centre), 0b001) << k;
    o.grey_surface_area_fraction = 1.0;  // the rule off: the lenient line alone
    HueMasker lenient(marker::MarkerModel::Default(), o);
    lenient.ComputeStereo(im, im, &codes);
    EXPECT_FALSE(lenient.gates().grey_surface);
    plates_red_without_rule += red_on_plate(codes) > 0.5;
    o.grey_surface_area_fraction = 1.5 * plate.area() / static_cast<double>(im.total());
    HueMasker small_plate(marker::MarkerModel::Default(), o);
    small_plate.ComputeStereo(im, im, &codes);
    EXPECT_FALSE(small_plate.gates().grey_surface) << k;
    EXPECT_NEAR(small_plate.gates().grey_like_fraction, masker.gates().grey_like_fraction, 1e-12);
  }
  // What the rule is for: without it most of these plates turn red.
  EXPECT_GT(plates_red_without_rule, scenes / 2);
}

TEST(HueMasksTest, AdaptIsANoOpWithFixedMasks) {
  MaskOptions o;
  o.adaptive = false;
  HueMasker masker(marker::MarkerModel::Default(), o);
  cv::Mat im(40, 40, CV_8UC3, cv::Scalar(126, 126, 108));
  im(cv::Rect(5, 5, 10, 10)).setTo(cv::Scalar(111, 113, 132));
  StereoCodes codes;
  masker.ComputeStereo(im, im, &codes);
  EXPECT_FALSE(masker.gates().adapted);
  EXPECT_EQ(cv::countNonZero(codes.code[0]), 0);
}

TEST(HueMasksTest, MaskOptionsValidation) {
  std::string why;
  EXPECT_TRUE(MaskOptions{}.IsValid(&why)) << why;
  MaskOptions o;
  o.max_gain = 2.5;  // gains must stay below 2 (16-bit products)
  EXPECT_FALSE(o.IsValid(&why));
  o = MaskOptions{};
  o.stats_step_px = 0;
  EXPECT_FALSE(o.IsValid(&why));
  o = MaskOptions{};
  o.white_balance_strength = -0.1;
  EXPECT_FALSE(o.IsValid(&why));
}

TEST(HueMasksTest, HueDistanceWraps) {
  EXPECT_DOUBLE_EQ(HueDistanceDeg(350, 10), 20);
  EXPECT_DOUBLE_EQ(HueDistanceDeg(0, 180), 180);
  EXPECT_DOUBLE_EQ(HueDistanceDeg(360, 0), 0);
}

}  // namespace
}  // namespace stereodock::vision
