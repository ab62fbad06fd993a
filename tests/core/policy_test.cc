// Policy<double>: gradients and the Fisher-vector product against finite differences,
// log-prob / entropy / KL against closed forms, and the statistics of Sample.
#include "framework/core/policy.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <ostream>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "framework/core/adam.h"
#include "framework/core/mlp.h"
#include "srl/sdk/rng.h"

namespace srl {

// Readable parameter values in gtest's failure summaries (found by argument lookup).
inline void PrintTo(ActionKind kind, std::ostream* os) {
  *os << (kind == ActionKind::kGaussian ? "kGaussian" : "kCategorical");
}

namespace {

using PolicyD = Policy<double>;
using Matrix = PolicyD::Matrix;
using Vector = PolicyD::Vector;

constexpr int kObsDim = 4;
constexpr int kBatch = 6;
const std::vector<int> kHidden{8, 6};

int ActionSize(ActionKind kind) { return kind == ActionKind::kGaussian ? 3 : 4; }
std::string KindName(ActionKind kind) { return kind == ActionKind::kGaussian ? "Gaussian" : "Categorical"; }

Matrix RandomMatrix(Rng& rng, int rows, int cols, double scale = 1.0) {
  Matrix m(rows, cols);
  for (int j = 0; j < cols; ++j)
    for (int i = 0; i < rows; ++i) m(i, j) = scale * rng.Normal();
  return m;
}

std::vector<Rng> MakeRngs(uint64_t seed, int n) {
  std::vector<Rng> rngs;
  rngs.reserve(n);
  for (int j = 0; j < n; ++j) rngs.push_back(Rng::Stream(seed, "policy_test", j));
  return rngs;
}

// An initialized policy whose parameters are then perturbed so that every output (and the
// log-std) is generic rather than the near-zero, uniform values of a fresh initialization.
PolicyD MakePolicy(ActionKind kind, uint64_t seed) {
  PolicyD pi(kind, kObsDim, ActionSize(kind), kHidden, -0.3);
  Rng rng(seed);
  pi.Initialize(rng);
  for (double& p : pi.params()) p += 0.3 * rng.Normal();
  return pi;
}

// The network's outputs for `obs`, via Sample (which documents that it writes them).
Matrix Outputs(PolicyD& pi, const Matrix& obs) {
  std::vector<Rng> rngs = MakeRngs(1, static_cast<int>(obs.cols()));
  Matrix actions, outputs;
  Vector logp;
  pi.Sample(obs, rngs, actions, logp, outputs);
  return outputs;
}

// Actions that are valid for `kind`: Gaussian near 0, Categorical indices in [0, n).
Matrix RandomActions(ActionKind kind, Rng& rng, int batch) {
  if (kind == ActionKind::kGaussian) return RandomMatrix(rng, 3, batch);
  Matrix a(1, batch);
  for (int j = 0; j < batch; ++j) a(0, j) = static_cast<double>(rng.Below(4));
  return a;
}

bool Close(double a, double b, double rel, double abs_floor) {
  return std::abs(a - b) <= rel * std::max(std::abs(a), std::abs(b)) + abs_floor;
}

class PolicyKindTest : public ::testing::TestWithParam<ActionKind> {};

TEST_P(PolicyKindTest, ShapesAndInitialize) {
  const ActionKind kind = GetParam();
  PolicyD pi(kind, kObsDim, ActionSize(kind), kHidden, -0.7);
  const int64_t net_params = (4 * 8 + 8) + (8 * 6 + 6) + (6 * ActionSize(kind) + ActionSize(kind));
  const int64_t tail = kind == ActionKind::kGaussian ? 3 : 0;
  EXPECT_EQ(pi.num_params(), net_params + tail);
  EXPECT_EQ(pi.action_dim(), kind == ActionKind::kGaussian ? 3 : 1);
  Rng rng(2);
  pi.Initialize(rng);
  const Vector ls = pi.log_std();
  ASSERT_EQ(ls.size(), tail);
  for (int d = 0; d < ls.size(); ++d) EXPECT_EQ(ls[d], -0.7);
  // output biases are 0, just before the log-std tail
  for (int i = 0; i < ActionSize(kind); ++i)
    EXPECT_EQ(pi.params()[net_params - ActionSize(kind) + i], 0.0) << "output bias " << i;
}

// (a) Backward of sum_j (dlogp_j logp_j + dkl_j kl_j) against finite differences of Evaluate
// over every entry of theta, including the Gaussian log-std tail.
TEST_P(PolicyKindTest, BackwardMatchesFiniteDifferences) {
  const ActionKind kind = GetParam();
  PolicyD pi = MakePolicy(kind, 10);
  PolicyD old = pi;
  Rng rng(20);
  for (double& p : old.params()) p += 0.2 * rng.Normal();
  const Matrix obs = RandomMatrix(rng, kObsDim, kBatch);
  const Matrix actions = RandomActions(kind, rng, kBatch);
  const Matrix old_outputs = Outputs(old, obs);
  const Vector old_ls = old.log_std();
  std::vector<double> dlogp(kBatch), dkl(kBatch);
  for (int j = 0; j < kBatch; ++j) {
    dlogp[j] = rng.Normal();
    dkl[j] = rng.Normal();
  }

  auto objective = [&](PolicyD& p) {
    std::vector<double> logp(kBatch), kl(kBatch);
    p.Evaluate(obs, actions, old_outputs, old_ls, logp.data(), kl.data(), nullptr);
    double f = 0;
    for (int j = 0; j < kBatch; ++j) f += dlogp[j] * logp[j] + dkl[j] * kl[j];
    return f;
  };
  // KL must be far from 0 so that its gradient is exercised.
  {
    std::vector<double> kl(kBatch);
    pi.Evaluate(obs, actions, old_outputs, old_ls, nullptr, kl.data(), nullptr);
    for (int j = 0; j < kBatch; ++j) ASSERT_GT(kl[j], 1e-3) << "column " << j;
  }

  // Backward writes (does not add): pre-fill with garbage.
  std::vector<double> grad(pi.num_params(), 123.0);
  pi.Backward(obs, actions, old_outputs, old_ls, dlogp.data(), dkl.data(), grad.data());

  const double h = 1e-5;
  int failures = 0;
  for (int64_t i = 0; i < pi.num_params(); ++i) {
    const double saved = pi.params()[i];
    pi.params()[i] = saved + h;
    const double fp = objective(pi);
    pi.params()[i] = saved - h;
    const double fm = objective(pi);
    pi.params()[i] = saved;
    const double numeric = (fp - fm) / (2 * h);
    const bool ok = Close(grad[i], numeric, 1e-6, 1e-8);
    if (!ok) ++failures;
    EXPECT_TRUE(ok) << KindName(kind) << " parameter " << i << " of " << pi.num_params()
                    << (i >= pi.num_params() - pi.log_std().size() ? " (log-std)" : "") << ": analytic " << grad[i]
                    << " numeric " << numeric;
  }
  EXPECT_EQ(failures, 0);
}

// Null coefficient arrays count as zero: each half equals the full gradient with the
// other coefficients zeroed, and the halves sum to the full gradient.
TEST_P(PolicyKindTest, BackwardNullCoefficientsCountAsZero) {
  const ActionKind kind = GetParam();
  PolicyD pi = MakePolicy(kind, 11);
  PolicyD old = pi;
  Rng rng(21);
  for (double& p : old.params()) p += 0.2 * rng.Normal();
  const Matrix obs = RandomMatrix(rng, kObsDim, kBatch);
  const Matrix actions = RandomActions(kind, rng, kBatch);
  const Matrix old_outputs = Outputs(old, obs);
  const Vector old_ls = old.log_std();
  std::vector<double> dlogp(kBatch), dkl(kBatch), zeros(kBatch, 0.0);
  for (int j = 0; j < kBatch; ++j) {
    dlogp[j] = rng.Normal();
    dkl[j] = rng.Normal();
  }
  const int64_t n = pi.num_params();
  std::vector<double> full(n), only_logp(n), only_kl(n), ref_logp(n), ref_kl(n);
  pi.Backward(obs, actions, old_outputs, old_ls, dlogp.data(), dkl.data(), full.data());
  pi.Backward(obs, actions, old_outputs, old_ls, dlogp.data(), nullptr, only_logp.data());
  pi.Backward(obs, actions, old_outputs, old_ls, nullptr, dkl.data(), only_kl.data());
  pi.Backward(obs, actions, old_outputs, old_ls, dlogp.data(), zeros.data(), ref_logp.data());
  pi.Backward(obs, actions, old_outputs, old_ls, zeros.data(), dkl.data(), ref_kl.data());
  double norm = 0;
  for (int64_t i = 0; i < n; ++i) {
    EXPECT_NEAR(only_logp[i], ref_logp[i], 1e-12) << "parameter " << i;
    EXPECT_NEAR(only_kl[i], ref_kl[i], 1e-12) << "parameter " << i;
    EXPECT_NEAR(only_logp[i] + only_kl[i], full[i], 1e-12) << "parameter " << i;
    norm += only_logp[i] * only_logp[i] + only_kl[i] * only_kl[i];
  }
  EXPECT_GT(norm, 1e-4);
}

// (b) KL of a policy to itself is 0 and so is its gradient.
TEST_P(PolicyKindTest, KlOfIdenticalPoliciesIsZero) {
  const ActionKind kind = GetParam();
  PolicyD pi = MakePolicy(kind, 12);
  Rng rng(22);
  const Matrix obs = RandomMatrix(rng, kObsDim, kBatch);
  const Matrix actions = RandomActions(kind, rng, kBatch);
  const Matrix own_outputs = Outputs(pi, obs);
  const Vector own_ls = pi.log_std();
  std::vector<double> kl(kBatch, -1.0);
  pi.Evaluate(obs, actions, own_outputs, own_ls, nullptr, kl.data(), nullptr);
  for (int j = 0; j < kBatch; ++j) EXPECT_NEAR(kl[j], 0.0, 1e-14) << "column " << j;

  std::vector<double> dkl(kBatch);
  for (int j = 0; j < kBatch; ++j) dkl[j] = 1.0 + rng.Uniform();
  std::vector<double> grad(pi.num_params(), 7.0);
  pi.Backward(obs, actions, own_outputs, own_ls, nullptr, dkl.data(), grad.data());
  for (int64_t i = 0; i < pi.num_params(); ++i) EXPECT_NEAR(grad[i], 0.0, 1e-13) << "parameter " << i;
}

// (c) The Fisher-vector product is the Hessian of mean_j KL at theta = theta_old: central
// differences of the gradient of mean_j kl_j (dkl = 1/B, old = the unperturbed policy),
// at theta_old +- eps v.
TEST_P(PolicyKindTest, FisherVectorProductMatchesHessianOfKl) {
  const ActionKind kind = GetParam();
  PolicyD pi = MakePolicy(kind, 13);
  Rng rng(23);
  const Matrix obs = RandomMatrix(rng, kObsDim, kBatch);
  const Matrix actions = RandomActions(kind, rng, kBatch);
  const Matrix old_outputs = Outputs(pi, obs);
  const Vector old_ls = pi.log_std();
  const auto theta_old = pi.params();  // a copy, whatever container params() uses
  const int64_t n = pi.num_params();
  std::vector<double> v(n);
  for (double& x : v) x = rng.Normal();

  std::vector<double> fvp(n, 5.0);  // written, not added to
  pi.FisherVectorProduct(obs, v.data(), fvp.data());
  EXPECT_EQ(pi.params(), theta_old);

  const std::vector<double> dkl(kBatch, 1.0 / kBatch);
  const double eps = 1e-5;
  std::vector<double> gp(n), gm(n);
  for (int64_t i = 0; i < n; ++i) pi.params()[i] = theta_old[i] + eps * v[i];
  pi.Backward(obs, actions, old_outputs, old_ls, nullptr, dkl.data(), gp.data());
  for (int64_t i = 0; i < n; ++i) pi.params()[i] = theta_old[i] - eps * v[i];
  pi.Backward(obs, actions, old_outputs, old_ls, nullptr, dkl.data(), gm.data());
  pi.params() = theta_old;

  double scale = 0;
  for (double x : fvp) scale = std::max(scale, std::abs(x));
  ASSERT_GT(scale, 1e-3);
  int failures = 0;
  for (int64_t i = 0; i < n; ++i) {
    const double numeric = (gp[i] - gm[i]) / (2 * eps);
    const bool ok = Close(fvp[i], numeric, 1e-6, 1e-8 * scale);
    if (!ok) ++failures;
    EXPECT_TRUE(ok) << KindName(kind) << " parameter " << i << " of " << n << ": fvp " << fvp[i] << " numeric "
                    << numeric;
  }
  EXPECT_EQ(failures, 0);
}

// The Fisher matrix is symmetric and positive semi-definite.
TEST_P(PolicyKindTest, FisherIsSymmetricPositiveSemiDefinite) {
  const ActionKind kind = GetParam();
  PolicyD pi = MakePolicy(kind, 14);
  Rng rng(24);
  const Matrix obs = RandomMatrix(rng, kObsDim, kBatch);
  const int64_t n = pi.num_params();
  std::vector<double> u(n), v(n), fu(n), fv(n);
  for (int64_t i = 0; i < n; ++i) {
    u[i] = rng.Normal();
    v[i] = rng.Normal();
  }
  pi.FisherVectorProduct(obs, u.data(), fu.data());
  pi.FisherVectorProduct(obs, v.data(), fv.data());
  double ufv = 0, vfu = 0, ufu = 0, vfv = 0;
  for (int64_t i = 0; i < n; ++i) {
    ufv += u[i] * fv[i];
    vfu += v[i] * fu[i];
    ufu += u[i] * fu[i];
    vfv += v[i] * fv[i];
  }
  EXPECT_NEAR(ufv, vfu, 1e-10 * std::max(1.0, std::abs(ufv)));
  EXPECT_GT(ufu, 0.0);
  EXPECT_GT(vfv, 0.0);
}

INSTANTIATE_TEST_SUITE_P(Kinds, PolicyKindTest, ::testing::Values(ActionKind::kGaussian, ActionKind::kCategorical),
                         [](const ::testing::TestParamInfo<ActionKind>& info) { return KindName(info.param); });

// The network's outputs, computed by a separate Mlp over the leading part of theta.
Matrix NetOutputs(const PolicyD& pi, int out_dim, const Matrix& obs) {
  std::vector<int> sizes{kObsDim};
  sizes.insert(sizes.end(), kHidden.begin(), kHidden.end());
  sizes.push_back(out_dim);
  Mlp<double> net(sizes);
  Mlp<double>::Workspace ws;
  return net.Forward(pi.params().data(), obs, ws);
}

// (d) Gaussian log-prob, entropy and KL(pi_theta || old) against the closed forms.
TEST(PolicyGaussianTest, LogProbEntropyKlMatchClosedForms) {
  PolicyD pi(ActionKind::kGaussian, kObsDim, 3, kHidden, 0.0);
  Rng rng(30);
  pi.Initialize(rng);
  for (double& p : pi.params()) p += 0.3 * rng.Normal();
  // distinct, asymmetric log-stds for the current and old policies
  const int64_t tail = pi.num_params() - 3;
  pi.params()[tail + 0] = -0.5;
  pi.params()[tail + 1] = 0.2;
  pi.params()[tail + 2] = 0.9;
  Vector old_ls(3);
  old_ls << 0.3, -0.4, 0.1;

  const Matrix obs = RandomMatrix(rng, kObsDim, kBatch);
  const Matrix actions = RandomMatrix(rng, 3, kBatch, 2.0);
  const Matrix old_outputs = RandomMatrix(rng, 3, kBatch);
  const Matrix mu = NetOutputs(pi, 3, obs);
  EXPECT_LT((Outputs(pi, obs) - mu).cwiseAbs().maxCoeff(), 1e-12);

  std::vector<double> logp(kBatch), kl(kBatch), entropy(kBatch);
  pi.Evaluate(obs, actions, old_outputs, old_ls, logp.data(), kl.data(), entropy.data());
  const double log_2pi = std::log(2 * std::numbers::pi);
  for (int j = 0; j < kBatch; ++j) {
    double lp = 0, ent = 0, k = 0;
    for (int d = 0; d < 3; ++d) {
      const double s = std::exp(pi.params()[tail + d]);
      const double so = std::exp(old_ls[d]);
      const double a = actions(d, j), m = mu(d, j), mo = old_outputs(d, j);
      lp += -(a - m) * (a - m) / (2 * s * s) - std::log(s) - 0.5 * log_2pi;
      ent += 0.5 * std::log(2 * std::numbers::pi * std::numbers::e * s * s);
      k += std::log(so / s) + (s * s + (m - mo) * (m - mo)) / (2 * so * so) - 0.5;
    }
    EXPECT_NEAR(logp[j], lp, 1e-12) << "column " << j;
    EXPECT_NEAR(entropy[j], ent, 1e-12) << "column " << j;
    EXPECT_NEAR(kl[j], k, 1e-12) << "column " << j;
  }
}

// (d) Categorical log-prob, entropy and KL against direct softmax computations.
TEST(PolicyCategoricalTest, LogProbEntropyKlMatchClosedForms) {
  PolicyD pi = MakePolicy(ActionKind::kCategorical, 31);
  Rng rng(31);
  const Matrix obs = RandomMatrix(rng, kObsDim, kBatch);
  const Matrix actions = RandomActions(ActionKind::kCategorical, rng, kBatch);
  const Matrix old_outputs = RandomMatrix(rng, 4, kBatch);
  const Matrix z = NetOutputs(pi, 4, obs);
  std::vector<double> logp(kBatch), kl(kBatch), entropy(kBatch);
  pi.Evaluate(obs, actions, old_outputs, Vector(), logp.data(), kl.data(), entropy.data());
  for (int j = 0; j < kBatch; ++j) {
    double sp = 0, sq = 0;
    for (int k = 0; k < 4; ++k) {
      sp += std::exp(z(k, j));
      sq += std::exp(old_outputs(k, j));
    }
    double ent = 0, k_pq = 0;
    for (int k = 0; k < 4; ++k) {
      const double p = std::exp(z(k, j)) / sp, q = std::exp(old_outputs(k, j)) / sq;
      ent -= p * std::log(p);
      k_pq += p * std::log(p / q);
    }
    const int a = static_cast<int>(actions(0, j));
    EXPECT_NEAR(logp[j], std::log(std::exp(z(a, j)) / sp), 1e-12) << "column " << j;
    EXPECT_NEAR(entropy[j], ent, 1e-12) << "column " << j;
    EXPECT_NEAR(kl[j], k_pq, 1e-12) << "column " << j;
  }
}

TEST(PolicyCategoricalTest, UniformLogitsHaveEntropyLogN) {
  PolicyD pi = MakePolicy(ActionKind::kCategorical, 32);
  // zero the output layer (W and b, the last 6 * 4 + 4 entries): every logit is 0
  const int64_t n = pi.num_params();
  for (int64_t i = n - (6 * 4 + 4); i < n; ++i) pi.params()[i] = 0.0;
  Rng rng(32);
  const Matrix obs = RandomMatrix(rng, kObsDim, kBatch);
  Matrix actions(1, kBatch);
  for (int j = 0; j < kBatch; ++j) actions(0, j) = j % 4;
  const Matrix old_outputs = Matrix::Constant(4, kBatch, 2.5);  // also uniform
  std::vector<double> logp(kBatch), kl(kBatch), entropy(kBatch);
  pi.Evaluate(obs, actions, old_outputs, Vector(), logp.data(), kl.data(), entropy.data());
  for (int j = 0; j < kBatch; ++j) {
    EXPECT_NEAR(entropy[j], std::log(4.0), 1e-14) << "column " << j;
    EXPECT_NEAR(logp[j], -std::log(4.0), 1e-14) << "column " << j;
    EXPECT_NEAR(kl[j], 0.0, 1e-14) << "column " << j;
  }
}

TEST(PolicyCategoricalTest, LargeLogitsStayFinite) {
  PolicyD pi = MakePolicy(ActionKind::kCategorical, 33);
  const int64_t n = pi.num_params();
  for (int64_t i = n - (6 * 4 + 4); i < n - 4; ++i) pi.params()[i] = 0.0;
  pi.params()[n - 4] = 1000.0;
  pi.params()[n - 3] = 0.0;
  pi.params()[n - 2] = -1000.0;
  pi.params()[n - 1] = 999.0;
  Rng rng(33);
  const Matrix obs = RandomMatrix(rng, kObsDim, 4);
  Matrix actions(1, 4);
  actions << 0, 1, 2, 3;
  const Matrix old_outputs = Matrix::Zero(4, 4);
  std::vector<double> logp(4), kl(4), entropy(4);
  pi.Evaluate(obs, actions, old_outputs, Vector(), logp.data(), kl.data(), entropy.data());
  const double lse = 1000.0 + std::log1p(std::exp(-1.0));
  EXPECT_NEAR(logp[0], 1000.0 - lse, 1e-9);
  EXPECT_NEAR(logp[1], 0.0 - lse, 1e-9);
  EXPECT_NEAR(logp[2], -1000.0 - lse, 1e-9);
  EXPECT_NEAR(logp[3], 999.0 - lse, 1e-9);
  for (int j = 0; j < 4; ++j) {
    EXPECT_TRUE(std::isfinite(kl[j])) << j;
    EXPECT_TRUE(std::isfinite(entropy[j])) << j;
  }
}

// (e) Sample: Gaussian actions have the policy's mean and std.
TEST(PolicySampleTest, GaussianMatchesMeanAndStd) {
  PolicyD pi = MakePolicy(ActionKind::kGaussian, 40);
  const int64_t tail = pi.num_params() - 3;
  pi.params()[tail + 0] = -1.0;
  pi.params()[tail + 1] = 0.0;
  pi.params()[tail + 2] = 0.5;
  constexpr int kN = 20000;
  Rng rng(40);
  const Matrix one = RandomMatrix(rng, kObsDim, 1);
  const Matrix obs = one.replicate(1, kN);
  std::vector<Rng> rngs = MakeRngs(4040, kN);
  Matrix actions, outputs;
  Vector logp;
  pi.Sample(obs, rngs, actions, logp, outputs);
  ASSERT_EQ(actions.rows(), 3);
  ASSERT_EQ(actions.cols(), kN);
  ASSERT_EQ(logp.size(), kN);
  const Matrix mu = NetOutputs(pi, 3, one);
  for (int d = 0; d < 3; ++d) {
    const double s = std::exp(pi.params()[tail + d]);
    const double mean = actions.row(d).mean();
    const double var = (actions.row(d).array() - mean).square().sum() / (kN - 1);
    EXPECT_NEAR(outputs(d, 0), mu(d, 0), 1e-12);
    EXPECT_NEAR(mean, mu(d, 0), 5 * s / std::sqrt(kN)) << "dimension " << d;
    EXPECT_NEAR(std::sqrt(var), s, 5 * s / std::sqrt(2.0 * kN)) << "dimension " << d;
  }
  // dimensions are drawn independently
  const double m0 = actions.row(0).mean(), m2 = actions.row(2).mean();
  const double cov = ((actions.row(0).array() - m0) * (actions.row(2).array() - m2)).sum() / (kN - 1);
  EXPECT_NEAR(cov / (std::exp(-1.0) * std::exp(0.5)), 0.0, 5.0 / std::sqrt(kN));
}

// (e) Sample: Categorical frequencies match the softmax of the logits.
TEST(PolicySampleTest, CategoricalFrequenciesMatchSoftmax) {
  PolicyD pi = MakePolicy(ActionKind::kCategorical, 41);
  const int64_t n = pi.num_params();
  pi.params()[n - 4] += 1.0;
  pi.params()[n - 3] -= 0.5;
  pi.params()[n - 2] += 0.3;
  constexpr int kN = 20000;
  Rng rng(41);
  const Matrix one = RandomMatrix(rng, kObsDim, 1);
  const Matrix obs = one.replicate(1, kN);
  std::vector<Rng> rngs = MakeRngs(4141, kN);
  Matrix actions, outputs;
  Vector logp;
  pi.Sample(obs, rngs, actions, logp, outputs);
  ASSERT_EQ(actions.rows(), 1);
  ASSERT_EQ(actions.cols(), kN);
  const Matrix z = NetOutputs(pi, 4, one);
  double sum = 0;
  for (int k = 0; k < 4; ++k) sum += std::exp(z(k, 0));
  std::vector<int> counts(4, 0);
  for (int j = 0; j < kN; ++j) {
    const double a = actions(0, j);
    ASSERT_EQ(a, std::floor(a));
    ASSERT_GE(a, 0);
    ASSERT_LT(a, 4);
    ++counts[static_cast<int>(a)];
  }
  double min_p = 1;
  for (int k = 0; k < 4; ++k) {
    const double p = std::exp(z(k, 0)) / sum;
    min_p = std::min(min_p, p);
    const double freq = static_cast<double>(counts[k]) / kN;
    EXPECT_NEAR(freq, p, 5 * std::sqrt(p * (1 - p) / kN)) << "action " << k;
  }
  for (int j = 0; j < 10; ++j) {
    const int a = static_cast<int>(actions(0, j));
    EXPECT_NEAR(logp[j], std::log(std::exp(z(a, 0)) / sum), 1e-12) << "column " << j;
  }
  ASSERT_GT(min_p, 0.02);  // every action is exercised
}

// (e) Sample's log-probs equal Evaluate's for the sampled actions; fixed seeds repeat.
TEST(PolicySampleTest, SampleLogProbMatchesEvaluateAndIsReproducible) {
  for (ActionKind kind : {ActionKind::kGaussian, ActionKind::kCategorical}) {
    SCOPED_TRACE(KindName(kind));
    PolicyD pi = MakePolicy(kind, 42);
    Rng rng(42);
    constexpr int kN = 50;
    const Matrix obs = RandomMatrix(rng, kObsDim, kN);
    std::vector<Rng> rngs = MakeRngs(77, kN);
    std::vector<Rng> rngs_copy = rngs;
    Matrix actions, outputs, actions2, outputs2, actions3, outputs3;
    Vector logp, logp2, logp3;
    pi.Sample(obs, rngs, actions, logp, outputs);
    pi.Sample(obs, rngs_copy, actions2, logp2, outputs2);
    EXPECT_EQ(actions, actions2);
    EXPECT_EQ(logp, logp2);
    // the streams advanced: a second draw differs
    pi.Sample(obs, rngs, actions3, logp3, outputs3);
    EXPECT_NE(actions, actions3);

    std::vector<double> eval_logp(kN);
    pi.Evaluate(obs, actions, outputs, pi.log_std(), eval_logp.data(), nullptr, nullptr);
    for (int j = 0; j < kN; ++j) EXPECT_NEAR(logp[j], eval_logp[j], 1e-12) << "column " << j;
  }
}

// One-hot observations as state indices through an embedding lookup: the same mathematics
// as the dense product with the one-hot vectors, in float as the host runs it. Both
// policies start from the same parameters and
// take the same Adam steps on gradients of logp and KL over a batch in which states repeat
// (so the embedding's gradient sums several samples into one column); the parameters stay
// equal to float rounding, and so do the Fisher-vector products.
TEST(PolicyOneHotTest, EmbeddingLookupMatchesTheDenseProduct) {
  using PolicyF = Policy<float>;
  constexpr int kStates = 25, kActions = 4, kSamples = 64;
  PolicyF dense(ActionKind::kCategorical, kStates, kActions, {16, 16}, 0.0f);
  PolicyF lookup(ActionKind::kCategorical, kStates, kActions, {16, 16}, 0.0f, /*one_hot_obs=*/true);
  Rng rng(5);
  dense.Initialize(rng);
  for (float& p : dense.params()) p += 0.3f * static_cast<float>(rng.Normal());
  lookup.params() = dense.params();
  PolicyF::Matrix obs = PolicyF::Matrix::Zero(kStates, kSamples), index(1, kSamples), actions(1, kSamples);
  for (int j = 0; j < kSamples; ++j) {
    const auto state = static_cast<Eigen::Index>(rng.Below(kStates / 2));  // half the states, each ~5 times
    obs(state, j) = 1.0f;
    index(0, j) = static_cast<float>(state);
    actions(0, j) = static_cast<float>(rng.Below(kActions));
  }
  const PolicyF::Snapshot old = dense.Distribution(obs);
  std::vector<float> dlogp(kSamples), dkl(kSamples, 0.5f);
  for (float& c : dlogp) c = static_cast<float>(rng.Normal());
  Adam<float> dense_adam(dense.num_params()), lookup_adam(lookup.num_params());
  std::vector<float> dense_grad(dense.num_params()), lookup_grad(lookup.num_params());
  for (int step = 0; step < 5; ++step) {
    std::vector<float> dense_logp(kSamples), lookup_logp(kSamples);
    dense.Evaluate(obs, actions, old.outputs, old.log_std, dense_logp.data(), nullptr, nullptr);
    lookup.Evaluate(index, actions, old.outputs, old.log_std, lookup_logp.data(), nullptr, nullptr);
    for (int j = 0; j < kSamples; ++j) EXPECT_NEAR(dense_logp[j], lookup_logp[j], 1e-5f) << "step " << step;
    dense.Backward(obs, actions, old.outputs, old.log_std, dlogp.data(), dkl.data(), dense_grad.data());
    lookup.Backward(index, actions, old.outputs, old.log_std, dlogp.data(), dkl.data(), lookup_grad.data());
    for (int64_t i = 0; i < dense.num_params(); ++i) {
      ASSERT_TRUE(Close(dense_grad[i], lookup_grad[i], 1e-5, 1e-6)) << "step " << step << " parameter " << i;
    }
    dense_adam.Step(dense.params().data(), dense_grad.data(), 1e-2);
    lookup_adam.Step(lookup.params().data(), lookup_grad.data(), 1e-2);
  }
  for (int64_t i = 0; i < dense.num_params(); ++i) {
    EXPECT_NEAR(dense.params()[i], lookup.params()[i], 1e-5f) << "parameter " << i;
  }
  std::vector<float> v(dense.num_params()), dense_fvp(v.size()), lookup_fvp(v.size());
  for (float& x : v) x = static_cast<float>(rng.Normal());
  lookup.params() = dense.params();
  dense.FisherVectorProduct(obs, v.data(), dense_fvp.data());
  lookup.FisherVectorProduct(index, v.data(), lookup_fvp.data());
  for (size_t i = 0; i < v.size(); ++i) EXPECT_TRUE(Close(dense_fvp[i], lookup_fvp[i], 1e-4, 1e-6)) << i;
  // an index outside the states, or between two, is refused, and so is a one-hot vector
  std::vector<float> logp(kSamples);
  for (float bad : {-1.0f, 25.0f, 2.5f, 1e30f, std::numeric_limits<float>::quiet_NaN()}) {
    PolicyF::Matrix wrong = index;
    wrong(0, 3) = bad;
    EXPECT_THROW(lookup.Evaluate(wrong, actions, old.outputs, old.log_std, logp.data(), nullptr, nullptr),
                 std::invalid_argument)
        << bad;
  }
  EXPECT_THROW(lookup.Evaluate(obs, actions, old.outputs, old.log_std, logp.data(), nullptr, nullptr),
               std::invalid_argument);
}

}  // namespace
}  // namespace srl
