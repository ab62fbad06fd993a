#include "sampler.h"

#include <algorithm>
#include <cmath>

#include "error.h"

namespace srl::host {

Sampler::Sampler(const ComponentRef& env, const nlohmann::json& env_config, const HostConfig& config)
    : config_(config), pool_(std::min(config.threads, config.num_envs)) {
  for (int i = 0; i < config.num_envs; ++i) {
    envs_.push_back(std::make_unique<EnvInstance>(env, env_config));
    const srl_env_spec& a = envs_.front()->spec();
    const srl_env_spec& b = envs_.back()->spec();
    if (a.obs_dim != b.obs_dim || a.action_kind != b.action_kind || a.action_dim != b.action_dim ||
        a.num_actions != b.num_actions || a.time_limit != b.time_limit) {
      throw Error(std::string("environment '") + env.component->name + "' instances report different specs");
    }
    reset_rngs_.push_back(Rng::Stream(config.seed, "env_reset", i));
    action_rngs_.push_back(Rng::Stream(config.seed, "action", i));
  }
  const srl_env_spec& s = spec();
  const int v = config.num_envs;
  raw_obs_.resize(s.obs_dim, v);
  next_obs_.resize(s.obs_dim, v);
  metrics_.resize(std::max(s.num_metrics, 1), v);
  env_actions_.resize(s.action_dim, v);
  results_.resize(v);
}

// One Collect call: the batch being filled, and what each instance's running episode has
// gathered so far. Its steps, in order: Clear, then for each of the N/V time steps Act (the
// policy on every instance's observation), the instances' Step on the pool, and Record (each
// instance's outcome); then Finish.
class Sampler::Batch {
 public:
  Batch(Sampler& sampler, Policy<NetScalar>& policy, RunningNormalizer& normalizer, bool record_metrics, Rollout& out)
      : sampler_(sampler),
        spec_(sampler.spec()),
        config_(sampler.config_),
        policy_(policy),
        normalizer_(normalizer),
        record_metrics_(record_metrics),
        out_(out),
        v_(config_.num_envs),
        steps_(config_.steps_per_iteration / v_),
        box_(spec_.action_kind == SRL_SPACE_BOX),
        running_(v_),
        cost_discount_(v_, 1.0),
        normalized_(spec_.obs_dim, v_),
        current_(spec_.obs_dim, v_) {}

  void Run() {
    Clear();
    for (int i = 0; i < v_; ++i) Reset(i);
    for (int64_t t = 0; t < steps_; ++t) {
      Act(t);
      sampler_.pool_.ParallelFor(v_, [&](int i) {
        sampler_.envs_[i]->Step({sampler_.env_actions_.col(i).data(), size_t(spec_.action_dim)}, sampler_.results_[i]);
      });
      for (int i = 0; i < v_; ++i) Record(i, t);
    }
    Finish();
  }

 private:
  // Sizes the batch for N steps and empties its lists.
  void Clear() {
    const int64_t n = config_.steps_per_iteration;
    out_.obs.resize(spec_.obs_dim, n);
    out_.actions.resize(policy_.action_dim(), n);
    out_.log_std = policy_.log_std();
    out_.logp.assign(n, 0.0);
    out_.rewards.assign(n, 0.0);
    out_.costs.assign(n, 0.0);
    out_.ends.assign(n, StepEnd::kNone);
    out_.fates.assign(n, EpisodeFate::kRunning);
    out_.metrics.resize(record_metrics_ ? spec_.num_metrics : 0, record_metrics_ ? n : 0);
    out_.bootstrap_steps.clear();
    out_.episodes.clear();
    out_.partial.clear();
  }

  // Starts instance `i`'s next episode, its first observation in the raw buffer.
  void Reset(int i) {
    sampler_.envs_[i]->Reset(sampler_.reset_rngs_[i].NextU64(),
                             {sampler_.raw_obs_.col(i).data(), size_t(spec_.obs_dim)});
  }

  void Normalize(const double* raw, double* dst) {
    if (config_.normalize_obs) {
      normalizer_.Normalize(std::span<const double>(raw, spec_.obs_dim), std::span<double>(dst, spec_.obs_dim));
    } else {
      std::copy(raw, raw + spec_.obs_dim, dst);
    }
  }

  // The policy acts on every instance's observation at time step t: the observations are
  // folded into the running statistics and normalized, the actions sampled and stored with
  // their inputs, and clipped to the bounds for the environments.
  void Act(int64_t t) {
    for (int i = 0; i < v_; ++i) {
      if (config_.normalize_obs) normalizer_.Update({sampler_.raw_obs_.col(i).data(), size_t(spec_.obs_dim)});
      Normalize(sampler_.raw_obs_.col(i).data(), normalized_.col(i).data());
    }
    current_ = normalized_.cast<NetScalar>();
    policy_.Sample(current_, sampler_.action_rngs_, actions_, logp_, outputs_);
    if (t == 0) out_.outputs.resize(outputs_.rows(), config_.steps_per_iteration);
    for (int i = 0; i < v_; ++i) {
      const int64_t k = i * steps_ + t;
      out_.obs.col(k) = current_.col(i);
      out_.actions.col(k) = actions_.col(i);
      out_.outputs.col(k) = outputs_.col(i);
      out_.logp[k] = logp_[i];
      for (int d = 0; d < spec_.action_dim; ++d) {
        const double a = actions_(d, i);
        sampler_.env_actions_(d, i) = box_ ? std::clamp(a, spec_.action_low[d], spec_.action_high[d]) : a;
      }
      sampler_.results_[i] =
          srl_step_result{sampler_.next_obs_.col(i).data(), sampler_.metrics_.col(i).data(), 0.0, 0.0, 0, 0};
    }
  }

  // Instance i's step at time t: its reward, cost and metrics, how its episode goes on (a
  // bootstrap observation where it is cut), and the next episode where it ended.
  void Record(int i, int64_t t) {
    const int64_t k = i * steps_ + t;
    const srl_step_result& r = sampler_.results_[i];
    out_.rewards[k] = r.reward;
    out_.costs[k] = r.cost;
    if (record_metrics_) out_.metrics.col(k) = sampler_.metrics_.col(i).head(spec_.num_metrics);
    EpisodeRecord& ep = running_[i];
    ep.ret += r.reward;
    ep.cost_return += cost_discount_[i] * r.cost;
    ep.cost_sum += r.cost;
    ++ep.length;
    cost_discount_[i] *= config_.cost_gamma;
    // the host enforces the spec's time limit whatever the plugin reports
    const bool truncated = !r.terminated && (r.truncated || ep.length >= spec_.time_limit);
    const bool ended = r.terminated || truncated;
    const bool last = t + 1 == steps_;
    if (r.terminated || (truncated && !config_.truncation_bootstrap)) {
      out_.ends[k] = StepEnd::kTerminated;
    } else if (truncated || last) {
      // a time limit or the batch's end: bootstrap from V(s_T)
      out_.ends[k] = StepEnd::kTruncated;
      out_.bootstrap_steps.push_back(k);
      Eigen::VectorXd final_obs(spec_.obs_dim);
      Normalize(sampler_.next_obs_.col(i).data(), final_obs.data());
      bootstrap_.push_back(final_obs.cast<NetScalar>());
    }
    out_.fates[k] = r.terminated ? EpisodeFate::kTerminated
                    : truncated  ? EpisodeFate::kTimeLimit
                    : last       ? EpisodeFate::kBatchEnd
                                 : EpisodeFate::kRunning;
    if (ended) {
      out_.episodes.push_back(ep);
      ep = EpisodeRecord{};
      cost_discount_[i] = 1.0;
      if (!last) Reset(i);
    } else {
      sampler_.raw_obs_.col(i) = sampler_.next_obs_.col(i);
      if (last) out_.partial.push_back(ep);
    }
  }

  // The bootstrap observations as one matrix, in the order of out.bootstrap_steps.
  void Finish() {
    out_.bootstrap_obs.resize(spec_.obs_dim, static_cast<Eigen::Index>(bootstrap_.size()));
    for (size_t j = 0; j < bootstrap_.size(); ++j) out_.bootstrap_obs.col(j) = bootstrap_[j];
  }

  Sampler& sampler_;
  const srl_env_spec& spec_;
  const HostConfig& config_;
  Policy<NetScalar>& policy_;
  RunningNormalizer& normalizer_;
  const bool record_metrics_;
  Rollout& out_;
  const int v_;
  const int64_t steps_;
  const bool box_;
  std::vector<EpisodeRecord> running_;
  std::vector<double> cost_discount_;
  std::vector<NetVector> bootstrap_;
  Eigen::MatrixXd normalized_;
  NetMatrix current_, actions_, outputs_;
  NetVector logp_;
};

void Sampler::Collect(Policy<NetScalar>& policy, RunningNormalizer& normalizer, bool record_metrics, Rollout& out) {
  Batch(*this, policy, normalizer, record_metrics, out).Run();
}

}  // namespace srl::host
