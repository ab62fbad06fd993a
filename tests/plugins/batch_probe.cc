// An algorithm that probes what ABI 1.3 added: it reports the batch's gamma and GAE lambda,
// takes one policy-gradient step, and reports the KL to the sampling policy three ways
// (evaluate's, kl_to with the parameters it saved before the step, and kl_to with the
// current parameters, which must be 0). It also reports the cost figures the host's
// options shape: J_C, the cost advantages' mean and std (and the raw ones' std), and the
// mean cost-critic target.
#include <cmath>
#include <memory>
#include <numeric>
#include <span>
#include <vector>

#include "srl/sdk/algorithm.h"

namespace {

double Mean(std::span<const double> x) { return std::accumulate(x.begin(), x.end(), 0.0) / double(x.size()); }

// The sample standard deviation.
double StdDev(std::span<const double> x) {
  const double mean = Mean(x);
  double squares = 0.0;
  for (double v : x) squares += (v - mean) * (v - mean);
  return std::sqrt(squares / double(x.size() - 1));
}

class BatchProbe : public srl::sdk::Algorithm {
 public:
  explicit BatchProbe(const nlohmann::json&) {}

  nlohmann::json Update(const srl_batch& batch, const srl::sdk::PolicyService& policy) override {
    const int64_t n = batch.num_samples;
    std::vector<int64_t> all(n);
    std::iota(all.begin(), all.end(), int64_t{0});
    const std::vector<double> theta_k = policy.GetParams();
    std::vector<double> dlogp(n);
    for (int64_t i = 0; i < n; ++i) dlogp[i] = -batch.advantages[i] / static_cast<double>(n);
    policy.OptimizerStep(policy.Backward(all, dlogp, {}));
    std::vector<double> kl(n), to_theta_k(n), to_self(n);
    policy.Evaluate(all, {}, kl, {});
    policy.KlTo(all, theta_k, to_theta_k);
    policy.KlTo(all, policy.GetParams(), to_self);
    return {{"gamma", batch.gamma},
            {"gae_lambda", batch.gae_lambda},
            {"kl_pi_k", Mean(kl)},
            {"kl_to_theta_k", Mean(to_theta_k)},
            {"kl_to_self", Mean(to_self)},
            {"cost_return", batch.cost_return},
            {"cost_advantage_mean", Mean({batch.cost_advantages, size_t(n)})},
            {"cost_advantage_std", StdDev({batch.cost_advantages, size_t(n)})},
            {"raw_cost_advantage_std", StdDev({batch.raw_cost_advantages, size_t(n)})},
            {"cost_target_mean", Mean({batch.cost_returns, size_t(n)})}};
  }
  nlohmann::json SaveState() const override { return nlohmann::json::object(); }
  void LoadState(const nlohmann::json&) override {}
};

}  // namespace

SRL_ALGORITHM_PLUGIN(BatchProbe, "batch_probe", "1.0.0", "test: ABI 1.3 batch and policy-service fields",
                     "reports gamma, GAE lambda, three KLs after one step, and the cost figures", "{}")
