// PCPO (Yang et al. 2020): a TRPO step on the reward, then a KL projection onto the
// linearized cost constraint c + a'd <= 0, followed by CPO's line search.
#include <algorithm>
#include <cmath>
#include <memory>

#include "srl/sdk/algorithm.h"
#include "srl/sdk/plugin.h"
#include "srl/sdk/schema.h"
#include "srl/sdk/trust_region.h"

namespace srl::pcpo {
namespace {

const std::string kSchema = sdk::JoinSchemas({sdk::kTrustRegionSchema, sdk::kCostConstraintSchema});

class Pcpo : public sdk::Algorithm {
 public:
  explicit Pcpo(const nlohmann::json& c)
      : tr_(sdk::TrustRegionSettingsFrom(c)), per_step_cost_(c.at("cost_scale") == "episode_length") {}

  nlohmann::json Update(const srl_batch& batch, const sdk::PolicyService& policy) override {
    const std::vector<int64_t> all = sdk::AllSamples(batch.num_samples);
    const std::span<const double> adv(batch.advantages, batch.num_samples);
    const sdk::CostConstraint constraint = sdk::LinearizedCostConstraint(batch, per_step_cost_);
    const double c = constraint.c;
    const std::vector<double> theta_k = policy.GetParams();
    const auto evaluate = [&] { return sdk::EvaluateSurrogates(policy, batch, all, adv, constraint.cost_advantages); };
    const sdk::Surrogates old = evaluate();

    // reward step d1 = -sqrt(2 delta / q) H^-1 g, g the loss gradient
    const sdk::LinearOperator fisher = sdk::FisherOperator(policy, all, tr_.damping);
    const std::vector<double> g = sdk::SurrogateGradient(policy, all, adv, -1.0);
    const std::vector<double> a = sdk::SurrogateGradient(policy, all, constraint.cost_advantages, 1.0);
    const sdk::FisherSolve v = sdk::SolveFisher(fisher, g, tr_.cg_iterations);
    const sdk::FisherSolve w = sdk::SolveFisher(fisher, a, tr_.cg_iterations);
    const double q = sdk::Dot(v.x, v.hx);
    const double s = sdk::Dot(w.x, w.hx);
    const double reward_scale = q > 0 ? std::sqrt(2 * tr_.target_kl / q) : 0.0;
    // the linearized cost after d1, and the projection that brings it back to 0
    const double predicted = c - reward_scale * sdk::Dot(a, v.x);
    const double projection = s > 0 ? std::max(0.0, predicted) / s : 0.0;
    // x is the step to subtract: theta = theta_k - x = theta_k + d1 - projection H^-1 a
    std::vector<double> x(g.size());
    for (size_t i = 0; i < x.size(); ++i) x[i] = reward_scale * v.x[i] + projection * w.x[i];

    const sdk::LineSearchResult search = sdk::BacktrackingLineSearch(
        policy, theta_k, x, tr_.backtrack_ratio, tr_.backtrack_iterations,
        evaluate,
        [&](const sdk::Surrogates& now) { return sdk::ConstrainedStepAccepted(now, old, c <= 0, c, tr_.target_kl); });
    return {{"q", q},
            {"s", s},
            {"c", c},
            {"predicted_cost", predicted},
            {"projection", projection},
            {"backtrack_step", search.accepted_step},
            {"kl", search.final.mean_kl},
            {"surrogate_loss", search.final.loss}};
  }

 private:
  sdk::TrustRegionSettings tr_;
  bool per_step_cost_;
};

std::unique_ptr<sdk::Algorithm> Make(std::string_view, const nlohmann::json& config) {
  return std::make_unique<Pcpo>(config);
}

const srl_component kComponents[] = {
    {"pcpo", "Projection-based CPO: TRPO step, then KL projection onto the linearized constraint",
     kSchema.c_str()}};

}  // namespace
}  // namespace srl::pcpo

SRL_PLUGIN(SRL_KIND_ALGORITHM, "pcpo", "1.0.0", "Projection-based Constrained Policy Optimization",
           srl::pcpo::kComponents, &srl::sdk::AlgoAdapter<&srl::pcpo::Make>::kApi)
