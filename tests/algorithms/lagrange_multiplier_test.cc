#include "srl/sdk/lagrange_multiplier.h"

#include <gtest/gtest.h>

namespace srl::sdk {
namespace {

TEST(LagrangeMultiplier, SgdRuleIsProjectedToItsBounds) {
  LagrangeMultiplier nu("sgd", 0.0, 0.01, 2.0);
  nu.Update(50.0);
  EXPECT_DOUBLE_EQ(nu.value(), 0.5);
  nu.Update(1000.0);
  EXPECT_DOUBLE_EQ(nu.value(), 2.0);  // nu_max
  nu.Update(-30.0);
  EXPECT_DOUBLE_EQ(nu.value(), 1.7);
  nu.Update(-1000.0);
  EXPECT_DOUBLE_EQ(nu.value(), 0.0);  // never negative
}

TEST(LagrangeMultiplier, AdamRuleMovesByAboutItsLearningRateAndStaysNonNegative) {
  LagrangeMultiplier lambda("adam", 0.001, 0.035, 100.0);
  lambda.Update(5.0);
  EXPECT_NEAR(lambda.value(), 0.001 + 0.035, 1e-6);
  for (int i = 0; i < 10; ++i) lambda.Update(-5.0);
  EXPECT_EQ(lambda.value(), 0.0);
}

TEST(LagrangeMultiplier, SoftplusRuleStartsAtItsInitAndStaysPositive) {
  LagrangeMultiplier lambda("softplus", 1.0, 0.05, 0.0);
  EXPECT_NEAR(lambda.value(), 1.0, 1e-12);
  for (int i = 0; i < 200; ++i) lambda.Update(-10.0);
  EXPECT_GT(lambda.value(), 0.0);
  EXPECT_LT(lambda.value(), 0.01);
  EXPECT_THROW(LagrangeMultiplier("softplus", 0.0, 0.05, 0.0), Error);
  EXPECT_THROW(LagrangeMultiplier("newton", 0.0, 0.05, 0.0), Error);
}

TEST(LagrangeMultiplier, SaveAndLoadContinueExactly) {
  LagrangeMultiplier a("adam", 0.001, 0.035, 100.0), b("adam", 0.001, 0.035, 100.0);
  a.Update(3.0);
  a.Update(-1.0);
  b.Load(nlohmann::json::parse(a.Save().dump()));
  a.Update(2.0);
  b.Update(2.0);
  EXPECT_EQ(a.value(), b.value());
}

TEST(LagrangeMultiplier, CombinedAdvantages) {
  LagrangeMultiplier lambda("sgd", 1.0, 0.0, 10.0);
  const double a[] = {2.0, -1.0}, ac[] = {1.0, 3.0};
  const std::vector<double> combined = lambda.CombinedAdvantages(a, ac, 2);
  EXPECT_DOUBLE_EQ(combined[0], 0.5);
  EXPECT_DOUBLE_EQ(combined[1], -2.0);
}

}  // namespace
}  // namespace srl::sdk
