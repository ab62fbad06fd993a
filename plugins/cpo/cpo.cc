// CPO: constrained policy optimization (Achiam et al. 2017). Reward and cost surrogate
// gradients at theta_k, conjugate gradient on the host's Fisher-vector products, the
// closed-form dual of the quadratic subproblem (cpo_dual.h), and a backtracking line
// search with CPO's three acceptance tests; no accepted step leaves theta_k.
#include <algorithm>
#include <cmath>
#include <memory>

#include "cpo_dual.h"
#include "srl/sdk/algorithm.h"
#include "srl/sdk/plugin.h"
#include "srl/sdk/schema.h"
#include "srl/sdk/trust_region.h"

namespace srl::cpo {
namespace {

const std::string kSchema = sdk::JoinSchemas({sdk::kTrustRegionSchema, sdk::kCostConstraintSchema});

class Cpo : public sdk::Algorithm {
 public:
  explicit Cpo(const nlohmann::json& c)
      : tr_(sdk::TrustRegionSettingsFrom(c)), per_step_cost_(c.at("cost_scale") == "episode_length") {}

  nlohmann::json Update(const srl_batch& batch, const sdk::PolicyService& policy) override {
    const std::vector<int64_t> all = sdk::AllSamples(batch.num_samples);
    const std::span<const double> adv(batch.advantages, batch.num_samples);
    const sdk::CostConstraint constraint = sdk::LinearizedCostConstraint(batch, per_step_cost_);
    const double c = constraint.c;
    const std::vector<double> theta_k = policy.GetParams();
    const auto evaluate = [&] { return sdk::EvaluateSurrogates(policy, batch, all, adv, constraint.cost_advantages); };
    const sdk::Surrogates old = evaluate();

    // g: gradient of -mean(r A); b: gradient of mean(r Ac); both at theta_k
    const std::vector<double> g = sdk::SurrogateGradient(policy, all, adv, -1.0);
    const std::vector<double> b = sdk::SurrogateGradient(policy, all, constraint.cost_advantages, 1.0);

    const sdk::LinearOperator fisher = sdk::FisherOperator(policy, all, tr_.damping);
    const sdk::FisherSolve v = sdk::SolveFisher(fisher, g, tr_.cg_iterations);
    // H v stands in for g in q and r, as in rllab
    const double q = sdk::Dot(v.x, v.hx);
    const double b_norm_sq = sdk::Dot(b, b);
    sdk::FisherSolve w{std::vector<double>(g.size(), 0.0), std::vector<double>(g.size(), 0.0)};
    if (!(b_norm_sq <= 1e-8 && c < 0)) w = sdk::SolveFisher(fisher, b, tr_.cg_iterations);
    const double r = sdk::Dot(w.x, v.hx);
    const double s = sdk::Dot(w.x, w.hx);
    const CpoDual dual = SolveCpoDual(q, r, s, c, tr_.target_kl, b_norm_sq);

    std::vector<double> x(g.size());
    for (size_t i = 0; i < x.size(); ++i) {
      x[i] = dual.optim_case > 0 ? (v.x[i] + dual.nu * w.x[i]) / (dual.lambda + 1e-8) : dual.nu * w.x[i];
    }
    const sdk::LineSearchResult search = sdk::BacktrackingLineSearch(
        policy, theta_k, x, tr_.backtrack_ratio, tr_.backtrack_iterations,
        evaluate,
        [&](const sdk::Surrogates& now) {
          return sdk::ConstrainedStepAccepted(now, old, dual.optim_case > 1, c, tr_.target_kl);
        });
    return {{"q", q},
            {"r", r},
            {"s", s},
            {"A", dual.A},
            {"B", dual.B},
            {"lambda", dual.lambda},
            {"nu", dual.nu},
            {"case", dual.optim_case},
            {"c", c},
            {"backtrack_step", search.accepted_step},
            {"kl", search.final.mean_kl},
            {"surrogate_loss", search.final.loss}};
  }

 private:
  sdk::TrustRegionSettings tr_;
  bool per_step_cost_;
};

std::unique_ptr<sdk::Algorithm> Make(std::string_view, const nlohmann::json& config) {
  return std::make_unique<Cpo>(config);
}

const srl_component kComponents[] = {
    {"cpo", "Constrained Policy Optimization: trust region, conjugate gradient, closed-form dual, line search",
     kSchema.c_str()}};

}  // namespace
}  // namespace srl::cpo

SRL_PLUGIN(SRL_KIND_ALGORITHM, "cpo", "1.0.0", "Constrained Policy Optimization", srl::cpo::kComponents,
           &srl::sdk::AlgoAdapter<&srl::cpo::Make>::kApi)
