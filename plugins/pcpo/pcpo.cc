// PCPO (Yang et al. 2020): a TRPO step on the reward, then a KL projection onto the
// linearized cost constraint c + a'd <= 0, followed by CPO's line search.
#include <algorithm>
#include <cmath>
#include <memory>

#include "srl/sdk/algorithm.h"
#include "srl/sdk/schema.h"
#include "srl/sdk/trust_region.h"

namespace srl::pcpo {
namespace {

const std::string kSchema =
    sdk::JoinSchemas({sdk::kNaturalGradientSchema, sdk::kLineSearchSchema, sdk::kCostConstraintSchema});

class Pcpo : public sdk::Algorithm {
 public:
  explicit Pcpo(const nlohmann::json& c)
      : tr_(sdk::TrustRegionSettingsFrom(c)), per_step_cost_(c.at("cost_scale") == "episode_length") {}

  nlohmann::json Update(const srl_batch& batch, const sdk::PolicyService& policy) override {
    const sdk::ConstrainedStepFrame frame(batch, policy, tr_, per_step_cost_);
    const auto& all = frame.samples();
    const double c = frame.constraint().c;

    // reward step d1 = -sqrt(2 delta / q) H^-1 g, g the loss gradient
    const sdk::LinearOperator fisher = sdk::FisherOperator(policy, all, tr_.damping);
    const std::vector<double> g = sdk::SurrogateGradient(policy, all, frame.advantages(), -1.0);
    const std::vector<double> a = sdk::SurrogateGradient(policy, all, frame.constraint().cost_advantages, 1.0);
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
    return frame.Search(x, c <= 0,
                        {{"q", q}, {"s", s}, {"c", c}, {"predicted_cost", predicted}, {"projection", projection}});
  }

 private:
  sdk::TrustRegionSettings tr_;
  bool per_step_cost_;
};

}  // namespace
}  // namespace srl::pcpo

SRL_ALGORITHM_PLUGIN(srl::pcpo::Pcpo, "pcpo", "1.0.0", "Projection-based Constrained Policy Optimization",
                     "Projection-based CPO: TRPO step, then KL projection onto the linearized constraint",
                     srl::pcpo::kSchema)
