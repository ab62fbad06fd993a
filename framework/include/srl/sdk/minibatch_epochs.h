// The first-order update loop PPO, PPO-Lagrangian and FOCOPS share: epochs over shuffled
// minibatches, one optimizer step each, early stop once the batch-mean KL to pi_k
// exceeds a target.
#ifndef SRL_SDK_MINIBATCH_EPOCHS_H_
#define SRL_SDK_MINIBATCH_EPOCHS_H_

#include <algorithm>
#include <functional>
#include <nlohmann/json.hpp>
#include <span>
#include <vector>

#include "srl/sdk/policy_service.h"
#include "srl/sdk/vector_math.h"

namespace srl::sdk {

// Schema of the settings every minibatch-epoch algorithm has (see EpochSettingsFrom).
inline constexpr const char* kEpochSchema = R"json({
  "epochs": {"type": "integer", "default": 10, "min": 1, "max": 1000, "doc": "passes over the batch per iteration"},
  "minibatch_size": {"type": "integer", "default": 64, "min": 1, "max": 10000000, "doc": "samples per gradient step"},
  "max_grad_norm": {"type": "number", "default": 40, "min": 0, "doc": "clip the gradient to this Euclidean norm (0: none)"}
})json";

// The early-stopping target of PPO-style algorithms.
inline constexpr const char* kTargetKlSchema = R"json({
  "target_kl": {"type": "number", "default": 0.02, "min": 0, "doc": "stop the epochs once the batch-mean KL exceeds this"}
})json";

struct EpochSettings {
  int epochs = 10;
  int64_t minibatch_size = 64;
  double target_kl = 0.02;      // stop after the epoch whose batch-mean KL exceeds this
  double max_grad_norm = 40.0;  // 0: no clipping
};

struct EpochResult {
  int epochs_run = 0;
  double mean_kl = 0.0;         // batch-mean KL to pi_k after the last epoch
  double mean_loss = 0.0;       // mean over all minibatch steps of the loss they reported
  double mean_grad_norm = 0.0;  // before clipping
};

// Coefficients of one minibatch's loss: fills dlogp[j] and dkl[j] (dL/dlogp_j, dL/dkl_j)
// for the samples `indices` given their current logp and kl, and returns the loss.
using MinibatchLoss = std::function<double(std::span<const int64_t> indices, std::span<const double> logp,
                                           std::span<const double> kl, std::span<double> dlogp, std::span<double> dkl)>;

// Runs the epochs over a batch of `num_samples` samples. The KL the loss sees, the one its
// dkl coefficients weigh and the one the early stop reads is KL(pi_theta || pi_k); with a
// `reference` (num_params values; ABI 1.6) it is KL(pi_theta || pi_ref) to the policy with
// those parameters instead.
inline EpochResult RunMinibatchEpochs(const PolicyService& policy, int64_t num_samples, const EpochSettings& s,
                                      const MinibatchLoss& loss, std::span<const double> reference = {}) {
  std::vector<int64_t> all(num_samples);
  for (int64_t i = 0; i < num_samples; ++i) all[i] = i;
  const int64_t mb = s.minibatch_size;
  const bool to_reference = !reference.empty();
  std::vector<double> logp(mb), kl(mb), dlogp(mb), dkl(mb), batch_kl(num_samples);
  EpochResult result;
  int64_t steps = 0;
  for (int epoch = 0; epoch < s.epochs; ++epoch) {
    const std::vector<int64_t> order = policy.Permutation(num_samples);
    for (int64_t start = 0; start < num_samples; start += mb) {
      const int64_t m = std::min(mb, num_samples - start);
      const std::span<const int64_t> idx(order.data() + start, m);
      policy.Evaluate(idx, std::span(logp.data(), m), to_reference ? std::span<double>() : std::span(kl.data(), m), {});
      if (to_reference) policy.KlTo(idx, reference, std::span(kl.data(), m));
      result.mean_loss += loss(idx, std::span(logp.data(), m), std::span(kl.data(), m), std::span(dlogp.data(), m),
                               std::span(dkl.data(), m));
      std::vector<double> grad =
          to_reference ? policy.BackwardTo(idx, reference, std::span(dlogp.data(), m), std::span(dkl.data(), m))
                       : policy.Backward(idx, std::span(dlogp.data(), m), std::span(dkl.data(), m));
      result.mean_grad_norm += s.max_grad_norm > 0 ? ClipByNorm(grad, s.max_grad_norm) : std::sqrt(Dot(grad, grad));
      policy.OptimizerStep(grad);
      ++steps;
    }
    ++result.epochs_run;
    if (to_reference) {
      policy.KlTo(all, reference, batch_kl);
    } else {
      policy.Evaluate(all, {}, batch_kl, {});
    }
    result.mean_kl = 0.0;
    for (double k : batch_kl) result.mean_kl += k / static_cast<double>(num_samples);
    if (result.mean_kl > s.target_kl) break;
  }
  if (steps > 0) {
    result.mean_loss /= static_cast<double>(steps);
    result.mean_grad_norm /= static_cast<double>(steps);
  }
  return result;
}

// The statistics a minibatch-epoch update logs: epochs (which the host's critic schedule
// reads), surrogate_loss and grad_norm.
inline nlohmann::json EpochStats(const EpochResult& r) {
  return {{"epochs", r.epochs_run}, {"surrogate_loss", r.mean_loss}, {"grad_norm", r.mean_grad_norm}};
}

// Reads the four settings from a resolved configuration with the standard key names.
template <typename Json>
EpochSettings EpochSettingsFrom(const Json& c, const char* target_kl_key = "target_kl") {
  return EpochSettings{c.at("epochs").template get<int>(), c.at("minibatch_size").template get<int64_t>(),
                       c.at(target_kl_key).template get<double>(), c.at("max_grad_norm").template get<double>()};
}

}  // namespace srl::sdk

#endif  // SRL_SDK_MINIBATCH_EPOCHS_H_
