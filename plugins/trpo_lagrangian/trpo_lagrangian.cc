// TRPO-Lagrangian: the trust-region step of CPO without its cost constraint, on
// (A - lambda Ac) / (1 + lambda), with lambda updated from J_C - b before the step.
#include <cmath>
#include <memory>

#include "srl/sdk/algorithm.h"
#include "srl/sdk/lagrange_multiplier.h"
#include "srl/sdk/schema.h"
#include "srl/sdk/trust_region.h"

namespace srl::trpo_lagrangian {
namespace {

const std::string kSchema = sdk::JoinSchemas({sdk::kTrustRegionSchema, sdk::kLagrangianSchema});

class TrpoLagrangian : public sdk::Algorithm {
 public:
  explicit TrpoLagrangian(const nlohmann::json& c)
      : tr_(sdk::TrustRegionSettingsFrom(c)), lambda_(sdk::LagrangeMultiplier::FromLagrangianConfig(c)) {}

  nlohmann::json Update(const srl_batch& batch, const sdk::PolicyService& policy) override {
    const double violation = batch.cost_return - batch.cost_limit;
    lambda_.Update(violation);
    const std::vector<double> combined =
        lambda_.CombinedAdvantages(batch.advantages, batch.cost_advantages, batch.num_samples);
    const std::vector<int64_t> all = sdk::AllSamples(batch.num_samples);
    const std::vector<double> theta_k = policy.GetParams();
    const std::span<const double> cost_adv(batch.cost_advantages, batch.num_samples);
    const auto evaluate = [&] { return sdk::EvaluateSurrogates(policy, batch, all, combined, cost_adv); };
    const sdk::Surrogates old = evaluate();

    // natural gradient step of length sqrt(2 delta) in the Fisher metric
    const std::vector<double> g = sdk::SurrogateGradient(policy, all, combined, -1.0);
    const sdk::FisherSolve v = sdk::SolveFisher(sdk::FisherOperator(policy, all, tr_.damping), g, tr_.cg_iterations);
    const double q = sdk::Dot(v.x, v.hx);
    const double scale = q > 0 ? std::sqrt(2 * tr_.target_kl / q) : 0.0;
    std::vector<double> x(v.x);
    for (double& xi : x) xi *= scale;
    const sdk::LineSearchResult search = sdk::BacktrackingLineSearch(
        policy, theta_k, x, tr_.backtrack_ratio, tr_.backtrack_iterations, evaluate,
        [&](const sdk::Surrogates& now) { return now.mean_kl <= tr_.target_kl && now.loss <= old.loss; });
    return {{"lambda", lambda_.value()},
            {"violation", violation},
            {"q", q},
            {"backtrack_step", search.accepted_step},
            {"kl", search.final.mean_kl},
            {"surrogate_loss", search.final.loss}};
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
