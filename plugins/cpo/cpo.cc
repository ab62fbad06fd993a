// CPO: constrained policy optimization (Achiam et al. 2017). Reward and cost surrogate
// gradients at theta_k, conjugate gradient on the host's Fisher-vector products, the
// closed-form dual of the quadratic subproblem (cpo_dual.h), and a backtracking line
// search with CPO's three acceptance tests; no accepted step leaves theta_k.
#include <algorithm>
#include <cmath>
#include <memory>

#include "cpo_dual.h"
#include "srl/sdk/algorithm.h"
#include "srl/sdk/schema.h"
#include "srl/sdk/trust_region.h"

namespace srl::cpo {
namespace {

const std::string kSchema =
    sdk::JoinSchemas({sdk::kNaturalGradientSchema, sdk::kLineSearchSchema, sdk::kCostConstraintSchema});

class Cpo : public sdk::Algorithm {
 public:
  explicit Cpo(const nlohmann::json& c)
      : tr_(sdk::TrustRegionSettingsFrom(c)), per_step_cost_(c.at("cost_scale") == "episode_length") {}

  nlohmann::json Update(const srl_batch& batch, const sdk::PolicyService& policy) override {
    const sdk::ConstrainedStepFrame frame(batch, policy, tr_, per_step_cost_);
    const auto& all = frame.samples();
    const double c = frame.constraint().c;

    // g: gradient of -mean(r A); b: gradient of mean(r Ac); both at theta_k
    const std::vector<double> g = sdk::SurrogateGradient(policy, all, frame.advantages(), -1.0);
    const std::vector<double> b = sdk::SurrogateGradient(policy, all, frame.constraint().cost_advantages, 1.0);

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
    return frame.Search(x, dual.optim_case > 1,
                        {{"q", q},
                         {"r", r},
                         {"s", s},
                         {"A", dual.A},
                         {"B", dual.B},
                         {"lambda", dual.lambda},
                         {"nu", dual.nu},
                         {"case", dual.optim_case},
                         {"c", c}});
  }

 private:
  sdk::TrustRegionSettings tr_;
  bool per_step_cost_;
};

}  // namespace
}  // namespace srl::cpo

SRL_ALGORITHM_PLUGIN(srl::cpo::Cpo, "cpo", "1.0.0", "Constrained Policy Optimization",
                     "Constrained Policy Optimization: trust region, conjugate gradient, closed-form dual, line search",
                     srl::cpo::kSchema)
