// PID Lagrangian methods (Stooke, Achiam and Abbeel 2020): the PID multiplier, updated
// from J_C - b before the policy step, weighs the cost advantage in the advantage the step
// follows; ppo_pid takes PPO's clipped step on it (OmniSafe's CPPO-PID), trpo_pid TRPO's.
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "srl/sdk/algorithm.h"
#include "srl/sdk/clipped_surrogate.h"
#include "srl/sdk/pid_lagrange_multiplier.h"
#include "srl/sdk/schema.h"
#include "srl/sdk/trust_region.h"

namespace srl::pid_lagrangian {
namespace {

// PPO's clipped minibatch epochs on the mixed advantage.
class ClippedStep {
 public:
  static std::string Schema() {
    return sdk::JoinSchemas({sdk::kClipSchema, sdk::kEpochSchema, sdk::kTargetKlSchema, sdk::kPidLagrangianSchema});
  }
  explicit ClippedStep(const nlohmann::json& c) : clip_(c.at("clip")), epochs_(sdk::EpochSettingsFrom(c)) {}
  nlohmann::json operator()(const srl_batch& batch, const sdk::PolicyService& policy,
                            const std::vector<double>& advantages) const {
    return sdk::ClippedSurrogateEpochs(policy, batch, advantages, clip_, epochs_);
  }

 private:
  double clip_;
  sdk::EpochSettings epochs_;
};

// TRPO's natural-gradient step with line search on the mixed advantage.
class TrustRegionStep {
 public:
  static std::string Schema() {
    return sdk::JoinSchemas({sdk::kNaturalGradientSchema, sdk::kLineSearchSchema, sdk::kPidLagrangianSchema});
  }
  explicit TrustRegionStep(const nlohmann::json& c) : tr_(sdk::TrustRegionSettingsFrom(c)) {}
  nlohmann::json operator()(const srl_batch& batch, const sdk::PolicyService& policy,
                            const std::vector<double>& advantages) const {
    return sdk::TrustRegionStep(policy, batch, advantages, tr_);
  }

 private:
  sdk::TrustRegionSettings tr_;
};

template <typename Step>
class PidLagrangian : public sdk::Algorithm {
 public:
  explicit PidLagrangian(const nlohmann::json& c) : step_(c), pid_(sdk::PidLagrangeMultiplier::FromConfig(c)) {}

  nlohmann::json Update(const srl_batch& batch, const sdk::PolicyService& policy) override {
    pid_.Update(batch.cost_return, batch.cost_limit);
    nlohmann::json stats = step_(batch, policy, pid_.Mix(batch.advantages, batch.cost_advantages, batch.num_samples));
    stats.update(pid_.Stats());
    stats["violation"] = batch.cost_return - batch.cost_limit;
    return stats;
  }

  nlohmann::json SaveState() const override { return {{"pid", pid_.Save()}}; }
  void LoadState(const nlohmann::json& s) override { pid_.Load(s.at("pid")); }

 private:
  Step step_;
  sdk::PidLagrangeMultiplier pid_;
};

std::unique_ptr<sdk::Algorithm> Make(std::string_view name, const nlohmann::json& config) {
  if (name == "trpo_pid") return std::make_unique<PidLagrangian<TrustRegionStep>>(config);
  return std::make_unique<PidLagrangian<ClippedStep>>(config);
}

const std::string kPpoPidSchema = ClippedStep::Schema(), kTrpoPidSchema = TrustRegionStep::Schema();
const srl_component kComponents[] = {
    {"ppo_pid", "PPO's clipped step on A mixed with Ac by a PID-controlled lambda (OmniSafe's CPPO-PID)",
     kPpoPidSchema.c_str()},
    {"trpo_pid", "TRPO's step on A mixed with Ac by a PID-controlled lambda", kTrpoPidSchema.c_str()},
};

}  // namespace
}  // namespace srl::pid_lagrangian

SRL_PLUGIN(SRL_KIND_ALGORITHM, "pid_lagrangian", "1.0.0", "PID Lagrangian methods (Stooke, Achiam and Abbeel 2020)",
           srl::pid_lagrangian::kComponents, &srl::sdk::AlgoAdapter<&srl::pid_lagrangian::Make>::kApi)
