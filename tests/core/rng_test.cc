// Rng: xoshiro256** reference values, reproducibility, named streams, and the
// distributions of Uniform, Below and Normal.
#include "srl/sdk/rng.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

namespace srl {
namespace {

std::vector<uint64_t> Draw(Rng rng, int n) {
  std::vector<uint64_t> out(n);
  for (uint64_t& x : out) x = rng.NextU64();
  return out;
}

TEST(RngTest, MatchesXoshiro256StarStarReference) {
  // xoshiro256** from state {1, 2, 3, 4}: 11520, 0, 1509978240, ...
  Rng rng;
  rng.set_state({1, 2, 3, 4});
  EXPECT_EQ(rng.NextU64(), 11520u);
  EXPECT_EQ(rng.NextU64(), 0u);
  EXPECT_EQ(rng.NextU64(), 1509978240u);
}

TEST(RngTest, SameSeedSameSequence) {
  EXPECT_EQ(Draw(Rng(123), 100), Draw(Rng(123), 100));
  EXPECT_NE(Draw(Rng(123), 100), Draw(Rng(124), 100));
  Rng a(7), b(7);
  for (int i = 0; i < 50; ++i) {
    EXPECT_EQ(a.Uniform(), b.Uniform());
    EXPECT_EQ(a.Normal(), b.Normal());
    EXPECT_EQ(a.Below(13), b.Below(13));
  }
}

TEST(RngTest, NamedStreamsDiffer) {
  const uint64_t seed = 2024;
  const auto a = Draw(Rng::Stream(seed, "a"), 20);
  EXPECT_EQ(a, Draw(Rng::Stream(seed, "a"), 20));
  EXPECT_EQ(a, Draw(Rng::Stream(seed, "a", 0), 20));
  EXPECT_NE(a, Draw(Rng::Stream(seed, "b"), 20));
  EXPECT_NE(a, Draw(Rng::Stream(seed, "a", 1), 20));
  EXPECT_NE(a, Draw(Rng::Stream(seed + 1, "a"), 20));
  EXPECT_NE(a, Draw(Rng(seed), 20));
  // no shared values at all between the first draws of neighbouring streams
  const auto b = Draw(Rng::Stream(seed, "b"), 20);
  const auto a1 = Draw(Rng::Stream(seed, "a", 1), 20);
  for (uint64_t x : a) {
    for (uint64_t y : b) EXPECT_NE(x, y);
    for (uint64_t y : a1) EXPECT_NE(x, y);
  }
}

TEST(RngTest, StateRoundTripReproducesSequence) {
  Rng rng(99);
  for (int i = 0; i < 10; ++i) rng.NextU64();
  const Rng::State saved = rng.state();
  std::vector<double> first;
  for (int i = 0; i < 20; ++i) first.push_back(rng.Normal() + rng.Uniform() + rng.Below(1000));
  EXPECT_NE(rng.state(), saved);
  Rng other(5);
  other.set_state(saved);
  EXPECT_EQ(other.state(), saved);
  std::vector<double> second;
  for (int i = 0; i < 20; ++i) second.push_back(other.Normal() + other.Uniform() + other.Below(1000));
  EXPECT_EQ(first, second);
}

TEST(RngTest, UniformInUnitIntervalWith53Bits) {
  Rng rng(1);
  Rng copy = rng;
  for (int i = 0; i < 10; ++i) EXPECT_EQ(rng.Uniform(), static_cast<double>(copy.NextU64() >> 11) * 0x1.0p-53);
  constexpr int kN = 100000;
  double sum = 0, sum2 = 0, lo = 1, hi = 0;
  for (int i = 0; i < kN; ++i) {
    const double u = rng.Uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    sum2 += u * u;
    lo = std::min(lo, u);
    hi = std::max(hi, u);
  }
  const double mean = sum / kN, var = sum2 / kN - mean * mean;
  EXPECT_NEAR(mean, 0.5, 0.005);
  EXPECT_NEAR(var, 1.0 / 12, 0.002);
  EXPECT_LT(lo, 1e-3);
  EXPECT_GT(hi, 1 - 1e-3);
  for (int i = 0; i < 1000; ++i) {
    const double x = rng.Uniform(-3.0, 2.0);
    ASSERT_GE(x, -3.0);
    ASSERT_LT(x, 2.0);
  }
}

TEST(RngTest, BelowInRangeAndRoughlyUniform) {
  Rng rng(3);
  constexpr uint64_t kBins = 7;
  constexpr int kN = 70000;
  std::vector<int> counts(kBins, 0);
  for (int i = 0; i < kN; ++i) {
    const uint64_t x = rng.Below(kBins);
    ASSERT_LT(x, kBins);
    ++counts[x];
  }
  const double expected = static_cast<double>(kN) / kBins;
  const double sigma = std::sqrt(kN * (1.0 / kBins) * (1 - 1.0 / kBins));
  double chi2 = 0;
  for (uint64_t k = 0; k < kBins; ++k) {
    EXPECT_NEAR(counts[k], expected, 5 * sigma) << "bin " << k;
    chi2 += (counts[k] - expected) * (counts[k] - expected) / expected;
  }
  EXPECT_LT(chi2, 30.0);  // 6 degrees of freedom; p < 1e-4 beyond this

  for (int i = 0; i < 100; ++i) EXPECT_EQ(rng.Below(1), 0u);
  // A bound of 3 * 2^62: plain x % n would map the top quarter of the 64-bit range onto
  // [0, 2^62) and give it probability 1/2; the rejection keeps it at 1/3.
  const uint64_t big = uint64_t{3} << 62;
  int low = 0;
  for (int i = 0; i < 3000; ++i) {
    const uint64_t x = rng.Below(big);
    ASSERT_LT(x, big);
    if (x < (uint64_t{1} << 62)) ++low;
  }
  EXPECT_NEAR(low, 1000, 130);  // sigma ~26; the biased version gives ~1500
}

TEST(RngTest, NormalHasZeroMeanUnitVariance) {
  Rng rng(17);
  constexpr int kN = 100000;
  double sum = 0, sum2 = 0, sum4 = 0;
  int within_one = 0;
  for (int i = 0; i < kN; ++i) {
    const double x = rng.Normal();
    ASSERT_TRUE(std::isfinite(x));
    sum += x;
    sum2 += x * x;
    sum4 += x * x * x * x;
    if (std::abs(x) < 1.0) ++within_one;
  }
  const double mean = sum / kN, var = sum2 / kN - mean * mean;
  EXPECT_NEAR(mean, 0.0, 0.02);
  EXPECT_NEAR(var, 1.0, 0.03);
  EXPECT_NEAR(sum4 / kN, 3.0, 0.15);  // Gaussian kurtosis
  EXPECT_NEAR(static_cast<double>(within_one) / kN, 0.682689, 0.01);
}

}  // namespace
}  // namespace srl
