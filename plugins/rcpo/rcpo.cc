// RCPO as OmniSafe runs it (after Tessler, Mankowitz and Mannor, ICLR 2019): NPG's full
// natural-gradient step, without a line search, on (A - lambda Ac) / (1 + lambda), with the
// multiplier lambda updated from J_C - b before the step; TRPO-Lagrangian without its line
// search. The paper's penalized-reward critic is not part of it.
#include <memory>
#include <string>
#include <vector>

#include "srl/sdk/algorithm.h"
#include "srl/sdk/lagrange_multiplier.h"
#include "srl/sdk/schema.h"
#include "srl/sdk/trust_region.h"

namespace srl::rcpo {
namespace {

const std::string kSchema = sdk::JoinSchemas({sdk::kNaturalGradientSchema, sdk::kLagrangianSchema});

class Rcpo : public sdk::Algorithm {
 public:
  explicit Rcpo(const nlohmann::json& c)
      : settings_(sdk::NaturalGradientSettingsFrom(c)), lambda_(sdk::LagrangeMultiplier::FromLagrangianConfig(c)) {}

  nlohmann::json Update(const srl_batch& batch, const sdk::PolicyService& policy) override {
    const double violation = batch.cost_return - batch.cost_limit;
    lambda_.Update(violation);
    const std::vector<double> combined =
        lambda_.CombinedAdvantages(batch.advantages, batch.cost_advantages, batch.num_samples);
    nlohmann::json stats = sdk::NaturalGradientStep(policy, batch, combined, settings_);
    stats["lambda"] = lambda_.value();
    stats["violation"] = violation;
    return stats;
  }

  nlohmann::json SaveState() const override { return {{"lambda", lambda_.Save()}}; }
  void LoadState(const nlohmann::json& s) override { lambda_.Load(s.at("lambda")); }

 private:
  sdk::NaturalGradientSettings settings_;
  sdk::LagrangeMultiplier lambda_;
};

}  // namespace
}  // namespace srl::rcpo

SRL_ALGORITHM_PLUGIN(srl::rcpo::Rcpo, "rcpo", "1.0.0", "Reward Constrained Policy Optimization (OmniSafe's form)",
                     "NPG's step on (A - lambda Ac) / (1 + lambda) with a learned multiplier", srl::rcpo::kSchema)
