// RunningNormalizer against a direct two-pass computation; floor, clipping, count.
#include "framework/core/normalizer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "srl/sdk/rng.h"

namespace srl {
namespace {

struct TwoPass {
  std::vector<double> mean, std;
};

TwoPass Direct(const std::vector<std::vector<double>>& rows, int dim) {
  TwoPass r{std::vector<double>(dim, 0.0), std::vector<double>(dim, 0.0)};
  const double n = static_cast<double>(rows.size());
  for (const auto& x : rows)
    for (int i = 0; i < dim; ++i) r.mean[i] += x[i];
  for (int i = 0; i < dim; ++i) r.mean[i] /= n;
  for (const auto& x : rows)
    for (int i = 0; i < dim; ++i) r.std[i] += (x[i] - r.mean[i]) * (x[i] - r.mean[i]);
  for (int i = 0; i < dim; ++i) r.std[i] = std::sqrt(r.std[i] / (n - 1));
  return r;
}

// Random data with very different offsets and scales per dimension.
std::vector<std::vector<double>> RandomRows(int n, int dim, uint64_t seed) {
  Rng rng(seed);
  const std::vector<double> offset{1000.0, -3.0, 0.0, 50.0};
  const std::vector<double> scale{0.5, 10.0, 1e-3, 2.0};
  std::vector<std::vector<double>> rows(n, std::vector<double>(dim));
  for (auto& x : rows)
    for (int i = 0; i < dim; ++i) x[i] = offset[i] + scale[i] * (rng.Normal() + 0.5 * rng.Uniform());
  return rows;
}

TEST(NormalizerTest, MeanAndSampleStdMatchTwoPass) {
  constexpr int kDim = 4;
  const auto rows = RandomRows(1000, kDim, 3);
  RunningNormalizer norm(kDim);
  for (const auto& x : rows) norm.Update(x);
  const TwoPass expected = Direct(rows, kDim);
  EXPECT_EQ(norm.count(), 1000);
  ASSERT_EQ(norm.mean().size(), static_cast<size_t>(kDim));
  const std::vector<double> std = norm.std();
  ASSERT_EQ(std.size(), static_cast<size_t>(kDim));
  for (int i = 0; i < kDim; ++i) {
    EXPECT_NEAR(norm.mean()[i], expected.mean[i], 1e-10 * std::max(1.0, std::abs(expected.mean[i])))
        << "dimension " << i;
    EXPECT_NEAR(std[i], expected.std[i], 1e-9 * expected.std[i]) << "dimension " << i;
  }
}

TEST(NormalizerTest, NormalizeUsesMeanAndStd) {
  constexpr int kDim = 4;
  const auto rows = RandomRows(500, kDim, 4);
  RunningNormalizer norm(kDim);
  for (const auto& x : rows) norm.Update(x);
  const TwoPass expected = Direct(rows, kDim);
  ASSERT_LT(expected.std[2], 1e-2);
  ASSERT_GT(expected.std[0], 1e-2);
  std::vector<double> out(kDim);
  for (int k = 0; k < 5; ++k) {
    norm.Normalize(rows[k], out);
    for (int i = 0; i < kDim; ++i) {
      // dimension 2 has std ~1e-3, below the 1e-2 floor
      const double z = (rows[k][i] - expected.mean[i]) / std::max(expected.std[i], 1e-2);
      ASSERT_LT(std::abs(z), 5.0);
      EXPECT_NEAR(out[i], z, 1e-8) << "row " << k << " dimension " << i;
    }
  }
}

TEST(NormalizerTest, TwoObservationsByHand) {
  RunningNormalizer norm(2);
  norm.Update(std::vector<double>{1.0, 10.0});
  norm.Update(std::vector<double>{3.0, 4.0});
  EXPECT_EQ(norm.count(), 2);
  EXPECT_DOUBLE_EQ(norm.mean()[0], 2.0);
  EXPECT_DOUBLE_EQ(norm.mean()[1], 7.0);
  // sample std: sqrt(((1-2)^2 + (3-2)^2) / 1) = sqrt(2); sqrt((9 + 9) / 1) = sqrt(18)
  EXPECT_DOUBLE_EQ(norm.std()[0], std::sqrt(2.0));
  EXPECT_DOUBLE_EQ(norm.std()[1], std::sqrt(18.0));
}

TEST(NormalizerTest, ConstantDimensionUsesStdFloor) {
  RunningNormalizer norm(2);  // floor 1e-2
  Rng rng(5);
  for (int k = 0; k < 100; ++k) norm.Update(std::vector<double>{3.0, rng.Normal()});
  EXPECT_EQ(norm.std()[0], 0.0);  // before the floor
  std::vector<double> out(2);
  norm.Normalize(std::vector<double>{3.0 + 0.02, 0.0}, out);
  EXPECT_NEAR(out[0], 0.02 / 1e-2, 1e-9);  // = 2, divided by the floor 1e-2
  norm.Normalize(std::vector<double>{3.0 - 0.01, 0.0}, out);
  EXPECT_NEAR(out[0], -1.0, 1e-9);
  norm.Normalize(std::vector<double>{3.0, 0.0}, out);
  EXPECT_EQ(out[0], 0.0);
}

TEST(NormalizerTest, CustomFloorAndClip) {
  RunningNormalizer norm(1, /*std_floor=*/0.5, /*clip=*/2.0);
  for (int k = 0; k < 10; ++k) norm.Update(std::vector<double>{1.0});
  std::vector<double> out(1);
  norm.Normalize(std::vector<double>{1.25}, out);
  EXPECT_NEAR(out[0], 0.5, 1e-12);
  norm.Normalize(std::vector<double>{10.0}, out);
  EXPECT_EQ(out[0], 2.0);
  norm.Normalize(std::vector<double>{-10.0}, out);
  EXPECT_EQ(out[0], -2.0);
}

TEST(NormalizerTest, ClipsAtFive) {
  RunningNormalizer norm(1);
  Rng rng(6);
  for (int k = 0; k < 1000; ++k) norm.Update(std::vector<double>{rng.Normal()});
  const double mean = norm.mean()[0], sd = norm.std()[0];
  std::vector<double> out(1);
  norm.Normalize(std::vector<double>{mean + 100.0 * sd}, out);
  EXPECT_EQ(out[0], 5.0);
  norm.Normalize(std::vector<double>{mean - 100.0 * sd}, out);
  EXPECT_EQ(out[0], -5.0);
  norm.Normalize(std::vector<double>{mean + 4.5 * sd}, out);
  EXPECT_NEAR(out[0], 4.5, 1e-12);
  norm.Normalize(std::vector<double>{mean - 5.5 * sd}, out);
  EXPECT_EQ(out[0], -5.0);
}

TEST(NormalizerTest, FewObservations) {
  RunningNormalizer norm(1);
  EXPECT_EQ(norm.count(), 0);
  EXPECT_EQ(norm.std()[0], 0.0);
  std::vector<double> out(1);
  // no statistics yet: mean 0, std at the floor
  norm.Normalize(std::vector<double>{0.03}, out);
  EXPECT_NEAR(out[0], 3.0, 1e-12);
  norm.Update(std::vector<double>{4.0});
  EXPECT_EQ(norm.count(), 1);
  EXPECT_EQ(norm.mean()[0], 4.0);
  EXPECT_EQ(norm.std()[0], 0.0);  // n < 2
  norm.Normalize(std::vector<double>{4.01}, out);
  EXPECT_NEAR(out[0], 1.0, 1e-9);
  norm.Update(std::vector<double>{6.0});
  EXPECT_EQ(norm.count(), 2);
  EXPECT_DOUBLE_EQ(norm.std()[0], std::sqrt(2.0));
}

// A floor of 0 (allowed) on a dimension without spread: centred, never divided by 0.
TEST(NormalizerTest, ZeroFloorOnAConstantDimensionStaysFinite) {
  RunningNormalizer norm(2, /*std_floor=*/0.0, /*clip=*/5.0);
  std::vector<double> out(2);
  norm.Normalize(std::vector<double>{0.5, -7.0}, out);  // no statistics yet: std 0
  EXPECT_EQ(out, (std::vector<double>{0.5, -5.0}));
  for (double v : {1.0, 3.0, 5.0}) norm.Update(std::vector<double>{2.0, v});
  norm.Normalize(std::vector<double>{2.25, 5.0}, out);
  EXPECT_EQ(out[0], 0.25);                      // constant dimension: x - mean
  EXPECT_DOUBLE_EQ(out[1], (5.0 - 3.0) / 2.0);  // the other is scaled by its std 2
}

TEST(NormalizerTest, RestoredStateContinuesIdentically) {
  const auto rows = RandomRows(200, 4, 8);
  RunningNormalizer a(4), b(4);
  for (int k = 0; k < 100; ++k) a.Update(rows[k]);
  b.mean_state() = a.mean_state();
  b.m2_state() = a.m2_state();
  b.set_count(a.count());
  for (int k = 100; k < 200; ++k) {
    a.Update(rows[k]);
    b.Update(rows[k]);
  }
  EXPECT_EQ(a.count(), b.count());
  EXPECT_EQ(a.mean(), b.mean());
  EXPECT_EQ(a.std(), b.std());
}

TEST(NormalizerTest, MergedPartsMatchOneSequentialPass) {
  constexpr int kDim = 4;
  const auto rows = RandomRows(900, kDim, 11);
  // three parts of unequal size, one empty: run statistics, then two batches
  RunningNormalizer whole(kDim), merged(kDim), second(kDim), empty(kDim), third(kDim);
  for (int k = 0; k < 900; ++k) whole.Update(rows[k]);
  for (int k = 0; k < 500; ++k) merged.Update(rows[k]);
  for (int k = 500; k < 530; ++k) second.Update(rows[k]);
  for (int k = 530; k < 900; ++k) third.Update(rows[k]);
  merged.Merge(second);
  merged.Merge(empty);
  merged.Merge(third);
  EXPECT_EQ(merged.count(), 900);
  const TwoPass expected = Direct(rows, kDim);
  const std::vector<double> std = merged.std();
  for (int i = 0; i < kDim; ++i) {
    EXPECT_NEAR(merged.mean()[i], expected.mean[i], 1e-10 * std::max(1.0, std::abs(expected.mean[i])))
        << "dimension " << i;
    EXPECT_NEAR(std[i], expected.std[i], 1e-9 * expected.std[i]) << "dimension " << i;
    EXPECT_NEAR(std[i], whole.std()[i], 1e-9 * expected.std[i]) << "dimension " << i;
  }
  // into an empty one: a copy
  RunningNormalizer fresh(kDim);
  fresh.Merge(whole);
  EXPECT_EQ(fresh.count(), whole.count());
  EXPECT_EQ(fresh.mean(), whole.mean());
  EXPECT_EQ(fresh.std(), whole.std());
}

}  // namespace
}  // namespace srl
