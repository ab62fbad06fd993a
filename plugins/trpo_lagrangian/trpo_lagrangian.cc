// TRPO-Lagrangian: the trust-region step of CPO without its cost constraint, on
// (A - lambda Ac) / (1 + lambda), with lambda updated from J_C - b before the step.
#include <memory>
#include <vector>

#include "srl/sdk/algorithm.h"
#include "srl/sdk/lagrange_multiplier.h"
#include "srl/sdk/schema.h"
#include "srl/sdk/trust_region.h"

namespace srl::trpo_lagrangian {
namespace {

const std::string kSchema =
    sdk::JoinSchemas({sdk::kNaturalGradientSchema, sdk::kLineSearchSchema, sdk::kLagrangianSchema});

class TrpoLagrangian : public sdk::Algorithm {
 public:
  explicit TrpoLagrangian(const nlohmann::json& c)
      : tr_(sdk::TrustRegionSettingsFrom(c)), lambda_(sdk::LagrangeMultiplier::FromLagrangianConfig(c)) {}

  nlohmann::json Update(const srl_batch& batch, const sdk::PolicyService& policy) override {
    const double violation = batch.cost_return - batch.cost_limit;
    lambda_.Update(violation);
    const std::vector<double> combined =
        lambda_.CombinedAdvantages(batch.advantages, batch.cost_advantages, batch.num_samples);
    nlohmann::json stats = sdk::TrustRegionStep(policy, batch, combined, tr_);
    stats["lambda"] = lambda_.value();
    stats["violation"] = violation;
    return stats;
  }

  nlohmann::json SaveState() const override { return {{"lambda", lambda_.Save()}}; }
  void LoadState(const nlohmann::json& s) override { lambda_.Load(s.at("lambda")); }

 private:
  sdk::TrustRegionSettings tr_;
  sdk::LagrangeMultiplier lambda_;
};

}  // namespace
}  // namespace srl::trpo_lagrangian

SRL_ALGORITHM_PLUGIN(srl::trpo_lagrangian::TrpoLagrangian, "trpo_lagrangian", "1.0.0", "TRPO-Lagrangian",
                     "TRPO on (A - lambda Ac) / (1 + lambda) with a learned multiplier", srl::trpo_lagrangian::kSchema)
