// The two critics every algorithm shares: the value and cost-value networks (one shape),
// their Adam optimizers and minibatch stream, the GAE advantages and targets computed from
// them, and their fit to those targets.
#ifndef SRL_HOST_CRITICS_H_
#define SRL_HOST_CRITICS_H_

#include <vector>

#include "framework/core/adam.h"
#include "framework/core/mlp.h"
#include "host_config.h"
#include "network_precision.h"
#include "sampler.h"
#include "srl/sdk/rng.h"

namespace srl::host {

// One signal's (reward's or cost's) advantages and value targets over a batch.
struct Estimates {
  std::vector<double> advantages;  // raw GAE advantages
  std::vector<double> targets;     // advantages + values: the critic's regression targets
};

class Critics {
 public:
  // Both critics of `obs_dim` inputs (one-hot with `one_hot_obs`, see Mlp) and the
  // configured hidden sizes, initialized from the run seed's "value_init" and
  // "cost_value_init" streams.
  Critics(int obs_dim, bool one_hot_obs, const HostConfig& config);

  // GAE over the batch's per-instance segments, of the reward (`cost` false) or the cost.
  Estimates Estimate(const Rollout& batch, bool cost, double gamma);

  // Fits the value critic to `returns` and the cost critic to `cost_returns` with `epochs`
  // passes of minibatches each at learning rate `lr`; returns their final mean squared errors.
  // The minibatch stream serves the value critic's passes, then the cost critic's. With
  // `parallel` the two fits run at once on two threads, the cost critic starting from the
  // stream as the value critic's passes leave it, so the results are the same bits.
  struct Losses {
    double value = 0.0, cost_value = 0.0;
  };
  Losses Fit(const Rollout& batch, const std::vector<double>& returns, const std::vector<double>& cost_returns,
             int epochs, double lr, bool parallel);

  // The state a checkpoint keeps.
  AlignedVector<NetScalar>& value_params() { return value_params_; }
  AlignedVector<NetScalar>& cost_value_params() { return cost_value_params_; }
  Adam<NetScalar>& value_optimizer() { return value_optimizer_; }
  Adam<NetScalar>& cost_value_optimizer() { return cost_value_optimizer_; }
  Rng& minibatch_rng() { return minibatch_rng_; }

 private:
  double FitOne(AlignedVector<NetScalar>& params, Adam<NetScalar>& optimizer, Mlp<NetScalar>::Workspace& workspace,
                Rng& minibatch_rng, const Rollout& batch, const std::vector<double>& targets, int epochs,
                double lr) const;

  const HostConfig& config_;
  Mlp<NetScalar> net_;
  AlignedVector<NetScalar> value_params_, cost_value_params_;
  Adam<NetScalar> value_optimizer_, cost_value_optimizer_;
  Mlp<NetScalar>::Workspace workspace_, cost_workspace_;
  Rng minibatch_rng_;
};

}  // namespace srl::host

#endif  // SRL_HOST_CRITICS_H_
