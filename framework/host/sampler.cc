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

void Sampler::Collect(Policy<NetScalar>& policy, RunningNormalizer& normalizer, bool record_metrics, Rollout& out) {
  const srl_env_spec& s = spec();
  const int v = config_.num_envs;
  const int64_t steps = config_.steps_per_iteration / v;
  const int64_t n = config_.steps_per_iteration;
  const bool box = s.action_kind == SRL_SPACE_BOX;

  out.obs.resize(s.obs_dim, n);
  out.actions.resize(policy.action_dim(), n);
  out.log_std = policy.log_std();
  out.logp.assign(n, 0.0);
  out.rewards.assign(n, 0.0);
  out.costs.assign(n, 0.0);
  out.ends.assign(n, StepEnd::kNone);
  out.fates.assign(n, EpisodeFate::kRunning);
  out.metrics.resize(record_metrics ? s.num_metrics : 0, record_metrics ? n : 0);
  out.bootstrap_steps.clear();
  out.episodes.clear();
  out.partial.clear();
  std::vector<NetVector> bootstrap;
  std::vector<EpisodeRecord> running(v);
  std::vector<double> cost_discount(v, 1.0);

  const auto normalize = [&](const double* raw, double* dst) {
    if (config_.normalize_obs) {
      normalizer.Normalize(std::span<const double>(raw, s.obs_dim), std::span<double>(dst, s.obs_dim));
    } else {
      std::copy(raw, raw + s.obs_dim, dst);
    }
  };

  for (int i = 0; i < v; ++i) envs_[i]->Reset(reset_rngs_[i].NextU64(), {raw_obs_.col(i).data(), size_t(s.obs_dim)});
  Eigen::MatrixXd normalized(s.obs_dim, v);
  NetMatrix current(s.obs_dim, v), actions, outputs;
  NetVector logp;
  for (int64_t t = 0; t < steps; ++t) {
    // normalize what the policy acts on, folding it into the running statistics first
    for (int i = 0; i < v; ++i) {
      if (config_.normalize_obs) normalizer.Update({raw_obs_.col(i).data(), size_t(s.obs_dim)});
      normalize(raw_obs_.col(i).data(), normalized.col(i).data());
    }
    current = normalized.cast<NetScalar>();
    policy.Sample(current, action_rngs_, actions, logp, outputs);
    if (t == 0) out.outputs.resize(outputs.rows(), n);
    for (int i = 0; i < v; ++i) {
      const int64_t k = i * steps + t;
      out.obs.col(k) = current.col(i);
      out.actions.col(k) = actions.col(i);
      out.outputs.col(k) = outputs.col(i);
      out.logp[k] = logp[i];
      for (int d = 0; d < s.action_dim; ++d) {
        const double a = actions(d, i);
        env_actions_(d, i) = box ? std::clamp(a, s.action_low[d], s.action_high[d]) : a;
      }
      results_[i] = srl_step_result{next_obs_.col(i).data(), metrics_.col(i).data(), 0.0, 0.0, 0, 0};
    }
    pool_.ParallelFor(v, [&](int i) {
      envs_[i]->Step({env_actions_.col(i).data(), size_t(s.action_dim)}, results_[i]);
    });
    for (int i = 0; i < v; ++i) {
      const int64_t k = i * steps + t;
      const srl_step_result& r = results_[i];
      out.rewards[k] = r.reward;
      out.costs[k] = r.cost;
      if (record_metrics) out.metrics.col(k) = metrics_.col(i).head(s.num_metrics);
      EpisodeRecord& ep = running[i];
      ep.ret += r.reward;
      ep.cost_return += cost_discount[i] * r.cost;
      ep.cost_sum += r.cost;
      ++ep.length;
      cost_discount[i] *= config_.cost_gamma;
      // the host enforces the spec's time limit whatever the plugin reports
      const bool truncated = !r.terminated && (r.truncated || ep.length >= s.time_limit);
      const bool ended = r.terminated || truncated;
      const bool last = t + 1 == steps;
      if (r.terminated || (truncated && !config_.truncation_bootstrap)) {
        out.ends[k] = StepEnd::kTerminated;
      } else if (truncated || last) {
        // a time limit or the batch's end: bootstrap from V(s_T)
        out.ends[k] = StepEnd::kTruncated;
        out.bootstrap_steps.push_back(k);
        Eigen::VectorXd last(s.obs_dim);
        normalize(next_obs_.col(i).data(), last.data());
        bootstrap.push_back(last.cast<NetScalar>());
      }
      out.fates[k] = r.terminated ? EpisodeFate::kTerminated
                     : truncated  ? EpisodeFate::kTimeLimit
                     : last       ? EpisodeFate::kBatchEnd
                                  : EpisodeFate::kRunning;
      if (ended) {
        out.episodes.push_back(ep);
        ep = EpisodeRecord{};
        cost_discount[i] = 1.0;
        if (!last) envs_[i]->Reset(reset_rngs_[i].NextU64(), {raw_obs_.col(i).data(), size_t(s.obs_dim)});
      } else {
        raw_obs_.col(i) = next_obs_.col(i);
        if (last) out.partial.push_back(ep);
      }
    }
  }
  out.bootstrap_obs.resize(s.obs_dim, static_cast<Eigen::Index>(bootstrap.size()));
  for (size_t j = 0; j < bootstrap.size(); ++j) out.bootstrap_obs.col(j) = bootstrap[j];
}

}  // namespace srl::host
