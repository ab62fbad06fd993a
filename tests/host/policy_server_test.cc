// The host's policy service as a plugin sees it: through the C table only.
#include "framework/host/policy_server.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace srl::host {
namespace {

class PolicyServerTest : public ::testing::Test {
 protected:
  PolicyServerTest()
      : policy_(ActionKind::kGaussian, 3, 2, {8}, -0.5),
        optimizer_(policy_.num_params()),
        rng_(5),
        server_(policy_, optimizer_, rng_) {
    Rng init(1);
    policy_.Initialize(init);
    obs_ = Eigen::MatrixXd::Random(3, 10);
    std::vector<Rng> rngs;
    for (int i = 0; i < 10; ++i) rngs.emplace_back(100 + i);
    Eigen::VectorXd logp;
    policy_.Sample(obs_, rngs, actions_, logp, outputs_);
    server_.Bind(PolicyBatch<double>{&obs_, &actions_, &outputs_, policy_.log_std()}, 0.01);
    s_ = server_.service();
  }

  Policy<double> policy_;
  Adam<double> optimizer_;
  Rng rng_;
  PolicyServer<double> server_;
  Eigen::MatrixXd obs_, actions_, outputs_;
  srl_policy_service s_;
  char message_[256] = {0};
  srl_error err_{message_, sizeof(message_)};
};

TEST_F(PolicyServerTest, EvaluateMatchesThePolicyOnTheSelectedSamples) {
  const int64_t idx[] = {7, 2};
  double logp[2], kl[2], ent[2];
  ASSERT_EQ(s_.evaluate(s_.ctx, idx, 2, logp, kl, ent, &err_), SRL_OK);
  for (int j = 0; j < 2; ++j) {
    double expected;
    policy_.Evaluate(obs_.col(idx[j]), actions_.col(idx[j]), outputs_.col(idx[j]), policy_.log_std(), &expected,
                     nullptr, nullptr);
    EXPECT_DOUBLE_EQ(logp[j], expected);
    EXPECT_NEAR(kl[j], 0.0, 1e-12);  // theta is still theta_k
  }
}

TEST_F(PolicyServerTest, BackwardIsTheGradientOfTheWeightedSum) {
  const int64_t idx[] = {0, 4, 9};
  const double dlogp[] = {0.3, -1.0, 0.5};
  std::vector<double> grad(policy_.num_params());
  ASSERT_EQ(s_.backward(s_.ctx, idx, 3, dlogp, nullptr, grad.data(), &err_), SRL_OK);
  const auto loss = [&] {
    double logp[3];
    s_.evaluate(s_.ctx, idx, 3, logp, nullptr, nullptr, &err_);
    return dlogp[0] * logp[0] + dlogp[1] * logp[1] + dlogp[2] * logp[2];
  };
  auto& theta = policy_.params();
  for (size_t i = 0; i < theta.size(); i += 7) {
    const double saved = theta[i];
    theta[i] = saved + 1e-6;
    const double up = loss();
    theta[i] = saved - 1e-6;
    const double down = loss();
    theta[i] = saved;
    EXPECT_NEAR(grad[i], (up - down) / 2e-6, 1e-6) << "parameter " << i;
  }
}

TEST_F(PolicyServerTest, FisherVectorProductAddsDamping) {
  const int64_t idx[] = {1, 3, 5};
  std::vector<double> v(policy_.num_params()), plain(v.size()), damped(v.size());
  for (size_t i = 0; i < v.size(); ++i) v[i] = std::sin(1.0 + i);
  ASSERT_EQ(s_.fisher_vector_product(s_.ctx, idx, 3, v.data(), 0.0, plain.data(), &err_), SRL_OK);
  ASSERT_EQ(s_.fisher_vector_product(s_.ctx, idx, 3, v.data(), 0.1, damped.data(), &err_), SRL_OK);
  for (size_t i = 0; i < v.size(); ++i) EXPECT_NEAR(damped[i] - plain[i], 0.1 * v[i], 1e-12);
  // a Fisher matrix is positive semi-definite
  EXPECT_GE(std::inner_product(v.begin(), v.end(), plain.begin(), 0.0), 0.0);
}

TEST_F(PolicyServerTest, RefusesBadInputWithAMessage) {
  const int64_t bad[] = {10};
  double logp;
  EXPECT_EQ(s_.evaluate(s_.ctx, bad, 1, &logp, nullptr, nullptr, &err_), SRL_ERR_INVALID_ARGUMENT);
  EXPECT_STREQ(message_, "sample index 10 outside the batch of 10");
  EXPECT_EQ(s_.evaluate(s_.ctx, bad, 0, &logp, nullptr, nullptr, &err_), SRL_ERR_INVALID_ARGUMENT);
  std::vector<double> theta(policy_.num_params(), 0.0);
  theta[3] = std::nan("");
  const AlignedVector<double> before = policy_.params();
  EXPECT_EQ(s_.set_params(s_.ctx, theta.data(), &err_), SRL_ERR_NUMERIC);
  EXPECT_STREQ(message_, "params[3] is not finite");
  EXPECT_EQ(policy_.params(), before);
  EXPECT_EQ(s_.optimizer_step(s_.ctx, theta.data(), &err_), SRL_ERR_NUMERIC);
}

TEST_F(PolicyServerTest, OptimizerStepUsesTheBoundLearningRate) {
  std::vector<double> grad(policy_.num_params(), 0.0);
  grad[0] = 2.0;
  const AlignedVector<double> before = policy_.params();
  ASSERT_EQ(s_.optimizer_step(s_.ctx, grad.data(), &err_), SRL_OK);
  // Adam's first step moves each coordinate with a nonzero gradient by about lr
  EXPECT_NEAR(policy_.params()[0], before[0] - 0.01, 1e-8);
  EXPECT_EQ(policy_.params()[1], before[1]);
}

TEST_F(PolicyServerTest, PermutationIsSeededAndComplete) {
  std::vector<int64_t> a(50), b(50);
  ASSERT_EQ(s_.permutation(s_.ctx, a.data(), 50, &err_), SRL_OK);
  std::vector<int64_t> sorted = a;
  std::sort(sorted.begin(), sorted.end());
  for (int64_t i = 0; i < 50; ++i) EXPECT_EQ(sorted[i], i);
  rng_ = Rng(5);
  ASSERT_EQ(s_.permutation(s_.ctx, b.data(), 50, &err_), SRL_OK);
  EXPECT_EQ(a, b);
  ASSERT_EQ(s_.permutation(s_.ctx, b.data(), 50, &err_), SRL_OK);
  EXPECT_NE(a, b);
}

// backward_to (ABI 1.6) is the exact gradient of sum_j (dlogp_j logp_j + dkl_j KL(pi_theta
// || pi_ref)_j): central differences of evaluate's log-probs and kl_to's KLs agree with it
// in every parameter, the log-std included (the core policy's KL gradient against any
// distribution, Categorical too, is checked in PolicyKindTest.BackwardMatchesFiniteDifferences).
TEST_F(PolicyServerTest, BackwardToIsTheGradientOfTheKlToAReference) {
  const int64_t idx[] = {2, 3, 7};
  const double dlogp[] = {0.4, -0.2, 0.1}, dkl[] = {1.0, 0.5, -0.7};
  const int64_t n = policy_.num_params();
  std::vector<double> theta(n), reference(n), grad(n);
  ASSERT_EQ(s_.get_params(s_.ctx, theta.data(), &err_), SRL_OK);
  for (int64_t i = 0; i < n; ++i) reference[i] = theta[i] + 0.2 * std::cos(3.0 + static_cast<double>(i));
  ASSERT_EQ(s_.backward_to(s_.ctx, idx, 3, reference.data(), dlogp, dkl, grad.data(), &err_), SRL_OK) << message_;
  const auto loss = [&](const std::vector<double>& at) {
    double logp[3], kl[3];
    EXPECT_EQ(s_.set_params(s_.ctx, at.data(), &err_), SRL_OK);
    EXPECT_EQ(s_.evaluate(s_.ctx, idx, 3, logp, nullptr, nullptr, &err_), SRL_OK);
    EXPECT_EQ(s_.kl_to(s_.ctx, idx, 3, reference.data(), kl, &err_), SRL_OK);
    double sum = 0.0;
    for (int j = 0; j < 3; ++j) sum += dlogp[j] * logp[j] + dkl[j] * kl[j];
    return sum;
  };
  for (int64_t i = 0; i < n; ++i) {
    std::vector<double> up = theta, down = theta;
    up[i] += 1e-6, down[i] -= 1e-6;
    EXPECT_NEAR(grad[i], (loss(up) - loss(down)) / 2e-6, 1e-6) << "parameter " << i;
  }
  // at theta = reference the KL's gradient vanishes: only the log-prob part is left
  std::vector<double> only_logp(n);
  ASSERT_EQ(s_.set_params(s_.ctx, reference.data(), &err_), SRL_OK);
  ASSERT_EQ(s_.backward_to(s_.ctx, idx, 3, reference.data(), dlogp, dkl, grad.data(), &err_), SRL_OK);
  ASSERT_EQ(s_.backward_to(s_.ctx, idx, 3, reference.data(), dlogp, nullptr, only_logp.data(), &err_), SRL_OK);
  for (int64_t i = 0; i < n; ++i) EXPECT_NEAR(grad[i], only_logp[i], 1e-12) << "parameter " << i;
}

// kl_to (ABI 1.3) is evaluate's KL against any parameter vector: 0 against theta itself,
// evaluate's KL against the sampling parameters theta_k, KL(pi_theta || pi_ref) computed
// from the policy at the reference parameters otherwise; theta is left as it was.
TEST_F(PolicyServerTest, KlToComparesWithAnyParameterVector) {
  const int64_t idx[] = {1, 5, 8};
  const int64_t n = policy_.num_params();
  std::vector<double> theta_k(n), moved(n), reference(n);
  ASSERT_EQ(s_.get_params(s_.ctx, theta_k.data(), &err_), SRL_OK);
  for (int64_t i = 0; i < n; ++i) moved[i] = theta_k[i] + 0.05 * std::sin(1.0 + static_cast<double>(i));
  for (int64_t i = 0; i < n; ++i) reference[i] = theta_k[i] - 0.03 * std::cos(2.0 + static_cast<double>(i));
  ASSERT_EQ(s_.set_params(s_.ctx, moved.data(), &err_), SRL_OK);

  double self[3], to_k[3], kl_k[3], to_ref[3];
  ASSERT_EQ(s_.kl_to(s_.ctx, idx, 3, moved.data(), self, &err_), SRL_OK) << message_;
  ASSERT_EQ(s_.kl_to(s_.ctx, idx, 3, theta_k.data(), to_k, &err_), SRL_OK) << message_;
  ASSERT_EQ(s_.evaluate(s_.ctx, idx, 3, nullptr, kl_k, nullptr, &err_), SRL_OK);
  ASSERT_EQ(s_.kl_to(s_.ctx, idx, 3, reference.data(), to_ref, &err_), SRL_OK) << message_;
  std::vector<double> after(n);
  ASSERT_EQ(s_.get_params(s_.ctx, after.data(), &err_), SRL_OK);
  EXPECT_EQ(after, moved);

  // pi_ref's outputs on the samples, from a policy that holds the reference parameters
  Policy<double> at_reference = policy_;
  std::copy(reference.begin(), reference.end(), at_reference.params().begin());
  for (int j = 0; j < 3; ++j) {
    EXPECT_NEAR(self[j], 0.0, 1e-12);
    EXPECT_GT(kl_k[j], 1e-6);  // theta moved
    EXPECT_NEAR(to_k[j], kl_k[j], 1e-12);
    const Policy<double>::Snapshot ref = at_reference.Distribution(obs_.col(idx[j]));
    double expected;
    policy_.Evaluate(obs_.col(idx[j]), actions_.col(idx[j]), ref.outputs, ref.log_std, nullptr, &expected, nullptr);
    EXPECT_GT(expected, 1e-6);
    EXPECT_NEAR(to_ref[j], expected, 1e-12);
  }
  std::vector<double> bad = reference;
  bad[0] = std::nan("");
  EXPECT_EQ(s_.kl_to(s_.ctx, idx, 3, bad.data(), to_ref, &err_), SRL_ERR_NUMERIC);
}

}  // namespace
}  // namespace srl::host
