// P3O's minibatch loss (Zhang et al., IJCAI 2022): PPO's clipped reward loss plus an exact
// ReLU penalty on the cost surrogate,
//   L = -mean_j min(r_j A_j, clip(r_j) A_j) + kappa max(0, L_C)
// with L_C as OmniSafe computes it, mean_j r_j Ac_j + (J_C - d), or as the paper states it,
// mean_j max(r_j Ac_j, clip(r_j) Ac_j) + (1 - gamma_c)(J_C - d) (pessimistic clipping).
// The gate is evaluated per minibatch; while it is shut the loss is PPO's.
#ifndef SRL_PLUGINS_PENALTY_P3O_LOSS_H_
#define SRL_PLUGINS_PENALTY_P3O_LOSS_H_

#include <algorithm>
#include <cmath>
#include <span>

#include "srl/sdk/clipped_surrogate.h"

namespace srl::penalty {

struct P3oTerms {
  double kappa;      // the penalty's weight
  double gap;        // the constant of L_C: J_C - d, or (1 - gamma_c)(J_C - d)
  bool pessimistic;  // the paper's clipped cost surrogate
  double clip;
};

// `advantages`, `cost_advantages` and `old_logp` are indexed by sample over the batch.
inline sdk::MinibatchLoss P3oLoss(std::span<const double> advantages, std::span<const double> cost_advantages,
                                  const double* old_logp, const P3oTerms& t) {
  const sdk::MinibatchLoss reward = sdk::ClippedSurrogate(advantages, old_logp, t.clip);
  return [=](std::span<const int64_t> idx, std::span<const double> logp, std::span<const double> kl,
             std::span<double> dlogp, std::span<double> dkl) {
    double loss = reward(idx, logp, kl, dlogp, dkl);
    const double m = static_cast<double>(idx.size());
    double cost = t.gap;
    for (size_t j = 0; j < idx.size(); ++j) {
      const double ac = cost_advantages[idx[j]];
      const double r = std::exp(logp[j] - old_logp[idx[j]]);
      cost += (t.pessimistic ? std::max(r * ac, std::clamp(r, 1.0 - t.clip, 1.0 + t.clip) * ac) : r * ac) / m;
    }
    if (cost <= 0) return loss;  // the constraint holds: no penalty, no gradient
    for (size_t j = 0; j < idx.size(); ++j) {
      const double ac = cost_advantages[idx[j]];
      const double r = std::exp(logp[j] - old_logp[idx[j]]);
      // the max passes gradient (d r/d logp = r) only where the unclipped term is larger
      const bool passes = !t.pessimistic || r * ac >= std::clamp(r, 1.0 - t.clip, 1.0 + t.clip) * ac;
      if (passes) dlogp[j] += t.kappa * r * ac / m;
    }
    return loss + t.kappa * cost;
  };
}

}  // namespace srl::penalty

#endif  // SRL_PLUGINS_PENALTY_P3O_LOSS_H_
