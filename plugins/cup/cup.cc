// CUP (Yang et al., NeurIPS 2022) as OmniSafe runs it, two policy phases per iteration:
//   1. improvement: PPO's clipped epochs on the reward advantage alone, ending at pi_mid;
//   2. projection: epochs of L = mean_j [nu c r_j Ac_j + KL(pi_theta || pi_mid)] (r_j against
//      the sampling policy, no clipping; c = (1 - gamma lambda) / (1 - gamma)), stopping once
//      the KL to pi_mid exceeds target_kl,
// with nu updated from J_C - b before both, a projected multiplier capped at 2.
#include <cmath>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "srl/sdk/algorithm.h"
#include "srl/sdk/clipped_surrogate.h"
#include "srl/sdk/lagrange_multiplier.h"
#include "srl/sdk/schema.h"

namespace srl::cup {
namespace {

const char* const kCupMultiplierCap = R"json({
  "multiplier_max": {"type": "number", "default": 2, "min": 0, "doc": "upper bound of nu (OmniSafe 2)"}
})json";

const std::string kSchema = sdk::JoinSchemas(
    {sdk::kClipSchema, sdk::kEpochSchema, sdk::kTargetKlSchema, sdk::kLagrangianSchema, kCupMultiplierCap});

// The projection's minibatch loss; its kl input is the KL to pi_mid.
sdk::MinibatchLoss ProjectionLoss(std::span<const double> cost_advantages, const double* old_logp, double weight) {
  return [=](std::span<const int64_t> idx, std::span<const double> logp, std::span<const double> kl,
             std::span<double> dlogp, std::span<double> dkl) {
    const double m = static_cast<double>(idx.size());
    double loss = 0.0;
    for (size_t j = 0; j < idx.size(); ++j) {
      const double cost = weight * std::exp(logp[j] - old_logp[idx[j]]) * cost_advantages[idx[j]];
      loss += (cost + kl[j]) / m;
      dlogp[j] = cost / m;  // d r/d logp = r
      dkl[j] = 1.0 / m;
    }
    return loss;
  };
}

class Cup : public sdk::Algorithm {
 public:
  explicit Cup(const nlohmann::json& c)
      : clip_(c.at("clip")),
        epochs_(sdk::EpochSettingsFrom(c)),
        nu_(sdk::LagrangeMultiplier::FromLagrangianConfig(c)) {}

  nlohmann::json Update(const srl_batch& batch, const sdk::PolicyService& policy) override {
    const double violation = batch.cost_return - batch.cost_limit;
    nu_.Update(violation);
    const std::span<const double> advantages(batch.advantages, batch.num_samples);
    const sdk::EpochResult improvement = sdk::RunMinibatchEpochs(
        policy, batch.num_samples, epochs_, sdk::ClippedSurrogate(advantages, batch.old_logp, clip_));
    const std::vector<double> pi_mid = policy.GetParams();
    const double c = (1.0 - batch.gamma * batch.gae_lambda) / (1.0 - batch.gamma);
    const sdk::EpochResult projection = sdk::RunMinibatchEpochs(
        policy, batch.num_samples, epochs_,
        ProjectionLoss({batch.cost_advantages, size_t(batch.num_samples)}, batch.old_logp, nu_.value() * c), pi_mid);
    return {{"nu", nu_.value()},
            {"violation", violation},
            // the critics follow the improvement's passes, as OmniSafe trains them in stage 1
            {"epochs", improvement.epochs_run},
            {"projection_epochs", projection.epochs_run},
            {"kl_to_mid", projection.mean_kl},
            {"surrogate_loss", improvement.mean_loss},
            {"projection_loss", projection.mean_loss}};
  }

  nlohmann::json SaveState() const override { return {{"nu", nu_.Save()}}; }
  void LoadState(const nlohmann::json& s) override { nu_.Load(s.at("nu")); }

 private:
  double clip_;
  sdk::EpochSettings epochs_;
  sdk::LagrangeMultiplier nu_;
};

}  // namespace
}  // namespace srl::cup

SRL_ALGORITHM_PLUGIN(srl::cup::Cup, "cup", "1.0.0", "Constrained Update Projection",
                     "PPO's step on A, then a projection toward lower cost near the intermediate policy",
                     srl::cup::kSchema)
