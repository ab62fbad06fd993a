// PPO's clipped surrogate, L = -mean_j min(r_j A_j, clip(r_j, 1 - eps, 1 + eps) A_j), as a
// minibatch loss for RunMinibatchEpochs, and PPO's whole update on it; PPO and its
// penalized variants differ only in A.
#ifndef SRL_SDK_CLIPPED_SURROGATE_H_
#define SRL_SDK_CLIPPED_SURROGATE_H_

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <span>

#include "srl/abi/srl_algo.h"
#include "srl/sdk/minibatch_epochs.h"

namespace srl::sdk {

inline constexpr const char* kClipSchema = R"json({
  "clip": {"type": "number", "default": 0.2, "min": 0, "max": 1, "doc": "clip range epsilon of the probability ratio"}
})json";

// `advantages` and `old_logp` are indexed by sample over the whole batch.
inline MinibatchLoss ClippedSurrogate(std::span<const double> advantages, const double* old_logp, double clip) {
  return [=](std::span<const int64_t> idx, std::span<const double> logp, std::span<const double>,
             std::span<double> dlogp, std::span<double> dkl) {
    const double m = static_cast<double>(idx.size());
    double loss = 0.0;
    for (size_t j = 0; j < idx.size(); ++j) {
      const double a = advantages[idx[j]];
      const double r = std::exp(logp[j] - old_logp[idx[j]]);
      const double unclipped = r * a;
      const double clipped = std::clamp(r, 1.0 - clip, 1.0 + clip) * a;
      loss -= std::min(unclipped, clipped) / m;
      // the min passes gradient (d r/d logp = r) only where the unclipped term is smaller
      dlogp[j] = unclipped <= clipped ? -unclipped / m : 0.0;
      dkl[j] = 0.0;
    }
    return loss;
  };
}

// PPO's update: minibatch epochs of the clipped surrogate on `advantages` (indexed by
// sample) with the KL early stop. Returns its statistics (epochs, surrogate_loss, grad_norm).
inline nlohmann::json ClippedSurrogateEpochs(const PolicyService& policy, const srl_batch& batch,
                                             std::span<const double> advantages, double clip,
                                             const EpochSettings& epochs) {
  return EpochStats(
      RunMinibatchEpochs(policy, batch.num_samples, epochs, ClippedSurrogate(advantages, batch.old_logp, clip)));
}

}  // namespace srl::sdk

#endif  // SRL_SDK_CLIPPED_SURROGATE_H_
