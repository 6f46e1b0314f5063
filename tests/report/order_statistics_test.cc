// report::Median, NearestRank, Max and Mean on hand-made lists: the nearest-rank percentile
// is the ⌈q·n⌉-th smallest value, and an empty list has no figure (NaN), not 0.
#include "stereodock/report/order_statistics.h"

#include <cmath>

#include <gtest/gtest.h>

namespace stereodock::report {
namespace {

TEST(OrderStatisticsTest, NearestRankIsTheCeilQTimesNthSmallest) {
  std::vector<double> v;
  for (int i = 20; i >= 1; --i) v.push_back(i);  // 20 .. 1, unsorted on purpose
  EXPECT_EQ(NearestRank(v, 0.95), 19.0);          // ⌈19.0⌉ = 19: not rounded up to 20
  EXPECT_EQ(NearestRank(v, 0.951), 20.0);
  EXPECT_EQ(NearestRank(v, 0.5), 10.0);
  EXPECT_EQ(NearestRank(v, 1.0), 20.0);
  EXPECT_EQ(NearestRank(v, 0.0), 1.0);
  EXPECT_EQ(NearestRank({7.0}, 0.95), 7.0);
}

TEST(OrderStatisticsTest, MedianAveragesTheTwoMiddleValuesOfAnEvenCount) {
  EXPECT_EQ(Median({3.0, 1.0, 2.0}), 2.0);
  EXPECT_EQ(Median({4.0, 1.0, 3.0, 2.0}), 2.5);
  EXPECT_EQ(Max({1.0, 5.0, -2.0}), 5.0);
  EXPECT_EQ(Mean({1.0, 2.0, 6.0}), 3.0);
}

TEST(OrderStatisticsTest, AnEmptyListHasNoFigure) {
  EXPECT_TRUE(std::isnan(Median({})));
  EXPECT_TRUE(std::isnan(NearestRank({}, 0.95)));
  EXPECT_TRUE(std::isnan(Max({})));
  EXPECT_TRUE(std::isnan(Mean({})));
}

}  // namespace
}  // namespace stereodock::report
