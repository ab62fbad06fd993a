// An algorithm that probes what ABI 1.3 added: it reports the batch's gamma and GAE lambda,
// takes one policy-gradient step, and reports the KL to the sampling policy three ways
// (evaluate's, kl_to with the parameters it saved before the step, and kl_to with the
// current parameters, which must be 0).
#include <memory>
#include <numeric>
#include <vector>

#include "srl/sdk/algorithm.h"

namespace {

double Mean(const std::vector<double>& x) { return std::accumulate(x.begin(), x.end(), 0.0) / double(x.size()); }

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
            {"kl_to_self", Mean(to_self)}};
  }
  nlohmann::json SaveState() const override { return nlohmann::json::object(); }
  void LoadState(const nlohmann::json&) override {}
};

}  // namespace

SRL_ALGORITHM_PLUGIN(BatchProbe, "batch_probe", "1.0.0", "test: ABI 1.3 batch and policy-service fields",
                     "reports gamma, GAE lambda and three KLs after one step", "{}")
