// The unconstrained baselines of OmniSafe's tables besides PPO, each on the reward
// advantage alone: policy_gradient (the importance-weighted surrogate -mean r A, unclipped,
// in minibatch epochs with the KL early stop), natural_pg (one full natural-gradient step)
// and trpo (the natural gradient with TRPO's line search).
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "srl/sdk/algorithm.h"
#include "srl/sdk/clipped_surrogate.h"
#include "srl/sdk/schema.h"
#include "srl/sdk/trust_region.h"

namespace srl::unconstrained {
namespace {

std::span<const double> RewardAdvantages(const srl_batch& batch) {
  return {batch.advantages, static_cast<size_t>(batch.num_samples)};
}

class PolicyGradient : public sdk::Algorithm {
 public:
  explicit PolicyGradient(const nlohmann::json& c) : epochs_(sdk::EpochSettingsFrom(c)) {}
  nlohmann::json Update(const srl_batch& batch, const sdk::PolicyService& policy) override {
    // the clipped surrogate with an infinite clip range is the plain one
    return sdk::ClippedSurrogateEpochs(policy, batch, RewardAdvantages(batch), std::numeric_limits<double>::infinity(),
                                       epochs_);
  }

 private:
  sdk::EpochSettings epochs_;
};

class NaturalPg : public sdk::Algorithm {
 public:
  explicit NaturalPg(const nlohmann::json& c) : settings_(sdk::NaturalGradientSettingsFrom(c)) {}
  nlohmann::json Update(const srl_batch& batch, const sdk::PolicyService& policy) override {
    return sdk::NaturalGradientStep(policy, batch, RewardAdvantages(batch), settings_);
  }

 private:
  sdk::NaturalGradientSettings settings_;
};

class Trpo : public sdk::Algorithm {
 public:
  explicit Trpo(const nlohmann::json& c) : settings_(sdk::TrustRegionSettingsFrom(c)) {}
  nlohmann::json Update(const srl_batch& batch, const sdk::PolicyService& policy) override {
    return sdk::TrustRegionStep(policy, batch, RewardAdvantages(batch), settings_);
  }

 private:
  sdk::TrustRegionSettings settings_;
};

std::unique_ptr<sdk::Algorithm> Make(std::string_view name, const nlohmann::json& config) {
  if (name == "natural_pg") return std::make_unique<NaturalPg>(config);
  if (name == "trpo") return std::make_unique<Trpo>(config);
  return std::make_unique<PolicyGradient>(config);
}

const std::string kPolicyGradientSchema = sdk::JoinSchemas({sdk::kEpochSchema, sdk::kTargetKlSchema});
const std::string kTrpoSchema = sdk::JoinSchemas({sdk::kNaturalGradientSchema, sdk::kLineSearchSchema});
const srl_component kComponents[] = {
    {"policy_gradient", "importance-weighted policy gradient -mean r A in minibatch epochs; ignores cost",
     kPolicyGradientSchema.c_str()},
    {"natural_pg", "one full natural-gradient step on A; ignores cost", sdk::kNaturalGradientSchema},
    {"trpo", "the natural gradient on A with TRPO's line search; ignores cost", kTrpoSchema.c_str()},
};

}  // namespace
}  // namespace srl::unconstrained

SRL_PLUGIN(SRL_KIND_ALGORITHM, "unconstrained", "1.0.0", "unconstrained baselines: policy gradient, NPG, TRPO",
           srl::unconstrained::kComponents, &srl::sdk::AlgoAdapter<&srl::unconstrained::Make>::kApi)
