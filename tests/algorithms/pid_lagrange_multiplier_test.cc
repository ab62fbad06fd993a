// The PID multiplier's law on synthetic cost sequences, one term at a time (the other gains
// at 0, no smoothing where a term's EMA is off), then together, and the advantage mixes.
#include "srl/sdk/pid_lagrange_multiplier.h"

#include <gtest/gtest.h>

#include <vector>

namespace srl::sdk {
namespace {

using Norm = PidLagrangeMultiplier::Norm;

PidLagrangeMultiplier::Settings Gains(double kp, double ki, double kd) {
  return {kp, ki, kd, /*delay=*/10, /*p_ema=*/0.0, /*d_ema=*/0.0, /*integral_init=*/0.0, Norm::kSum, 100.0};
}

// lambda after each update of the sequence `costs` against limit 25.
std::vector<double> Lambdas(PidLagrangeMultiplier pid, const std::vector<double>& costs) {
  std::vector<double> lambdas;
  for (double j : costs) {
    pid.Update(j, 25.0);
    lambdas.push_back(pid.value());
  }
  return lambdas;
}

TEST(PidLagrangeMultiplier, ProportionalTermFollowsTheSmoothedError) {
  EXPECT_EQ(Lambdas(PidLagrangeMultiplier(Gains(0.5, 0, 0)), {35, 29, 20, 45}),
            (std::vector<double>{5.0, 2.0, 0.0, 10.0}));  // K_P (J - d), never below 0
  PidLagrangeMultiplier::Settings smoothed = Gains(1.0, 0, 0);
  smoothed.p_ema = 0.5;  // p = 5, then 0.5 * 5 + 0.5 * 15 = 10
  EXPECT_EQ(Lambdas(PidLagrangeMultiplier(smoothed), {35, 40}), (std::vector<double>{5.0, 10.0}));
}

TEST(PidLagrangeMultiplier, IntegralTermAccumulatesTheErrorAndStaysNonNegative) {
  PidLagrangeMultiplier::Settings s = Gains(0, 0.25, 0);
  s.integral_init = 1.0;
  // I = 1 + 2.5, + 1.25, - 6.25 -> 0 (projected), + 1.25
  const std::vector<double> lambdas = Lambdas(PidLagrangeMultiplier(s), {35, 30, 0, 30});
  EXPECT_EQ(lambdas, (std::vector<double>{3.5, 4.75, 0.0, 1.25}));
}

TEST(PidLagrangeMultiplier, DerivativeTermReadsTheCostsRiseOverTheDelay) {
  PidLagrangeMultiplier::Settings s = Gains(0, 0, 1.0);
  s.delay = 2;
  // H starts as {0}: the first two updates read the rise from 0 (the cost level); then
  // m_k - m_{k-2}, positive part only
  EXPECT_EQ(Lambdas(PidLagrangeMultiplier(s), {10, 12, 15, 11, 20}), (std::vector<double>{10.0, 12.0, 5.0, 0.0, 5.0}));
  s.d_ema = 0.5;  // m = 5, 8.5: the rise of the smoothed cost
  EXPECT_EQ(Lambdas(PidLagrangeMultiplier(s), {10, 12}), (std::vector<double>{5.0, 8.5}));
}

TEST(PidLagrangeMultiplier, TheThreeTermsAddUp) {
  PidLagrangeMultiplier pid(PidLagrangeMultiplier::Settings{0.1, 0.01, 0.01, 10, 0.95, 0.95, 0.001, Norm::kSum, 100});
  for (double j : {40.0, 38.0, 31.0, 22.0, 27.0}) {
    pid.Update(j, 25.0);
    EXPECT_DOUBLE_EQ(pid.value(), std::max(0.0, pid.proportional() + pid.integral() + pid.derivative()));
  }
  EXPECT_GT(pid.proportional(), 0.0);
  EXPECT_GT(pid.integral(), 0.001);
  EXPECT_GT(pid.derivative(), 0.0);
  const nlohmann::json stats = pid.Stats();
  EXPECT_EQ(stats["lambda"], pid.value());
  EXPECT_EQ(stats["pid_d"], pid.derivative());
}

TEST(PidLagrangeMultiplier, EachNormBoundsLambdaAndMixesTheAdvantages) {
  const double a[] = {2.0, -1.0}, ac[] = {1.0, 3.0};
  PidLagrangeMultiplier::Settings s = Gains(1.0, 0, 0);
  PidLagrangeMultiplier sum(s);
  sum.Update(28.0, 25.0);  // lambda 3, unbounded
  EXPECT_EQ(sum.value(), 3.0);
  EXPECT_EQ(sum.Mix(a, ac, 2), (std::vector<double>{(2.0 - 3.0) / 4.0, (-1.0 - 9.0) / 4.0}));
  s.norm = Norm::kDiff;
  PidLagrangeMultiplier diff(s);
  diff.Update(28.0, 25.0);  // lambda clipped to 1: A weighs 0
  EXPECT_EQ(diff.value(), 1.0);
  EXPECT_EQ(diff.Mix(a, ac, 2), (std::vector<double>{-1.0, -3.0}));
  s.norm = Norm::kNone;
  s.penalty_max = 2.0;
  PidLagrangeMultiplier none(s);
  none.Update(28.0, 25.0);
  EXPECT_EQ(none.value(), 2.0);
  EXPECT_EQ(none.Mix(a, ac, 2), (std::vector<double>{0.0, -7.0}));
}

TEST(PidLagrangeMultiplier, SaveAndLoadContinueExactly) {
  const PidLagrangeMultiplier::Settings s{0.1, 0.01, 0.01, 3, 0.95, 0.95, 0.001, Norm::kSum, 100};
  PidLagrangeMultiplier a(s), b(s);
  for (double j : {40.0, 38.0, 31.0, 22.0}) a.Update(j, 25.0);
  b.Load(nlohmann::json::parse(a.Save().dump()));
  for (double j : {27.0, 35.0, 12.0}) {
    a.Update(j, 25.0);
    b.Update(j, 25.0);
    EXPECT_EQ(a.value(), b.value());
  }
  nlohmann::json broken = a.Save();
  broken["history"] = nlohmann::json::array();
  EXPECT_THROW(b.Load(broken), Error);
}

}  // namespace
}  // namespace srl::sdk
