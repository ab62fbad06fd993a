#include "critics.h"

#include <algorithm>
#include <functional>
#include <future>
#include <numeric>
#include <span>

#include "framework/core/gae.h"
#include "framework/core/shuffle.h"

namespace srl::host {
namespace {

std::vector<int> CriticSizes(int obs_dim, const HostConfig& c) {
  std::vector<int> sizes{obs_dim};
  sizes.insert(sizes.end(), c.hidden_sizes.begin(), c.hidden_sizes.end());
  sizes.push_back(1);
  return sizes;
}

}  // namespace

Critics::Critics(int obs_dim, bool one_hot_obs, const HostConfig& config)
    : config_(config),
      net_(CriticSizes(obs_dim, config), one_hot_obs),
      value_params_(net_.num_params()),
      cost_value_params_(net_.num_params()),
      value_optimizer_(net_.num_params()),
      cost_value_optimizer_(net_.num_params()),
      minibatch_rng_(Rng::Stream(config.seed, "critic")) {
  Rng value_init = Rng::Stream(config.seed, "value_init");
  net_.Initialize(value_init, NetScalar(0.1), value_params_.data());
  Rng cost_init = Rng::Stream(config.seed, "cost_value_init");
  net_.Initialize(cost_init, NetScalar(0.1), cost_value_params_.data());
}

Estimates Critics::Estimate(const Rollout& batch, bool cost, double gamma) {
  const AlignedVector<NetScalar>& params = cost ? cost_value_params_ : value_params_;
  const std::vector<double>& signal = cost ? batch.costs : batch.rewards;
  const int64_t n = config_.steps_per_iteration;
  const Eigen::MatrixXd values = net_.Forward(params.data(), batch.obs, workspace_).cast<double>();
  // V(s_T) of each truncated episode's last state; 0 where the episode terminated
  std::vector<double> bootstrap(n, 0.0);
  if (batch.bootstrap_obs.cols() > 0) {
    const Eigen::MatrixXd tail = net_.Forward(params.data(), batch.bootstrap_obs, workspace_).cast<double>();
    for (size_t j = 0; j < batch.bootstrap_steps.size(); ++j) bootstrap[batch.bootstrap_steps[j]] = tail(0, j);
  }
  Estimates out{std::vector<double>(n, 0.0), std::vector<double>(n, 0.0)};
  const int64_t steps = n / config_.num_envs;
  for (int64_t start = 0; start < n; start += steps) {
    const auto segment = [&](auto& v) { return std::span(v.data() + start, steps); };
    ComputeGae(segment(signal), std::span<const double>(values.data() + start, steps), segment(bootstrap),
               std::span<const StepEnd>(batch.ends.data() + start, steps), gamma, config_.gae_lambda,
               segment(out.advantages), segment(out.targets));
  }
  return out;
}

Critics::Losses Critics::Fit(const Rollout& batch, const std::vector<double>& returns,
                             const std::vector<double>& cost_returns, int epochs, double lr, bool parallel) {
  Losses losses;
  const auto fit_value = [&](Rng& rng) {
    losses.value = FitOne(value_params_, value_optimizer_, workspace_, rng, batch, returns, epochs, lr);
  };
  const auto fit_cost = [&](Rng& rng) {
    losses.cost_value =
        FitOne(cost_value_params_, cost_value_optimizer_, cost_workspace_, rng, batch, cost_returns, epochs, lr);
  };
  if (!parallel) {
    fit_value(minibatch_rng_);
    fit_cost(minibatch_rng_);
    return losses;
  }
  // the shuffles' draws depend on the stream alone: replaying the value critic's on a
  // scratch order gives the stream the cost critic starts from
  Rng value_rng = minibatch_rng_;
  std::vector<int64_t> scratch(static_cast<size_t>(config_.steps_per_iteration));
  for (int epoch = 0; epoch < epochs; ++epoch) Shuffle(std::span<int64_t>(scratch), minibatch_rng_);
  std::future<void> value = std::async(std::launch::async, fit_value, std::ref(value_rng));
  try {
    fit_cost(minibatch_rng_);
  } catch (...) {
    value.wait();  // the task refers to this frame
    throw;
  }
  value.get();
  return losses;
}

double Critics::FitOne(AlignedVector<NetScalar>& params, Adam<NetScalar>& optimizer,
                       Mlp<NetScalar>::Workspace& workspace, Rng& minibatch_rng, const Rollout& batch,
                       const std::vector<double>& targets, int epochs, double lr) const {
  const int64_t n = config_.steps_per_iteration;
  const int64_t mb = config_.critic_minibatch_size;
  const auto l2 = static_cast<NetScalar>(config_.critic_l2);
  std::vector<int64_t> order(n);
  AlignedVector<NetScalar> grad(params.size());
  NetMatrix x, dout;
  for (int epoch = 0; epoch < epochs; ++epoch) {
    std::iota(order.begin(), order.end(), int64_t{0});
    Shuffle(std::span<int64_t>(order), minibatch_rng);
    for (int64_t start = 0; start < n; start += mb) {
      const int64_t m = std::min(mb, n - start);
      const Eigen::Map<const Eigen::Matrix<int64_t, Eigen::Dynamic, 1>> idx(order.data() + start, m);
      x = batch.obs(Eigen::all, idx);
      const NetMatrix& v = net_.Forward(params.data(), x, workspace);
      dout.resize(1, m);
      for (int64_t j = 0; j < m; ++j) {
        dout(0, j) = static_cast<NetScalar>(2.0 * (v(0, j) - targets[idx[j]]) / static_cast<double>(m));
      }
      // loss = mean (V - target)^2 + l2 * |params|^2
      for (size_t p = 0; p < params.size(); ++p) grad[p] = 2 * l2 * params[p];
      net_.Backward(params.data(), dout, workspace, grad.data());
      optimizer.Step(params.data(), grad.data(), lr);
    }
  }
  const NetMatrix& v = net_.Forward(params.data(), batch.obs, workspace);
  double mse = 0.0;
  for (int64_t j = 0; j < n; ++j) mse += (v(0, j) - targets[j]) * (v(0, j) - targets[j]) / static_cast<double>(n);
  return mse;
}

}  // namespace srl::host
