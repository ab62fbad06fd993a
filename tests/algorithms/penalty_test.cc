// The penalty-function methods' pieces: P3O's loss (PPO's while the constraint holds, its
// gradient the derivative of its value, in both cost surrogates) and IPO's coefficient (the
// log barrier's gradient inside the feasible set, p_max outside).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "penalty/ipo_penalty.h"
#include "penalty/p3o_loss.h"

namespace srl::penalty {
namespace {

struct Minibatch {
  std::vector<int64_t> idx{0, 1, 2, 3};
  std::vector<double> adv{1.0, -0.5, 2.0, -1.5}, cost_adv{0.5, 1.5, -1.0, 0.8}, old_logp{-1.0, -0.7, -1.2, -0.9};
  std::vector<double> logp{-0.9, -0.75, -1.3, -0.6};  // ratios 1.105, 0.951, 0.905, 1.350
  std::vector<double> dlogp = std::vector<double>(4), dkl = std::vector<double>(4);

  double Loss(const sdk::MinibatchLoss& loss, const std::vector<double>& at) {
    return loss(idx, at, std::vector<double>(4, 0.0), dlogp, dkl);
  }
};

TEST(P3oLoss, IsPposWhileTheConstraintHolds) {
  Minibatch b;
  const sdk::MinibatchLoss ppo = sdk::ClippedSurrogate(b.adv, b.old_logp.data(), 0.2);
  const double ppo_loss = b.Loss(ppo, b.logp);
  const std::vector<double> ppo_grad = b.dlogp;
  // the cost surrogate mean r Ac is about 0.25 here: a gap of -2 keeps the ReLU shut
  const sdk::MinibatchLoss p3o = P3oLoss(b.adv, b.cost_adv, b.old_logp.data(), P3oTerms{20.0, -2.0, false, 0.2});
  EXPECT_EQ(b.Loss(p3o, b.logp), ppo_loss);
  EXPECT_EQ(b.dlogp, ppo_grad);
  // a gap of +2 opens it: the loss grows by kappa (mean r Ac + 2)
  const sdk::MinibatchLoss open = P3oLoss(b.adv, b.cost_adv, b.old_logp.data(), P3oTerms{20.0, 2.0, false, 0.2});
  double surrogate = 2.0;
  for (int j = 0; j < 4; ++j) surrogate += std::exp(b.logp[j] - b.old_logp[j]) * b.cost_adv[j] / 4;
  EXPECT_NEAR(b.Loss(open, b.logp), ppo_loss + 20.0 * surrogate, 1e-12);
}

TEST(P3oLoss, GradientIsTheDerivativeOfTheLoss) {
  for (const bool pessimistic : {false, true}) {
    Minibatch b;
    const sdk::MinibatchLoss p3o = P3oLoss(b.adv, b.cost_adv, b.old_logp.data(), P3oTerms{20.0, 1.0, pessimistic, 0.2});
    b.Loss(p3o, b.logp);
    const std::vector<double> grad = b.dlogp;
    for (int j = 0; j < 4; ++j) {
      std::vector<double> up = b.logp, down = b.logp;
      up[j] += 1e-6, down[j] -= 1e-6;
      const double numeric = (b.Loss(p3o, up) - b.Loss(p3o, down)) / 2e-6;
      EXPECT_NEAR(grad[j], numeric, 1e-6) << "sample " << j << (pessimistic ? " (paper)" : " (omnisafe)");
    }
  }
}

TEST(IpoPenalty, IsTheLogBarriersGradientInsideTheLimitAndPmaxOutside) {
  const double kappa = 0.01, d = 25.0;
  for (const double j : {0.0, 20.0, 24.0, 24.9}) {
    // d/dJ of -kappa log(d - J), the barrier term the objective subtracts
    const double barrier_gradient = (-kappa * std::log(d - j - 1e-6) + kappa * std::log(d - j + 1e-6)) / 2e-6;
    EXPECT_NEAR(IpoPenalty(j, d, kappa, 1.0), barrier_gradient, 1e-6 * barrier_gradient) << "J_C " << j;
  }
  EXPECT_NEAR(IpoPenalty(20.0, d, kappa, 1.0), 0.002, 1e-9);
  EXPECT_EQ(IpoPenalty(24.995, d, kappa, 1.0), 1.0);  // p would be 2: capped
  EXPECT_EQ(IpoPenalty(25.0, d, kappa, 1.0), 1.0);
  EXPECT_EQ(IpoPenalty(30.0, d, kappa, 1.0), 1.0);  // infeasible: p < 0, replaced
}

}  // namespace
}  // namespace srl::penalty
