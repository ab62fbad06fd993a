// VPG: vanilla policy gradient with an optional fixed cost penalty. One gradient step
// per iteration on L(theta) = -mean_i (A_i - kappa * Ac_i) / (1 + kappa) * log pi_theta(a_i|s_i).
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "srl/sdk/algorithm.h"
#include "srl/sdk/plugin.h"
#include "srl/sdk/vector_math.h"

namespace srl::vpg {
namespace {

constexpr const char* kSchema = R"json({
  "cost_penalty": {"type": "number", "default": 0, "min": 0,
                   "doc": "fixed weight kappa of the cost advantage (0: plain policy gradient)"},
  "max_grad_norm": {"type": "number", "default": 0, "min": 0,
                    "doc": "clip the gradient to this Euclidean norm (0: no clipping)"}
})json";

class Vpg : public sdk::Algorithm {
 public:
  explicit Vpg(const nlohmann::json& c) : cost_penalty_(c.at("cost_penalty")), max_grad_norm_(c.at("max_grad_norm")) {}

  nlohmann::json Update(const srl_batch& batch, const sdk::PolicyService& policy) override {
    const int64_t n = batch.num_samples;
    std::vector<int64_t> all(n);
    for (int64_t i = 0; i < n; ++i) all[i] = i;
    // dL/dlogp_i, the per-sample coefficients Backward takes
    std::vector<double> dlogp(n);
    const double scale = 1.0 / (1.0 + cost_penalty_);
    for (int64_t i = 0; i < n; ++i) {
      const double a = (batch.advantages[i] - cost_penalty_ * batch.cost_advantages[i]) * scale;
      dlogp[i] = -a / static_cast<double>(n);
    }
    std::vector<double> grad = policy.Backward(all, dlogp, {});
    const double grad_norm =
        max_grad_norm_ > 0 ? sdk::ClipByNorm(grad, max_grad_norm_) : std::sqrt(sdk::Dot(grad, grad));
    policy.OptimizerStep(grad);
    ++updates_;

    // how far the step moved the policy, as the batch-mean KL to pi_k
    std::vector<double> kl(n);
    policy.Evaluate(all, {}, kl, {});
    double mean_kl = 0.0;
    for (double k : kl) mean_kl += k / static_cast<double>(n);
    return {{"grad_norm", grad_norm}, {"kl", mean_kl}, {"updates", updates_}};
  }

  nlohmann::json SaveState() const override { return {{"updates", updates_}}; }
  void LoadState(const nlohmann::json& state) override { updates_ = state.at("updates"); }

 private:
  double cost_penalty_;
  double max_grad_norm_;
  int64_t updates_ = 0;
};

}  // namespace
}  // namespace srl::vpg

SRL_ALGORITHM_PLUGIN(srl::vpg::Vpg, "vpg", "0.1.0", "Vanilla policy gradient (tutorial example)",
                     "vanilla policy gradient, one step per batch; optional fixed cost penalty", srl::vpg::kSchema)
