// Mean, StdDev (ddof 0 and 1), Standardize, Quantile, BootstrapMeanInterval, and the
// two-sample figures of the leaderboard's comparisons: MeanGainPercent, its bootstrap
// interval and ProbabilityOfImprovement.
#include "framework/core/statistics.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "srl/sdk/rng.h"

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
  for (size_t i = 0; i < x.size(); ++i) EXPECT_NEAR(x[i], (original[i] - mean) / (sd + 1e-6), 1e-12) << i;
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

TEST(StatisticsTest, QuantileInterpolatesLinearlyLikeNumpy) {
  const std::vector<double> x{1.0, 2.0, 3.0, 4.0};
  // position q * (n - 1) between the order statistics
  EXPECT_DOUBLE_EQ(Quantile(x, 0.25), 1.75);  // 0.75 of the way from 1 to 2
  EXPECT_DOUBLE_EQ(Quantile(x, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(Quantile(x, 0.75), 3.25);
  EXPECT_DOUBLE_EQ(Quantile(x, 1.0 / 3.0), 2.0);  // exactly on an order statistic
  const std::vector<double> y{1.0, 2.0, 4.0, 8.0, 16.0};
  EXPECT_DOUBLE_EQ(Quantile(y, 0.9), 12.8);   // position 3.6: 8 + 0.6 * 8 (numpy: 12.8)
  EXPECT_DOUBLE_EQ(Quantile(y, 0.1), 1.4);    // position 0.4
  EXPECT_DOUBLE_EQ(Quantile(y, 0.625), 6.0);  // position 2.5: halfway between 4 and 8
}

TEST(StatisticsTest, QuantileSortsACopyOfUnsortedInput) {
  const std::vector<double> x{4.0, -1.0, 3.0, 2.0, 2.0};  // sorted: -1 2 2 3 4
  EXPECT_DOUBLE_EQ(Quantile(x, 0.0), -1.0);
  EXPECT_DOUBLE_EQ(Quantile(x, 1.0), 4.0);
  EXPECT_DOUBLE_EQ(Quantile(x, 0.25), 2.0);                       // position 1
  EXPECT_DOUBLE_EQ(Quantile(x, 0.375), 2.0);                      // position 1.5, between the equal values
  EXPECT_DOUBLE_EQ(Quantile(x, 0.6), 2.4);                        // position 2.4
  EXPECT_DOUBLE_EQ(Quantile(x, 0.9), 3.6);                        // position 3.6
  EXPECT_EQ(x, (std::vector<double>{4.0, -1.0, 3.0, 2.0, 2.0}));  // the input is untouched
}

TEST(StatisticsTest, QuantileEndpointsAndDegenerateInput) {
  Rng rng(12);
  std::vector<double> x(101);
  for (double& v : x) v = rng.Normal();
  EXPECT_EQ(Quantile(x, 0.0), *std::min_element(x.begin(), x.end()));
  EXPECT_EQ(Quantile(x, 1.0), *std::max_element(x.begin(), x.end()));
  std::vector<double> sorted = x;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(Quantile(x, 0.5), sorted[50]);  // odd count: the median is the middle value
  const std::vector<double> one{-3.5};
  for (double q : {0.0, 0.3, 0.5, 1.0}) EXPECT_EQ(Quantile(one, q), -3.5) << q;
  EXPECT_TRUE(std::isnan(Quantile(std::vector<double>{}, 0.5)));
  EXPECT_TRUE(std::isnan(Quantile(std::vector<double>{}, 0.0)));
}

TEST(StatisticsTest, QuantileIsMonotoneInQ) {
  Rng rng(13);
  std::vector<double> x(37);
  for (double& v : x) v = rng.Uniform(-5.0, 5.0);
  double previous = Quantile(x, 0.0);
  for (int i = 1; i <= 200; ++i) {
    const double q = Quantile(x, i / 200.0);
    EXPECT_GE(q, previous) << i;
    previous = q;
  }
}

TEST(StatisticsTest, BootstrapOfConstantDataIsThatConstant) {
  const std::vector<double> x(7, 2.5);
  const auto ci = BootstrapMeanInterval(x, 1000, 0.95, 0);
  EXPECT_EQ(ci[0], 2.5);
  EXPECT_EQ(ci[1], 2.5);
  const std::vector<double> one{-4.0};  // a single value resamples to itself
  const auto single = BootstrapMeanInterval(one, 200, 0.95, 3);
  EXPECT_EQ(single[0], -4.0);
  EXPECT_EQ(single[1], -4.0);
}

TEST(StatisticsTest, BootstrapIsReproducibleFromItsSeed) {
  Rng rng(14);
  std::vector<double> x(10);
  for (double& v : x) v = rng.Normal();
  const auto a = BootstrapMeanInterval(x, 1000, 0.95, 5);
  const auto b = BootstrapMeanInterval(x, 1000, 0.95, 5);
  EXPECT_EQ(a, b);
  const auto c = BootstrapMeanInterval(x, 1000, 0.95, 6);
  EXPECT_NE(a, c);  // another seed draws other resamples
}

TEST(StatisticsTest, BootstrapOfTwoPointsCoversBothEnds) {
  // x = {0, 1}: a resample mean is 0, 0.5 or 1 with probability 1/4, 1/2, 1/4, so with 1000
  // resamples about 250 means are 0 and 250 are 1: the 2.5% and 97.5% quantiles are the ends,
  // while the 30% and 70% quantiles (level 0.4) are both 0.5.
  const std::vector<double> x{0.0, 1.0};
  for (uint64_t seed : {0, 1, 2, 3}) {
    const auto ci = BootstrapMeanInterval(x, 1000, 0.95, seed);
    EXPECT_EQ(ci[0], 0.0) << seed;
    EXPECT_EQ(ci[1], 1.0) << seed;
    const auto inner = BootstrapMeanInterval(x, 1000, 0.4, seed);
    EXPECT_EQ(inner[0], 0.5) << seed;
    EXPECT_EQ(inner[1], 0.5) << seed;
  }
}

TEST(StatisticsTest, BootstrapIntervalContainsTheMeanOfASkewedSample) {
  const std::vector<double> x{0, 0, 0, 0, 0, 0, 0, 1, 2, 100};  // mean 10.3, far above the median
  for (uint64_t seed : {0, 1, 2}) {
    const auto ci = BootstrapMeanInterval(x, 1000, 0.95, seed);
    EXPECT_LT(ci[0], Mean(x)) << seed;
    EXPECT_GT(ci[1], Mean(x)) << seed;
    EXPECT_GE(ci[0], 0.0) << seed;
    EXPECT_LE(ci[1], 100.0) << seed;
    // a resample mean is a multiple of 0.1 (the sum of ten integers over 10) and it's at
    // least 10 whenever the 100 is drawn, which happens with probability 1 - 0.9^10 = 65%
    EXPECT_GE(ci[1], 20.0) << seed;  // two 100s are drawn with probability 26%
    EXPECT_LT(ci[0], 1.0) << seed;   // no 100 with probability 35%
  }
}

TEST(StatisticsTest, BootstrapNestsLevelsForOneSeed) {
  Rng rng(15);
  std::vector<double> x(12);
  for (double& v : x) v = rng.Uniform(0.0, 10.0);
  const auto wide = BootstrapMeanInterval(x, 500, 0.95, 9);
  const auto narrow = BootstrapMeanInterval(x, 500, 0.5, 9);  // same resamples, inner quantiles
  EXPECT_LT(wide[0], narrow[0]);
  EXPECT_LT(narrow[0], narrow[1]);
  EXPECT_LT(narrow[1], wide[1]);
}

TEST(StatisticsTest, BootstrapWidthMatchesTheNormalApproximation) {
  // For 40 normal draws the resample means are close to N(mean, s^2 / n) with s the
  // population (plug-in) std, so the 95% interval is about mean +- 1.96 s / sqrt(n).
  // Resampling without replacement, a wrong resample size or a wrong level would miss this.
  Rng rng(16);
  std::vector<double> x(40);
  for (double& v : x) v = 5.0 + 2.0 * rng.Normal();
  const double se = StdDev(x, 0) / std::sqrt(40.0);
  const auto ci = BootstrapMeanInterval(x, 4000, 0.95, 0);
  EXPECT_NEAR(ci[0], Mean(x) - 1.96 * se, 0.15 * se);
  EXPECT_NEAR(ci[1], Mean(x) + 1.96 * se, 0.15 * se);
  const auto ci68 = BootstrapMeanInterval(x, 4000, 0.6827, 0);
  EXPECT_NEAR(ci68[0], Mean(x) - se, 0.1 * se);
  EXPECT_NEAR(ci68[1], Mean(x) + se, 0.1 * se);
}

TEST(StatisticsTest, BootstrapOfNothingIsNaN) {
  const auto empty = BootstrapMeanInterval(std::vector<double>{}, 1000, 0.95, 0);
  EXPECT_TRUE(std::isnan(empty[0]) && std::isnan(empty[1]));
  const std::vector<double> x{1.0, 2.0};
  const auto none = BootstrapMeanInterval(x, 0, 0.95, 0);
  EXPECT_TRUE(std::isnan(none[0]) && std::isnan(none[1]));
}

TEST(StatisticsTest, MeanGainPercentIsRelativeToTheBaselinesMagnitude) {
  const std::vector<double> x{110.0, 130.0}, y{100.0, 100.0};
  EXPECT_DOUBLE_EQ(MeanGainPercent(x, y), 20.0);
  EXPECT_DOUBLE_EQ(MeanGainPercent(y, x), 100.0 * (100.0 - 120.0) / 120.0);
  // a negative baseline: moving from -200 to -100 is a gain of +50 %
  EXPECT_DOUBLE_EQ(MeanGainPercent(std::vector<double>{-100.0}, std::vector<double>{-200.0}), 50.0);
  EXPECT_TRUE(std::isnan(MeanGainPercent(x, std::vector<double>{1.0, -1.0})));  // mean 0
  EXPECT_TRUE(std::isnan(MeanGainPercent(x, std::vector<double>{})));
}

TEST(StatisticsTest, GainIntervalOfConstantGroupsIsTheGain) {
  const std::vector<double> x(4, 30.0), y(3, 20.0);
  const auto ci = BootstrapGainInterval(x, y, 500, 0.95, 1);
  EXPECT_DOUBLE_EQ(ci[0], 50.0);
  EXPECT_DOUBLE_EQ(ci[1], 50.0);
}

TEST(StatisticsTest, GainIntervalBracketsTheEstimateAndWidensWithSpread) {
  const std::vector<double> x{120, 140, 100, 130, 110}, y{100, 90, 110, 105, 95};
  const double gain = MeanGainPercent(x, y);  // 120 against 100: 20 %
  EXPECT_DOUBLE_EQ(gain, 20.0);
  const auto ci = BootstrapGainInterval(x, y, 2000, 0.95, 3);
  EXPECT_LT(ci[0], gain);
  EXPECT_GT(ci[1], gain);
  EXPECT_EQ(ci, BootstrapGainInterval(x, y, 2000, 0.95, 3));  // reproducible from its seed
  const std::vector<double> wide{60, 200, 40, 180, 120};      // same mean, more spread
  const auto wide_ci = BootstrapGainInterval(wide, y, 2000, 0.95, 3);
  EXPECT_GT(wide_ci[1] - wide_ci[0], ci[1] - ci[0]);
}

TEST(StatisticsTest, ProbabilityOfImprovementCountsPairsAndHalfTies) {
  const std::vector<double> x{3.0, 1.0}, y{2.0, 1.0, 0.0};
  // pairs: 3 beats all three; 1 beats 0, ties 1, loses to 2 -> (3 + 1 + 0.5) / 6
  EXPECT_DOUBLE_EQ(ProbabilityOfImprovement(x, y), 4.5 / 6.0);
  EXPECT_DOUBLE_EQ(ProbabilityOfImprovement(y, x), 1.0 - 4.5 / 6.0);
  EXPECT_DOUBLE_EQ(ProbabilityOfImprovement(x, x), 0.5);
  EXPECT_TRUE(std::isnan(ProbabilityOfImprovement(x, std::vector<double>{})));
}

}  // namespace
}  // namespace srl
