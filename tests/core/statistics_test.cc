// Mean, StdDev (ddof 0 and 1) and Standardize.
#include "framework/core/statistics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "framework/core/rng.h"

namespace srl {
namespace {

TEST(StatisticsTest, MeanByHand) {
  const std::vector<double> x{1.0, 2.0, 3.0, 4.0};
  EXPECT_DOUBLE_EQ(Mean(x), 2.5);
  const std::vector<double> y{-7.5};
  EXPECT_DOUBLE_EQ(Mean(y), -7.5);
  EXPECT_TRUE(std::isnan(Mean(std::vector<double>{})));
}

TEST(StatisticsTest, StdDevByHand) {
  const std::vector<double> x{1.0, 2.0, 3.0, 4.0};
  // squared deviations: 2.25 + 0.25 + 0.25 + 2.25 = 5
  EXPECT_DOUBLE_EQ(StdDev(x, 0), std::sqrt(5.0 / 4.0));
  EXPECT_DOUBLE_EQ(StdDev(x, 1), std::sqrt(5.0 / 3.0));
  const std::vector<double> y{2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0};
  EXPECT_DOUBLE_EQ(StdDev(y, 0), 2.0);
  EXPECT_DOUBLE_EQ(StdDev(y, 1), std::sqrt(32.0 / 7.0));
}

TEST(StatisticsTest, StdDevDegenerate) {
  const std::vector<double> one{3.0};
  EXPECT_EQ(StdDev(one, 1), 0.0);  // not more than ddof values
  EXPECT_EQ(StdDev(one, 0), 0.0);
  EXPECT_EQ(StdDev(std::vector<double>{}, 0), 0.0);
  const std::vector<double> same(10, 4.2);
  EXPECT_NEAR(StdDev(same, 1), 0.0, 1e-15);
}

TEST(StatisticsTest, StdDevMatchesTwoPassOnRandomData) {
  Rng rng(8);
  std::vector<double> x(1000);
  for (double& v : x) v = 1e3 + 3.0 * rng.Normal();
  double mean = 0;
  for (double v : x) mean += v;
  mean /= x.size();
  double ss = 0;
  for (double v : x) ss += (v - mean) * (v - mean);
  EXPECT_NEAR(Mean(x), mean, 1e-10);
  EXPECT_NEAR(StdDev(x, 0), std::sqrt(ss / 1000), 1e-10);
  EXPECT_NEAR(StdDev(x, 1), std::sqrt(ss / 999), 1e-10);
}

TEST(StatisticsTest, StandardizeGivesZeroMeanUnitSampleStd) {
  Rng rng(9);
  std::vector<double> x(500);
  for (double& v : x) v = -20.0 + 7.0 * rng.Normal();
  const double mean = Mean(x), sd = StdDev(x, 1);
  const std::vector<double> original = x;
  Standardize(x);
  EXPECT_NEAR(Mean(x), 0.0, 1e-12);
  EXPECT_NEAR(StdDev(x, 1), 1.0, 1e-6);
  EXPECT_NEAR(StdDev(x, 1), sd / (sd + 1e-6), 1e-12);  // the epsilon is in the denominator
  for (size_t i = 0; i < x.size(); ++i)
    EXPECT_NEAR(x[i], (original[i] - mean) / (sd + 1e-6), 1e-12) << i;
}

TEST(StatisticsTest, StandardizeEpsilonGuardsConstantData) {
  std::vector<double> x(5, 3.0);
  Standardize(x, 1e-8);
  for (double v : x) EXPECT_EQ(v, 0.0);
  std::vector<double> y{1.0, 3.0};  // sample std sqrt(2)
  Standardize(y, 1.0);
  EXPECT_NEAR(y[0], -1.0 / (std::sqrt(2.0) + 1.0), 1e-14);
  EXPECT_NEAR(y[1], 1.0 / (std::sqrt(2.0) + 1.0), 1e-14);
}

}  // namespace
}  // namespace srl
