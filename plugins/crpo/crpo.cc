// CRPO (Xu, Liang and Lan, ICML 2021), a primal method without a multiplier, as OmniSafe
// runs it: while J_C <= b + tolerance, TRPO's step on the reward advantage A; otherwise
// TRPO's step on -Ac, which lowers the cost.
#include <memory>
#include <string>
#include <vector>

#include "srl/sdk/algorithm.h"
#include "srl/sdk/schema.h"
#include "srl/sdk/trust_region.h"

namespace srl::crpo {
namespace {

const char* const kToleranceSchema = R"json({
  "tolerance": {"type": "number", "default": 2, "doc": "eta: reward steps go on while J_C <= b + eta (OmniSafe's distance, 2)"}
})json";

const std::string kSchema = sdk::JoinSchemas({sdk::kNaturalGradientSchema, sdk::kLineSearchSchema, kToleranceSchema});

class Crpo : public sdk::Algorithm {
 public:
  explicit Crpo(const nlohmann::json& c) : tr_(sdk::TrustRegionSettingsFrom(c)), tolerance_(c.at("tolerance")) {}

  nlohmann::json Update(const srl_batch& batch, const sdk::PolicyService& policy) override {
    const double violation = batch.cost_return - batch.cost_limit;
    const bool cost_step = violation > tolerance_;
    std::vector<double> advantages(batch.advantages, batch.advantages + batch.num_samples);
    if (cost_step) {
      for (int64_t i = 0; i < batch.num_samples; ++i) advantages[i] = -batch.cost_advantages[i];
    }
    nlohmann::json stats = sdk::TrustRegionStep(policy, batch, advantages, tr_);
    stats["cost_step"] = cost_step ? 1 : 0;
    stats["violation"] = violation;
    return stats;
  }

 private:
  sdk::TrustRegionSettings tr_;
  double tolerance_;
};

}  // namespace
}  // namespace srl::crpo

SRL_ALGORITHM_PLUGIN(srl::crpo::Crpo, "crpo", "1.0.0", "Constraint-Rectified Policy Optimization",
                     "TRPO's step on A while J_C <= b + tolerance, else on -Ac", srl::crpo::kSchema)
