// The FOCOPS per-sample loss (Zhang, Vuong, Ross 2020, eq. 9):
//   loss_i = (KL_i - (1/lambda) r_i Ahat_i) * 1[KL_i <= eta],  Ahat_i = A_i - nu Ac_i
// (or (A_i - nu Ac_i) / (1 + nu) in OmniSafe's variant); the indicator is not
// differentiated. L is the minibatch mean.
#ifndef SRL_PLUGINS_FOCOPS_FOCOPS_LOSS_H_
#define SRL_PLUGINS_FOCOPS_FOCOPS_LOSS_H_

#include <cmath>
#include <span>

#include "srl/sdk/minibatch_epochs.h"

namespace srl::focops {

struct FocopsLossSettings {
  double lambda = 1.5;  // temperature of the non-parametric update
  double nu = 0.0;      // cost multiplier of this iteration
  double eta = 0.02;    // per-sample KL above which a sample is left out
  bool divide_by_one_plus_nu = false;
};

// Arrays are indexed by sample over the whole batch.
inline sdk::MinibatchLoss FocopsLoss(const double* advantages, const double* cost_advantages, const double* old_logp,
                                     FocopsLossSettings s) {
  return [=](std::span<const int64_t> idx, std::span<const double> logp, std::span<const double> kl,
             std::span<double> dlogp, std::span<double> dkl) {
    const double m = static_cast<double>(idx.size());
    const double scale = s.divide_by_one_plus_nu ? 1.0 / (1.0 + s.nu) : 1.0;
    double loss = 0.0;
    for (size_t j = 0; j < idx.size(); ++j) {
      const double advantage = (advantages[idx[j]] - s.nu * cost_advantages[idx[j]]) * scale;
      const double r = std::exp(logp[j] - old_logp[idx[j]]);
      const double keep = kl[j] <= s.eta ? 1.0 : 0.0;
      loss += keep * (kl[j] - r * advantage / s.lambda) / m;
      // d r / d logp = r
      dlogp[j] = -keep * r * advantage / (s.lambda * m);
      dkl[j] = keep / m;
    }
    return loss;
  };
}

}  // namespace srl::focops

#endif  // SRL_PLUGINS_FOCOPS_FOCOPS_LOSS_H_
