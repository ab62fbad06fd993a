// PPO: the clipped surrogate on the reward advantage only (the unconstrained baseline),
// minibatch epochs with early stopping on the batch-mean KL.
#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "srl/sdk/algorithm.h"
#include "srl/sdk/plugin.h"
#include "srl/sdk/vector_math.h"

namespace srl::ppo {
namespace {

constexpr const char* kSchema = R"json({
  "clip": {"type": "number", "default": 0.2, "min": 0, "max": 1,
           "doc": "clip range epsilon of the probability ratio"},
  "epochs": {"type": "integer", "default": 10, "min": 1, "max": 1000,
             "doc": "passes over the batch per iteration"},
  "minibatch_size": {"type": "integer", "default": 64, "min": 1,
                     "doc": "samples per gradient step"},
  "target_kl": {"type": "number", "default": 0.02, "min": 0,
                "doc": "stop the epochs once the batch-mean KL exceeds this"},
  "max_grad_norm": {"type": "number", "default": 40, "min": 0,
                    "doc": "clip the gradient to this Euclidean norm (0: no clipping)"}
})json";

class Ppo : public sdk::Algorithm {
 public:
  explicit Ppo(const nlohmann::json& c)
      : clip_(c.at("clip")), epochs_(c.at("epochs")), minibatch_(c.at("minibatch_size")),
        target_kl_(c.at("target_kl")), max_grad_norm_(c.at("max_grad_norm")) {}

  nlohmann::json Update(const srl_batch& batch, const sdk::PolicyService& policy) override {
    const int64_t n = batch.num_samples;
    std::vector<int64_t> all(n);
    for (int64_t i = 0; i < n; ++i) all[i] = i;
    std::vector<double> logp(minibatch_), dlogp(minibatch_), kl(n);
    int epochs_run = 0;
    double loss_sum = 0.0, clipped = 0.0;
    int64_t steps = 0;
    for (int epoch = 0; epoch < epochs_; ++epoch) {
      const std::vector<int64_t> order = policy.Permutation(n);
      for (int64_t start = 0; start < n; start += minibatch_) {
        const int64_t m = std::min<int64_t>(minibatch_, n - start);
        std::span<const int64_t> idx(order.data() + start, m);
        policy.Evaluate(idx, std::span(logp.data(), m), {}, {});
        // loss = -mean(min(r A, clip(r) A)); the min passes gradient only where r A wins
        double loss = 0.0;
        for (int64_t j = 0; j < m; ++j) {
          const double a = batch.advantages[idx[j]];
          const double r = std::exp(logp[j] - batch.old_logp[idx[j]]);
          const double unclipped = r * a;
          const double clipped_term = std::clamp(r, 1.0 - clip_, 1.0 + clip_) * a;
          const bool active = unclipped <= clipped_term;
          loss -= std::min(unclipped, clipped_term) / m;
          dlogp[j] = active ? -unclipped / m : 0.0;
          clipped += active ? 0.0 : 1.0;
        }
        std::vector<double> grad = policy.Backward(idx, std::span(dlogp.data(), m), {});
        if (max_grad_norm_ > 0) sdk::ClipByNorm(grad, max_grad_norm_);
        policy.OptimizerStep(grad);
        loss_sum += loss;
        ++steps;
      }
      ++epochs_run;
      policy.Evaluate(all, {}, kl, {});
      double mean_kl = 0.0;
      for (double k : kl) mean_kl += k / n;
      if (mean_kl > target_kl_) break;
    }
    return {{"epochs", epochs_run},
            {"surrogate_loss", loss_sum / std::max<int64_t>(steps, 1)},
            {"clip_fraction", clipped / std::max<double>(1.0, static_cast<double>(steps * minibatch_))}};
  }

 private:
  double clip_;
  int epochs_;
  int64_t minibatch_;
  double target_kl_;
  double max_grad_norm_;
};

std::unique_ptr<sdk::Algorithm> Make(std::string_view, const nlohmann::json& config) {
  return std::make_unique<Ppo>(config);
}

const srl_component kComponents[] = {
    {"ppo", "PPO with the clipped surrogate; ignores cost (unconstrained baseline)", kSchema}};

}  // namespace
}  // namespace srl::ppo

SRL_PLUGIN(SRL_KIND_ALGORITHM, "ppo", "1.0.0", "Proximal Policy Optimization (clipped)",
           srl::ppo::kComponents, &srl::sdk::AlgoAdapter<&srl::ppo::Make>::kApi)
