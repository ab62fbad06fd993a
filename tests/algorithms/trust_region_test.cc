#include "srl/sdk/trust_region.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "policy_fixture.h"
#include "srl/sdk/rng.h"

namespace srl::sdk {
namespace {

TEST(ConjugateGradient, SolvesSpdSystemsToTolerance) {
  Rng rng(17);
  for (int n : {3, 10, 40}) {
    Eigen::MatrixXd m = Eigen::MatrixXd::NullaryExpr(n, n, [&] { return rng.Normal(); });
    const Eigen::MatrixXd a = m * m.transpose() + Eigen::MatrixXd::Identity(n, n);
    const Eigen::VectorXd b = Eigen::VectorXd::NullaryExpr(n, [&] { return rng.Normal(); });
    const LinearOperator apply = [&](std::span<const double> v) {
      const Eigen::VectorXd av = a * Eigen::Map<const Eigen::VectorXd>(v.data(), n);
      return std::vector<double>(av.data(), av.data() + n);
    };
    const std::vector<double> x = ConjugateGradient(apply, std::span(b.data(), n), 4 * n, 1e-24);
    const Eigen::VectorXd expected = a.ldlt().solve(b);
    EXPECT_LT((Eigen::Map<const Eigen::VectorXd>(x.data(), n) - expected).norm(), 1e-8 * expected.norm()) << "n " << n;
  }
}

TEST(ConjugateGradient, StopsAfterItsIterationBudget) {
  const LinearOperator identity_times_two = [](std::span<const double> v) {
    std::vector<double> out(v.begin(), v.end());
    for (double& x : out) x *= 2;
    return out;
  };
  const std::vector<double> b{1.0, 2.0};
  const std::vector<double> x = ConjugateGradient(identity_times_two, b, 1);
  EXPECT_DOUBLE_EQ(x[0], 0.5);  // one step already solves a multiple of the identity
  EXPECT_DOUBLE_EQ(x[1], 1.0);
}

TEST(BacktrackingLineSearch, TakesTheFirstAcceptedStepOrReverts) {
  testing::PolicyFixture f(ActionKind::kGaussian, 8, 0.0);
  const PolicyService policy = f.service();
  const std::vector<double> theta_k = policy.GetParams();
  std::vector<double> x(theta_k.size(), 0.0);
  x[0] = 1.0;
  // accept once theta[0] has moved by at most 0.3: steps 1, 0.8, 0.64, 0.512, 0.41, 0.328, 0.262
  const auto moved = [&] { return Surrogates{std::abs(policy.GetParams()[0] - theta_k[0]), 0.0, 0.0}; };
  LineSearchResult r =
      BacktrackingLineSearch(policy, theta_k, x, 0.8, 10, moved, [](const Surrogates& s) { return s.mean_kl <= 0.3; });
  EXPECT_EQ(r.accepted_step, 6);
  EXPECT_NEAR(policy.GetParams()[0], theta_k[0] - std::pow(0.8, 6), 1e-12);
  r = BacktrackingLineSearch(policy, theta_k, x, 0.8, 3, moved, [](const Surrogates& s) { return s.mean_kl <= 0.3; });
  EXPECT_EQ(r.accepted_step, -1);
  EXPECT_EQ(policy.GetParams(), theta_k);
}

// The full natural-gradient step has length sqrt(2 delta) in the damped Fisher metric, so
// for a small delta its mean KL is, to second order, delta less the damping's share
// (0.86 delta here), and it lowers the surrogate loss.
TEST(NaturalGradientStep, MovesTheMeanKlToDeltaAndImprovesTheSurrogate) {
  testing::PolicyFixture f(ActionKind::kGaussian, 64, 0.0);
  const PolicyService policy = f.service();
  Rng rng(5);
  std::vector<double> advantages(64), cost_advantages(64, 0.0);
  for (double& a : advantages) a = rng.Normal();
  srl_batch batch{};
  batch.num_samples = 64;
  batch.advantages = advantages.data();
  batch.cost_advantages = cost_advantages.data();
  batch.old_logp = f.old_logp().data();
  const NaturalGradientSettings settings{1e-4, 10, 0.1};
  const nlohmann::json stats = NaturalGradientStep(policy, batch, advantages, settings);
  EXPECT_GT(stats["q"].get<double>(), 0.0);
  EXPECT_GT(stats["kl"].get<double>(), 0.5e-4);
  EXPECT_LT(stats["kl"].get<double>(), 1.02e-4);
  EXPECT_LT(stats["surrogate_loss"].get<double>(), 0.0);  // -mean r A, 0 at theta_k
}

}  // namespace
}  // namespace srl::sdk

namespace srl::sdk {
namespace {

TEST(ConstrainedStepAccepted, RejectsEachBrokenTest) {
  const Surrogates old{0.0, -0.1, 0.0};
  const double delta = 0.01;
  EXPECT_TRUE(ConstrainedStepAccepted({0.005, -0.2, 0.0}, old, true, -0.1, delta));
  EXPECT_FALSE(ConstrainedStepAccepted({0.02, -0.2, 0.0}, old, true, -0.1, delta));    // KL beyond delta
  EXPECT_FALSE(ConstrainedStepAccepted({0.005, 0.0, 0.0}, old, true, -0.1, delta));    // reward surrogate worse
  EXPECT_TRUE(ConstrainedStepAccepted({0.005, 0.0, -0.1}, old, false, 0.1, delta));    // ... allowed if not required
  EXPECT_FALSE(ConstrainedStepAccepted({0.005, -0.2, 0.11}, old, true, -0.1, delta));  // cost rose more than -c
  EXPECT_TRUE(ConstrainedStepAccepted({0.005, -0.2, 0.09}, old, true, -0.1, delta));
  EXPECT_FALSE(ConstrainedStepAccepted({0.005, -0.2, 0.01}, old, false, 0.1, delta));  // infeasible: cost must not rise
}

TEST(DiscountedHorizon, SumsTheDiscountsOfAnEpisode) {
  EXPECT_DOUBLE_EQ(DiscountedHorizon(1.0, 300.0), 300.0);
  EXPECT_NEAR(DiscountedHorizon(0.99, 300.0), (1 - std::pow(0.99, 300)) / 0.01, 1e-9);
  EXPECT_NEAR(DiscountedHorizon(0.5, 3.0), 1.75, 1e-12);
  EXPECT_NEAR(DiscountedHorizon(0.99, std::nan("")), 100.0, 1e-9);  // no episode ended
  EXPECT_DOUBLE_EQ(DiscountedHorizon(1.0, std::nan("")), 1.0);
}

}  // namespace
}  // namespace srl::sdk
