// Frame guard: each camera fault is recognised, fresh frames pass.
#include "stereodock/estimation/frame_guard.h"

#include <random>

#include <gtest/gtest.h>

#include "stereodock/common/simd.h"

namespace stereodock::estimation {
namespace {

cv::Mat Noisy(int seed) {
  cv::Mat m(480, 640, CV_8UC3);
  cv::RNG rng(seed);
  rng.fill(m, cv::RNG::UNIFORM, 40, 120);
  return m;
}

TEST(FrameGuardTest, FreshFramesPass) {
  FrameGuard g;
  for (int k = 0; k < 10; ++k) EXPECT_EQ(g.Check(Noisy(2 * k), Noisy(2 * k + 1), k / 30.0), FrameCheck::kFresh);
}

TEST(FrameGuardTest, MissingImageIsDropped) {
  FrameGuard g;
  EXPECT_EQ(g.Check(cv::Mat(), Noisy(1), 0.0), FrameCheck::kDropped);
  EXPECT_EQ(g.Check(Noisy(1), cv::Mat(), 0.1), FrameCheck::kDropped);
}

TEST(FrameGuardTest, RepeatedImageOfOneCameraIsFrozen) {
  FrameGuard g;
  const cv::Mat frozen = Noisy(7);
  EXPECT_EQ(g.Check(frozen, Noisy(1), 0.0), FrameCheck::kFresh);
  EXPECT_EQ(g.Check(frozen.clone(), Noisy(2), 1 / 30.0), FrameCheck::kFrozen);
  EXPECT_EQ(g.Check(Noisy(3), Noisy(4), 2 / 30.0), FrameCheck::kFresh);
}

TEST(FrameGuardTest, BlackCameraIsRecognised) {
  FrameGuard g;
  EXPECT_EQ(g.Check(cv::Mat::zeros(480, 640, CV_8UC3), Noisy(1), 0.0), FrameCheck::kBlack);
  // ... also when the black frame repeats (identical bytes): black, not merely frozen
  EXPECT_EQ(g.Check(cv::Mat::zeros(480, 640, CV_8UC3), Noisy(2), 0.1), FrameCheck::kBlack);
}

TEST(FrameGuardTest, TimeThatDoesNotAdvanceIsStale) {
  FrameGuard g;
  EXPECT_EQ(g.Check(Noisy(1), Noisy(2), 1.0), FrameCheck::kFresh);
  EXPECT_EQ(g.Check(Noisy(3), Noisy(4), 1.0), FrameCheck::kStale);
  EXPECT_EQ(g.Check(Noisy(3), Noisy(4), NAN), FrameCheck::kStale);
}

TEST(FrameGuardTest, HashSeesASinglePixelChange) {
  cv::Mat a = Noisy(5), b = a.clone();
  b.at<cv::Vec3b>(479, 639)[2] ^= 1;
  EXPECT_NE(FrameGuard::Hash(a), FrameGuard::Hash(b));
}

// The digest is one function of the bytes whatever SIMD target computes it (common/simd.h):
// FNV-1a in eight interleaved 64-bit lanes over each row's 64-byte blocks, the row's tail into
// lane 0, the lanes folded at the end; the mean the byte mean. Written out plainly here and compared on widths with and without a tail and on a view.
std::uint64_t PlainDigest(const cv::Mat& m, double* mean) {
  constexpr std::uint64_t kPrime = 1099511628211ull;
  std::uint64_t h[8], total = 0;
  for (int k = 0; k < 8; ++k) h[k] = 1469598103934665603ull + 0x9e3779b97f4a7c15ull * k;
  const std::size_t row_bytes = m.cols * m.elemSize();
  for (int y = 0; y < m.rows; ++y) {
    const unsigned char* p = m.ptr<unsigned char>(y);
    std::size_t i = 0;
    for (; i + 64 <= row_bytes; i += 64)
      for (int k = 0; k < 8; ++k) {
        std::uint64_t w = 0;
        for (int b = 7; b >= 0; --b) w = (w << 8) | p[i + 8 * k + b];  // little-endian word
        h[k] = (h[k] ^ w) * kPrime;
      }
    for (; i < row_bytes; ++i) h[0] = (h[0] ^ p[i]) * kPrime;
    for (std::size_t j = 0; j < row_bytes; ++j) total += p[j];
  }
  std::uint64_t d = h[0];
  for (int k = 1; k < 8; ++k) d = (d ^ h[k]) * kPrime;
  *mean = static_cast<double>(total) / (static_cast<double>(row_bytes) * m.rows);
  return d;
}

TEST(FrameGuardTest, DigestIsThePlainEightLaneFnvOnEveryPath) {
  for (const simd::Target target : simd::AvailableTargets()) {
    SCOPED_TRACE(simd::TargetName(target));
    const simd::ScopedTarget scoped(target);
    for (const int width : {640, 641, 21, 7}) {
      cv::Mat a(13, width, CV_8UC3);
      cv::RNG(width + 1).fill(a, cv::RNG::UNIFORM, 0, 256);
      double mean = 0.0;
      const std::uint64_t want = PlainDigest(a, &mean);
      const FrameGuard::Digest got = FrameGuard::Digest8U(a);
      EXPECT_EQ(got.hash, want) << width;
      EXPECT_NEAR(got.mean, mean, 1e-9) << width;
    }
    cv::Mat big(20, 300, CV_8UC3);
    cv::RNG(9).fill(big, cv::RNG::UNIFORM, 0, 256);
    const cv::Mat view = big(cv::Rect(5, 3, 251, 11));
    double mean = 0.0;
    EXPECT_EQ(FrameGuard::Digest8U(view).hash, PlainDigest(view, &mean));
  }
}

TEST(FrameGuardTest, HashSeesAnySinglePixelChange) {
  // Property over random positions, channels and bits, in widths with and without a tail
  // after the 32-byte blocks.
  std::mt19937 rng(3);
  for (const int width : {640, 641, 7}) {
    cv::Mat a(37, width, CV_8UC3);
    cv::RNG(width).fill(a, cv::RNG::UNIFORM, 0, 256);
    const std::uint64_t ha = FrameGuard::Hash(a);
    for (int k = 0; k < 200; ++k) {
      cv::Mat b = a.clone();
      const int y = static_cast<int>(rng() % a.rows), x = static_cast<int>(rng() % a.cols);
      b.at<cv::Vec3b>(y, x)[rng() % 3] ^= static_cast<unsigned char>(1u << (rng() % 8));
      EXPECT_NE(FrameGuard::Hash(b), ha) << width << " " << y << " " << x;
    }
  }
}

TEST(FrameGuardTest, DigestMeanEqualsOpenCvMean) {
  for (const int width : {640, 641, 3, 333}) {
    for (const int hi : {1, 9, 256}) {
      cv::Mat m(29, width, CV_8UC3);
      cv::RNG(width * 7 + hi).fill(m, cv::RNG::UNIFORM, 0, hi);
      if (hi == 256) m.setTo(cv::Scalar(255, 255, 255));  // the SWAR lanes at their largest
      const cv::Scalar ref = cv::mean(m);
      EXPECT_NEAR(FrameGuard::Digest8U(m).mean, (ref[0] + ref[1] + ref[2]) / 3.0, 1e-9) << width << " " << hi;
    }
  }
  const cv::Mat roi = Noisy(9)(cv::Rect(3, 5, 101, 77));  // a view with row padding
  const cv::Scalar ref = cv::mean(roi);
  EXPECT_NEAR(FrameGuard::Digest8U(roi).mean, (ref[0] + ref[1] + ref[2]) / 3.0, 1e-9);
}

TEST(FrameGuardTest, DimButLitCameraIsNotBlack) {
  FrameGuard g;
  cv::Mat dim(480, 640, CV_8UC3, cv::Scalar(5, 5, 5));  // mean 5 > black_max_mean 4
  cv::Mat dark(480, 640, CV_8UC3, cv::Scalar(4, 4, 4));
  EXPECT_EQ(g.Check(dim, Noisy(1), 0.0), FrameCheck::kFresh);
  EXPECT_EQ(g.Check(dark, Noisy(2), 0.1), FrameCheck::kBlack);
}

}  // namespace
}  // namespace stereodock::estimation
