// Second-order update machinery shared by CPO, PCPO and the TRPO family: conjugate
// gradient on Fisher-vector products, surrogate evaluation at a candidate theta, the
// backtracking line search that reverts when no step is accepted, and the whole steps of
// NPG and TRPO.
#ifndef SRL_SDK_TRUST_REGION_H_
#define SRL_SDK_TRUST_REGION_H_

#include <algorithm>
#include <cmath>
#include <functional>
#include <nlohmann/json.hpp>
#include <span>
#include <vector>

#include "srl/abi/srl_algo.h"
#include "srl/sdk/policy_service.h"
#include "srl/sdk/vector_math.h"

namespace srl::sdk {

// Schema of the natural-gradient step's settings (see NaturalGradientSettingsFrom): NPG's
// whole schema, and with kLineSearchSchema every trust-region algorithm's.
inline constexpr const char* kNaturalGradientSchema = R"json({
  "target_kl": {"type": "number", "default": 0.01, "min": 1e-8, "doc": "trust region delta on the mean KL"},
  "cg_iterations": {"type": "integer", "default": 10, "min": 1, "max": 1000, "doc": "conjugate gradient steps (OmniSafe 15)"},
  "damping": {"type": "number", "default": 0.1, "min": 0, "doc": "added to the Fisher matrix's diagonal"}
})json";

// Schema of the backtracking line search (see TrustRegionSettingsFrom).
inline constexpr const char* kLineSearchSchema = R"json({
  "backtrack_ratio": {"type": "number", "default": 0.8, "min": 0.01, "max": 0.99, "doc": "line search shrink factor"},
  "backtrack_iterations": {"type": "integer", "default": 15, "min": 1, "max": 100, "doc": "line search tries"}
})json";

// Schema of how CPO and PCPO put J_C - b and the cost surrogate in the same units.
inline constexpr const char* kCostConstraintSchema = R"json({
  "cost_scale": {"type": "string", "default": "episode_length", "choices": ["episode_length", "none"],
                 "doc": "c = (J_C - b) per step of a mean-length episode (discounted horizon), like the surrogate; or J_C - b"}
})json";

// sum_{t<L} gamma^t, the discounted horizon of an episode of `length` L (L itself when
// gamma = 1); with no episode length known (none ended in the batch), 1 / (1 - gamma)
// (gamma < 1) or 1.
inline double DiscountedHorizon(double gamma, double length) {
  const bool known = std::isfinite(length) && length > 0;
  if (gamma >= 1.0) return known ? length : 1.0;
  return known ? (1.0 - std::pow(gamma, length)) / (1.0 - gamma) : 1.0 / (1.0 - gamma);
}

// The linearized constraint c + b'd <= 0 of CPO and PCPO: the surrogate is the mean of
// r_i times the centered, unstandardized cost advantage (a per-step change of cost), so c
// is the violation per step unless `per_step` is false: J_C - b over the discounted
// horizon of a mean-length episode (DiscountedHorizon with gamma_c).
struct CostConstraint {
  double c;
  std::vector<double> cost_advantages;
};

inline CostConstraint LinearizedCostConstraint(const srl_batch& batch, bool per_step) {
  const int64_t n = batch.num_samples;
  CostConstraint k{batch.cost_return - batch.cost_limit,
                   std::vector<double>(batch.raw_cost_advantages, batch.raw_cost_advantages + n)};
  double mean = 0.0;
  for (double a : k.cost_advantages) mean += a / static_cast<double>(n);
  for (double& a : k.cost_advantages) a -= mean;
  if (per_step) k.c /= DiscountedHorizon(batch.cost_gamma, batch.mean_episode_length);
  return k;
}

struct NaturalGradientSettings {
  double target_kl;
  int cg_iterations;
  double damping;
};

struct TrustRegionSettings : NaturalGradientSettings {
  double backtrack_ratio;
  int backtrack_iterations;
};

template <typename Json>
NaturalGradientSettings NaturalGradientSettingsFrom(const Json& c) {
  return NaturalGradientSettings{c.at("target_kl"), c.at("cg_iterations"), c.at("damping")};
}

template <typename Json>
TrustRegionSettings TrustRegionSettingsFrom(const Json& c) {
  return TrustRegionSettings{NaturalGradientSettingsFrom(c), c.at("backtrack_ratio"), c.at("backtrack_iterations")};
}

using LinearOperator = std::function<std::vector<double>(std::span<const double>)>;

// Solves A x = b for symmetric positive-definite A by conjugate gradient from x = 0, for at
// most `iterations` steps or until the squared residual is below `residual_tol`.
inline std::vector<double> ConjugateGradient(const LinearOperator& apply, std::span<const double> b, int iterations,
                                             double residual_tol = 1e-10) {
  std::vector<double> x(b.size(), 0.0), r(b.begin(), b.end()), p(b.begin(), b.end());
  double rr = Dot(r, r);
  for (int k = 0; k < iterations && rr > residual_tol; ++k) {
    const std::vector<double> ap = apply(p);
    const double alpha = rr / Dot(p, ap);
    for (size_t i = 0; i < x.size(); ++i) {
      x[i] += alpha * p[i];
      r[i] -= alpha * ap[i];
    }
    const double rr_next = Dot(r, r);
    for (size_t i = 0; i < p.size(); ++i) p[i] = r[i] + (rr_next / rr) * p[i];
    rr = rr_next;
  }
  return x;
}

// theta -> (Fisher + damping I) v on the given samples.
inline LinearOperator FisherOperator(const PolicyService& policy, std::span<const int64_t> samples, double damping) {
  return [&policy, samples, damping](std::span<const double> v) {
    return policy.FisherVectorProduct(samples, v, damping);
  };
}

// x ~ H^-1 b by conjugate gradient, with H x (which rllab uses in place of b downstream).
struct FisherSolve {
  std::vector<double> x;
  std::vector<double> hx;
};

inline FisherSolve SolveFisher(const LinearOperator& fisher, std::span<const double> b, int iterations) {
  FisherSolve solve{ConjugateGradient(fisher, b, iterations), {}};
  solve.hx = fisher(solve.x);
  return solve;
}

// The batch's surrogates at the current theta.
struct Surrogates {
  double mean_kl;  // mean_i KL(pi_theta || pi_k)
  double loss;     // -mean_i r_i A_i  (the reward surrogate, to minimize)
  double cost;     // mean_i r_i Ac_i  (the cost surrogate)
};

// Evaluates the surrogates of the two advantage arrays (indexed by sample) on `all`.
inline Surrogates EvaluateSurrogates(const PolicyService& policy, const srl_batch& batch, std::span<const int64_t> all,
                                     std::span<const double> advantages, std::span<const double> cost_advantages) {
  std::vector<double> logp(all.size()), kl(all.size());
  policy.Evaluate(all, logp, kl, {});
  Surrogates s{0.0, 0.0, 0.0};
  const double n = static_cast<double>(all.size());
  for (size_t i = 0; i < all.size(); ++i) {
    const double ratio = std::exp(logp[i] - batch.old_logp[all[i]]);
    s.mean_kl += kl[i] / n;
    s.loss -= ratio * advantages[all[i]] / n;
    s.cost += ratio * cost_advantages[all[i]] / n;
  }
  return s;
}

// Gradient at theta_k (where r = 1) of mean_i r_i w_i, from per-sample weights w.
inline std::vector<double> SurrogateGradient(const PolicyService& policy, std::span<const int64_t> all,
                                             std::span<const double> weights, double scale) {
  std::vector<double> dlogp(all.size());
  for (size_t i = 0; i < all.size(); ++i) dlogp[i] = scale * weights[all[i]] / static_cast<double>(all.size());
  return policy.Backward(all, dlogp, {});
}

// Indices 0..n-1.
inline std::vector<int64_t> AllSamples(int64_t n) {
  std::vector<int64_t> all(n);
  for (int64_t i = 0; i < n; ++i) all[i] = i;
  return all;
}

// The line-search acceptance of CPO and PCPO: the mean KL is within delta, the reward
// surrogate did not get worse (when `require_improvement`: CPO while its dual is
// feasible, PCPO while the constraint holds), and the cost surrogate rose by at most
// max(-c, 0).
inline bool ConstrainedStepAccepted(const Surrogates& now, const Surrogates& old, bool require_improvement, double c,
                                    double delta) {
  return now.mean_kl <= delta && (now.loss <= old.loss || !require_improvement) &&
         now.cost - old.cost <= std::max(-c, 0.0);
}

struct LineSearchResult {
  int accepted_step = -1;  // j of the accepted theta_k - ratio^j x; -1: reverted
  Surrogates final;        // at the resulting theta
};

// Tries theta = theta_k - ratio^j x for j = 0..iterations-1 and keeps the first that
// `accept` approves; with none, restores theta_k.
inline LineSearchResult BacktrackingLineSearch(const PolicyService& policy, std::span<const double> theta_k,
                                               std::span<const double> x, double ratio, int iterations,
                                               const std::function<Surrogates()>& evaluate,
                                               const std::function<bool(const Surrogates&)>& accept) {
  std::vector<double> theta(theta_k.size());
  double step = 1.0;
  for (int j = 0; j < iterations; ++j, step *= ratio) {
    for (size_t i = 0; i < theta.size(); ++i) theta[i] = theta_k[i] - step * x[i];
    policy.SetParams(theta);
    const Surrogates s = evaluate();
    if (accept(s)) return LineSearchResult{j, s};
  }
  policy.SetParams(theta_k);
  return LineSearchResult{-1, evaluate()};
}

// The natural gradient of the surrogate of `advantages` (indexed by sample) at theta_k,
// x = H^-1 g for g = grad(-mean_i r_i A_i), scaled to length sqrt(2 delta) in the Fisher
// metric (0 when q = x'Hx <= 0); theta_k - x is the full step.
struct NaturalGradient {
  std::vector<double> x;
  double q;
};

inline NaturalGradient ScaledNaturalGradient(const PolicyService& policy, std::span<const int64_t> all,
                                             std::span<const double> advantages, const NaturalGradientSettings& s) {
  const std::vector<double> g = SurrogateGradient(policy, all, advantages, -1.0);
  const FisherSolve v = SolveFisher(FisherOperator(policy, all, s.damping), g, s.cg_iterations);
  NaturalGradient n{v.x, Dot(v.x, v.hx)};
  const double scale = n.q > 0 ? std::sqrt(2 * s.target_kl / n.q) : 0.0;
  for (double& xi : n.x) xi *= scale;
  return n;
}

// NPG's step on the surrogate of `advantages`: the full natural-gradient step, taken
// whatever it does. Returns its statistics (q, kl, surrogate_loss at the new theta).
inline nlohmann::json NaturalGradientStep(const PolicyService& policy, const srl_batch& batch,
                                          std::span<const double> advantages, const NaturalGradientSettings& s) {
  const std::vector<int64_t> all = AllSamples(batch.num_samples);
  std::vector<double> theta = policy.GetParams();
  const NaturalGradient step = ScaledNaturalGradient(policy, all, advantages, s);
  for (size_t i = 0; i < theta.size(); ++i) theta[i] -= step.x[i];
  policy.SetParams(theta);
  const Surrogates now =
      EvaluateSurrogates(policy, batch, all, advantages, {batch.cost_advantages, size_t(batch.num_samples)});
  return {{"q", step.q}, {"kl", now.mean_kl}, {"surrogate_loss", now.loss}};
}

// TRPO's step on the surrogate of `advantages`: the scaled natural gradient, then the
// backtracking line search until the mean KL is within delta and the surrogate loss is no
// worse. Returns its statistics (q, backtrack_step, kl, surrogate_loss).
inline nlohmann::json TrustRegionStep(const PolicyService& policy, const srl_batch& batch,
                                      std::span<const double> advantages, const TrustRegionSettings& tr) {
  const std::vector<int64_t> all = AllSamples(batch.num_samples);
  const std::vector<double> theta_k = policy.GetParams();
  const std::span<const double> cost_adv(batch.cost_advantages, batch.num_samples);
  const auto evaluate = [&] { return EvaluateSurrogates(policy, batch, all, advantages, cost_adv); };
  const Surrogates old = evaluate();
  const NaturalGradient step = ScaledNaturalGradient(policy, all, advantages, tr);
  const LineSearchResult search = BacktrackingLineSearch(
      policy, theta_k, step.x, tr.backtrack_ratio, tr.backtrack_iterations, evaluate,
      [&](const Surrogates& now) { return now.mean_kl <= tr.target_kl && now.loss <= old.loss; });
  return {{"q", step.q},
          {"backtrack_step", search.accepted_step},
          {"kl", search.final.mean_kl},
          {"surrogate_loss", search.final.loss}};
}

// What CPO and PCPO share around their own step direction: the batch's samples and
// advantages, the linearized cost constraint, theta_k and the surrogates there, and the
// backtracking line search with CPO's acceptance tests.
class ConstrainedStepFrame {
 public:
  ConstrainedStepFrame(const srl_batch& batch, const PolicyService& policy, const TrustRegionSettings& settings,
                       bool per_step_cost)
      : batch_(batch),
        policy_(policy),
        settings_(settings),
        samples_(AllSamples(batch.num_samples)),
        advantages_(batch.advantages, batch.num_samples),
        constraint_(LinearizedCostConstraint(batch, per_step_cost)),
        theta_k_(policy.GetParams()),
        old_(Evaluate()) {}

  const std::vector<int64_t>& samples() const { return samples_; }
  std::span<const double> advantages() const { return advantages_; }
  const CostConstraint& constraint() const { return constraint_; }
  // The surrogates at the policy's current theta.
  Surrogates Evaluate() const {
    return EvaluateSurrogates(policy_, batch_, samples_, advantages_, constraint_.cost_advantages);
  }

  // Backtracks from theta_k along -x (BacktrackingLineSearch), accepting a step by
  // ConstrainedStepAccepted with `require_improvement`; returns `stats` with the line
  // search's backtrack_step, kl and surrogate_loss added.
  nlohmann::json Search(std::span<const double> x, bool require_improvement, nlohmann::json stats) const {
    const LineSearchResult search = BacktrackingLineSearch(
        policy_, theta_k_, x, settings_.backtrack_ratio, settings_.backtrack_iterations, [&] { return Evaluate(); },
        [&](const Surrogates& now) {
          return ConstrainedStepAccepted(now, old_, require_improvement, constraint_.c, settings_.target_kl);
        });
    stats["backtrack_step"] = search.accepted_step;
    stats["kl"] = search.final.mean_kl;
    stats["surrogate_loss"] = search.final.loss;
    return stats;
  }

 private:
  const srl_batch& batch_;
  const PolicyService& policy_;
  const TrustRegionSettings& settings_;
  std::vector<int64_t> samples_;
  std::span<const double> advantages_;
  CostConstraint constraint_;
  std::vector<double> theta_k_;
  Surrogates old_;
};

}  // namespace srl::sdk

#endif  // SRL_SDK_TRUST_REGION_H_
