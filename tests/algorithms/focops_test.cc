// FOCOPS's loss through the policy service: its gradient against finite differences, and
// its direction at theta_k against the closed form.
#include "focops/focops_loss.h"

#include <gtest/gtest.h>

#include <numeric>

#include "policy_fixture.h"

namespace srl::focops {
namespace {

using testing::PolicyFixture;

constexpr int kBatch = 24;

struct Advantages {
  std::vector<double> a, ac;
};

Advantages RandomAdvantages() {
  Rng rng(9);
  Advantages adv{std::vector<double>(kBatch), std::vector<double>(kBatch)};
  for (int i = 0; i < kBatch; ++i) adv.a[i] = rng.Normal(), adv.ac[i] = rng.Normal();
  return adv;
}

// The loss at the current theta over all samples, and its coefficients.
double Loss(const sdk::PolicyService& policy, const sdk::MinibatchLoss& loss, std::vector<double>* dlogp,
            std::vector<double>* dkl) {
  std::vector<int64_t> all(kBatch);
  std::iota(all.begin(), all.end(), 0);
  std::vector<double> logp(kBatch), kl(kBatch), a(kBatch), b(kBatch);
  policy.Evaluate(all, logp, kl, {});
  const double value = loss(all, logp, kl, a, b);
  if (dlogp) *dlogp = a;
  if (dkl) *dkl = b;
  return value;
}

class FocopsGradient : public ::testing::TestWithParam<ActionKind> {};

TEST_P(FocopsGradient, BackwardOfTheLossMatchesFiniteDifferences) {
  PolicyFixture f(GetParam(), kBatch, 0.05);
  const sdk::PolicyService policy = f.service();
  const Advantages adv = RandomAdvantages();
  // eta large enough that the indicator does not flip under the perturbation
  const sdk::MinibatchLoss loss = FocopsLoss(adv.a.data(), adv.ac.data(), f.old_logp().data(), {1.5, 0.7, 10.0, false});
  std::vector<double> dlogp, dkl;
  Loss(policy, loss, &dlogp, &dkl);
  std::vector<int64_t> all(kBatch);
  std::iota(all.begin(), all.end(), 0);
  const std::vector<double> grad = policy.Backward(all, dlogp, dkl);
  std::vector<double> theta = policy.GetParams();
  for (size_t i = 0; i < theta.size(); ++i) {
    const double saved = theta[i];
    theta[i] = saved + 1e-6;
    policy.SetParams(theta);
    const double up = Loss(policy, loss, nullptr, nullptr);
    theta[i] = saved - 1e-6;
    policy.SetParams(theta);
    const double down = Loss(policy, loss, nullptr, nullptr);
    theta[i] = saved;
    policy.SetParams(theta);
    EXPECT_NEAR(grad[i], (up - down) / 2e-6, 1e-6 * (1 + std::abs(grad[i]))) << "parameter " << i;
  }
}

TEST_P(FocopsGradient, SamplesBeyondEtaContributeNothing) {
  PolicyFixture f(GetParam(), kBatch, 0.3);
  const Advantages adv = RandomAdvantages();
  std::vector<double> dlogp, dkl, logp(kBatch), kl(kBatch);
  std::vector<int64_t> all(kBatch);
  std::iota(all.begin(), all.end(), 0);
  f.service().Evaluate(all, logp, kl, {});
  std::vector<double> sorted = kl;
  std::sort(sorted.begin(), sorted.end());
  const double eta = sorted[kBatch / 2];  // half the samples are beyond eta
  Loss(f.service(), FocopsLoss(adv.a.data(), adv.ac.data(), f.old_logp().data(), {1.5, 0.0, eta, false}), &dlogp, &dkl);
  int kept = 0;
  for (int i = 0; i < kBatch; ++i) {
    if (kl[i] > eta) {
      EXPECT_EQ(dlogp[i], 0.0);
      EXPECT_EQ(dkl[i], 0.0);
    } else {
      EXPECT_DOUBLE_EQ(dkl[i], 1.0 / kBatch);
      ++kept;
    }
  }
  EXPECT_EQ(kept, kBatch / 2 + 1);
}

TEST_P(FocopsGradient, AtThetaKWithNuZeroTheDirectionIsTheScaledPolicyGradient) {
  // at theta_k, r = 1 and grad KL = 0, so grad L = -(1 / (lambda N)) sum_i A_i grad log pi(a_i|s_i)
  PolicyFixture f(GetParam(), kBatch, 0.0);
  const sdk::PolicyService policy = f.service();
  const Advantages adv = RandomAdvantages();
  const double lambda = 1.5;
  std::vector<double> dlogp, dkl;
  Loss(policy, FocopsLoss(adv.a.data(), adv.ac.data(), f.old_logp().data(), {lambda, 0.0, 0.02, false}), &dlogp, &dkl);
  std::vector<int64_t> all(kBatch);
  std::iota(all.begin(), all.end(), 0);
  const std::vector<double> grad = policy.Backward(all, dlogp, dkl);
  std::vector<double> coefficients(kBatch);
  for (int i = 0; i < kBatch; ++i) coefficients[i] = -adv.a[i] / (lambda * kBatch);
  const std::vector<double> expected = policy.Backward(all, coefficients, {});
  for (size_t i = 0; i < grad.size(); ++i) EXPECT_NEAR(grad[i], expected[i], 1e-12) << "parameter " << i;
}

INSTANTIATE_TEST_SUITE_P(Kinds, FocopsGradient, ::testing::Values(ActionKind::kGaussian, ActionKind::kCategorical));

TEST(FocopsLoss, OmniSafeVariantDividesTheAdvantageByOnePlusNu) {
  const double a[] = {2.0}, ac[] = {1.0}, old_logp[] = {-1.0};
  const int64_t idx[] = {0};
  const double logp[] = {-1.0}, kl[] = {0.0};
  double dlogp[1], dkl[1];
  const double paper = FocopsLoss(a, ac, old_logp, {2.0, 0.5, 0.02, false})(idx, logp, kl, dlogp, dkl);
  EXPECT_DOUBLE_EQ(paper, -(2.0 - 0.5) / 2.0);
  const double omnisafe = FocopsLoss(a, ac, old_logp, {2.0, 0.5, 0.02, true})(idx, logp, kl, dlogp, dkl);
  EXPECT_DOUBLE_EQ(omnisafe, -(2.0 - 0.5) / 1.5 / 2.0);
}

TEST(MinibatchEpochs, EarlyStoppingAtItsBoundaries) {
  testing::PolicyFixture f(ActionKind::kCategorical, 128, 0.0);
  const Advantages adv = RandomAdvantages();
  std::vector<double> a(128), ac(128);
  for (int i = 0; i < 128; ++i) a[i] = adv.a[i % kBatch], ac[i] = adv.ac[i % kBatch];
  const sdk::MinibatchLoss loss = FocopsLoss(a.data(), ac.data(), f.old_logp().data(), {1.5, 0.0, 1.0, false});
  // any movement exceeds a target of 0: one epoch, then stop
  sdk::EpochResult r = sdk::RunMinibatchEpochs(f.service(), 128, {10, 32, 0.0, 40.0}, loss);
  EXPECT_EQ(r.epochs_run, 1);
  EXPECT_GT(r.mean_kl, 0.0);
  // an unreachable target: every epoch runs
  testing::PolicyFixture g(ActionKind::kCategorical, 128, 0.0);
  r = sdk::RunMinibatchEpochs(g.service(), 128, {4, 32, 1e9, 40.0}, loss);
  EXPECT_EQ(r.epochs_run, 4);
}

}  // namespace
}  // namespace srl::focops
