// PPO-Lagrangian: PPO's clipped surrogate on (A - lambda Ac) / (1 + lambda), with the
// multiplier lambda updated once per iteration, before the policy step, from J_C - b.
#include <memory>
#include <vector>

#include "srl/sdk/algorithm.h"
#include "srl/sdk/clipped_surrogate.h"
#include "srl/sdk/lagrange_multiplier.h"
#include "srl/sdk/schema.h"

namespace srl::ppo_lagrangian {
namespace {

const std::string kSchema =
    sdk::JoinSchemas({sdk::kClipSchema, sdk::kEpochSchema, sdk::kTargetKlSchema, sdk::kLagrangianSchema});

class PpoLagrangian : public sdk::Algorithm {
 public:
  explicit PpoLagrangian(const nlohmann::json& c)
      : clip_(c.at("clip")),
        epochs_(sdk::EpochSettingsFrom(c)),
        lambda_(sdk::LagrangeMultiplier::FromLagrangianConfig(c)) {}

  nlohmann::json Update(const srl_batch& batch, const sdk::PolicyService& policy) override {
    const double violation = batch.cost_return - batch.cost_limit;
    lambda_.Update(violation);
    const std::vector<double> combined =
        lambda_.CombinedAdvantages(batch.advantages, batch.cost_advantages, batch.num_samples);
    nlohmann::json stats = sdk::ClippedSurrogateEpochs(policy, batch, combined, clip_, epochs_);
    stats["lambda"] = lambda_.value();
    stats["violation"] = violation;
    return stats;
  }

  nlohmann::json SaveState() const override { return {{"lambda", lambda_.Save()}}; }
  void LoadState(const nlohmann::json& s) override { lambda_.Load(s.at("lambda")); }

 private:
  double clip_;
  sdk::EpochSettings epochs_;
  sdk::LagrangeMultiplier lambda_;
};

}  // namespace
}  // namespace srl::ppo_lagrangian

SRL_ALGORITHM_PLUGIN(srl::ppo_lagrangian::PpoLagrangian, "ppo_lagrangian", "1.0.0", "PPO-Lagrangian",
                     "PPO on (A - lambda Ac) / (1 + lambda) with a learned multiplier", srl::ppo_lagrangian::kSchema)
