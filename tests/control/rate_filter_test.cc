// RateFilter: the rate of a ramp, restarts across gaps, and ignored bad samples.
#include "stereodock/control/rate_filter.h"

#include <cmath>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

namespace stereodock::control {
namespace {

// Property: on a ramp sampled at the control period, the rate converges to the slope for
// random slopes and offsets; the first sample gives no rate.
TEST(RateFilterTest, ConvergesToTheSlopeOfARamp) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> slope(-0.5, 0.5), offset(-1.0, 1.0);
  for (int k = 0; k < 100; ++k) {
    RateFilter f(0.1, 0.2);
    const double a = slope(rng), b = offset(rng);
    f.Update(0.0, b);
    EXPECT_FALSE(f.has_rate());
    for (int i = 1; i <= 30; ++i) f.Update(i / 30.0, b + a * i / 30.0);
    EXPECT_TRUE(f.has_rate());
    EXPECT_NEAR(f.rate(), a, 1e-9 + 1e-4 * std::abs(a));
    EXPECT_NEAR(f.last_value(), b + a, 1e-12);
  }
}

TEST(RateFilterTest, LowPassesAStep) {
  RateFilter f(0.1, 0.2);
  f.Update(0.0, 0.0);
  f.Update(1.0 / 30, 0.0);
  const double r = f.Update(2.0 / 30, 0.003);  // a 3 mm jump in one frame (noise)
  EXPECT_NEAR(r, (1.0 / 3.0) * 0.003 * 30, 1e-12);  // gain dt / tau = 1/3 of 90 mm/s
}

TEST(RateFilterTest, AGapRestartsAtZero) {
  RateFilter f(0.1, 0.2);
  f.Update(0.0, 0.0);
  f.Update(0.1, 0.01);
  EXPECT_GT(f.rate(), 0.0);
  f.Update(0.5, 0.5);  // 0.4 s later: not differenced across the gap
  EXPECT_FALSE(f.has_rate());
  EXPECT_EQ(f.rate(), 0.0);
  f.Update(0.55, 0.5);
  EXPECT_TRUE(f.has_rate());
}

TEST(RateFilterTest, BadSamplesAreIgnoredAndResetForgets) {
  RateFilter f(0.1, 0.2);
  f.Update(0.0, 0.0);
  f.Update(0.1, 0.01);
  const double r = f.rate();
  EXPECT_EQ(f.Update(0.2, std::nan("")), r);
  EXPECT_EQ(f.Update(0.1, 5.0), r);  // time did not advance
  EXPECT_EQ(f.Update(0.05, 5.0), r);  // nor backwards
  f.Reset();
  EXPECT_FALSE(f.has_rate());
  EXPECT_EQ(f.rate(), 0.0);
  EXPECT_THROW(RateFilter(0.0, 0.2), std::invalid_argument);
  EXPECT_THROW(RateFilter(0.1, std::nan("")), std::invalid_argument);
}

}  // namespace
}  // namespace stereodock::control
