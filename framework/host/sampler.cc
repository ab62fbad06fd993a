#include "sampler.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <utility>

#include "error.h"

namespace srl::host {

bool StateIndexInputs(const srl_env_spec& spec, const HostConfig& config) {
  return OneHotObservations(spec) && !config.normalize_obs && config.embedding_lookup;
}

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
  state_indices_ = StateIndexInputs(s, config);
  const int v = config.num_envs;
  raw_obs_.resize(s.obs_dim, v);
  next_obs_.resize(s.obs_dim, v);
  metrics_.resize(std::max(s.num_metrics, 1), v);
  env_actions_.resize(s.action_dim, v);
  results_.resize(v);
}

// One Collect call: the batch being filled, and what each instance's running episode has
// gathered so far. Its steps: Clear, then one of two schedules, then Finish.
// - Lockstep (normalizer_update per_step): for each of the N/V time steps, Act (the policy
//   on every instance's observation, one batched pass, the shared statistics updated per
//   observation), the instances' Step on the pool, and Record (each instance's outcome).
// - Independent (per_batch): each instance runs its N/V steps on a worker of the pool, with
//   a policy copy of its own, normalizing with the run's statistics plus its own
//   observations of this batch; the statistics are merged in instance order at the end.
//   An instance's steps depend on nothing but itself, so the batch does not depend on the
//   number of threads.
// Episodes and bootstrap states are listed per instance and put in (time step, instance)
// order by Finish, the order in which lockstep sampling meets them.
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
        input_rows_(sampler.state_indices_ ? 1 : spec_.obs_dim),
        lanes_(v_) {
    for (Lane& lane : lanes_) lane.running.metric_sums.assign(spec_.num_metrics, 0.0);
  }

  void Run() {
    Clear();
    if (config_.normalizer_per_batch) {
      if (sampler_.policies_.empty()) sampler_.policies_.assign(v_, policy_);
      sampler_.pool_.ParallelFor(v_, [&](int i) { RunAlone(i); });
      MergeStatistics();
    } else {
      RunLockstep();
    }
    Finish();
  }

 private:
  // What one instance gathers in a batch besides the sample columns it owns.
  struct Lane {
    EpisodeRecord running;  // the episode in progress
    double cost_discount = 1.0;
    std::vector<std::pair<int64_t, EpisodeRecord>> episodes;  // (sample, episode) ended there
    std::vector<std::pair<int64_t, NetVector>> bootstrap;     // (sample, normalized s_T)
    // independent schedule only: the statistics it normalizes with (the run's plus its own
    // observations so far) and its own observations' statistics alone
    std::optional<RunningNormalizer> normalizer, own;
    NetMatrix current, actions, outputs;
    NetVector logp;
  };

  void RunLockstep() {
    for (int i = 0; i < v_; ++i) Reset(i);
    Eigen::MatrixXd normalized(spec_.obs_dim, v_);
    NetMatrix current(input_rows_, v_), actions, outputs;
    NetVector logp;
    for (int64_t t = 0; t < steps_; ++t) {
      // the policy acts on every instance's observation at time step t: each is folded into
      // the running statistics and normalized, then one batched pass samples the actions
      for (int i = 0; i < v_; ++i) {
        if (config_.normalize_obs) normalizer_.Update(RawObs(i));
        if (sampler_.state_indices_) {
          current(0, i) = StateIndex(RawObs(i).data());
        } else {
          Normalize(normalizer_, RawObs(i).data(), normalized.col(i).data());
        }
      }
      if (!sampler_.state_indices_) current = normalized.cast<NetScalar>();
      policy_.Sample(current, sampler_.action_rngs_, actions, logp, outputs);
      for (int i = 0; i < v_; ++i) Store(i, t, current.col(i), actions.col(i), outputs.col(i), logp[i]);
      sampler_.pool_.ParallelFor(v_, [&](int i) { Step(i); });
      for (int i = 0; i < v_; ++i) Record(i, t, normalizer_);
    }
  }

  // Instance i's whole segment on the calling thread.
  void RunAlone(int i) {
    Lane& lane = lanes_[i];
    Policy<NetScalar>& policy = sampler_.policies_[i];
    policy.params() = policy_.params();
    lane.normalizer.emplace(normalizer_);
    lane.own.emplace(spec_.obs_dim);
    Reset(i);
    for (int64_t t = 0; t < steps_; ++t) {
      if (config_.normalize_obs) {
        lane.normalizer->Update(RawObs(i));
        lane.own->Update(RawObs(i));
      }
      lane.current = NetworkInput(*lane.normalizer, RawObs(i).data());
      policy.Sample(lane.current, std::span<Rng>(&sampler_.action_rngs_[i], 1), lane.actions, lane.logp, lane.outputs);
      Store(i, t, lane.current.col(0), lane.actions.col(0), lane.outputs.col(0), lane.logp[0]);
      Step(i);
      Record(i, t, *lane.normalizer);
    }
  }

  // The run's statistics after an independent batch: instance 0's (the run's plus its own
  // observations, in order), then each other instance's own, in instance order. With one
  // instance this is exactly the lockstep schedule's update.
  void MergeStatistics() {
    if (!config_.normalize_obs) return;
    normalizer_ = *lanes_[0].normalizer;
    for (int i = 1; i < v_; ++i) normalizer_.Merge(*lanes_[i].own);
  }

  // Sizes the batch for N steps and empties its lists.
  void Clear() {
    const int64_t n = config_.steps_per_iteration;
    out_.obs.resize(input_rows_, n);
    out_.actions.resize(policy_.action_dim(), n);
    out_.outputs.resize(policy_.layer_sizes().back(), n);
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

  std::span<const double> RawObs(int i) const { return {sampler_.raw_obs_.col(i).data(), size_t(spec_.obs_dim)}; }

  // Starts instance `i`'s next episode, its first observation in the raw buffer.
  void Reset(int i) {
    sampler_.envs_[i]->Reset(sampler_.reset_rngs_[i].NextU64(),
                             {sampler_.raw_obs_.col(i).data(), size_t(spec_.obs_dim)});
  }

  // The position of the 1 in a one-hot observation (the instance checked that it is one).
  NetScalar StateIndex(const double* raw) const {
    return static_cast<NetScalar>(std::find(raw, raw + spec_.obs_dim, 1.0) - raw);
  }

  // An observation as the networks take it: its state index, or normalized by `normalizer`.
  NetVector NetworkInput(const RunningNormalizer& normalizer, const double* raw) const {
    if (sampler_.state_indices_) return NetVector::Constant(1, StateIndex(raw));
    Eigen::VectorXd normalized(spec_.obs_dim);
    Normalize(normalizer, raw, normalized.data());
    return normalized.cast<NetScalar>();
  }

  void Normalize(const RunningNormalizer& normalizer, const double* raw, double* dst) const {
    if (config_.normalize_obs) {
      normalizer.Normalize(std::span<const double>(raw, spec_.obs_dim), std::span<double>(dst, spec_.obs_dim));
    } else {
      std::copy(raw, raw + spec_.obs_dim, dst);
    }
  }

  // Instance i's action at time step t: stored with its input, and clipped to the bounds
  // for the environment.
  template <typename Obs, typename Action, typename Output>
  void Store(int i, int64_t t, const Obs& obs, const Action& action, const Output& output, NetScalar logp) {
    const int64_t k = i * steps_ + t;
    out_.obs.col(k) = obs;
    out_.actions.col(k) = action;
    out_.outputs.col(k) = output;
    out_.logp[k] = logp;
    for (int d = 0; d < spec_.action_dim; ++d) {
      const double a = action(d);
      sampler_.env_actions_(d, i) = box_ ? std::clamp(a, spec_.action_low[d], spec_.action_high[d]) : a;
    }
  }

  void Step(int i) {
    srl_step_result& r = sampler_.results_[i];
    r = srl_step_result{sampler_.next_obs_.col(i).data(), sampler_.metrics_.col(i).data(), 0.0, 0.0, 0, 0};
    sampler_.envs_[i]->Step({sampler_.env_actions_.col(i).data(), size_t(spec_.action_dim)}, r);
  }

  // Instance i's step at time t: its reward, cost and metrics, how its episode goes on (a
  // bootstrap observation, normalized by `normalizer`, where it is cut), and the next
  // episode where it ended.
  void Record(int i, int64_t t, const RunningNormalizer& normalizer) {
    const int64_t k = i * steps_ + t;
    const srl_step_result& r = sampler_.results_[i];
    Lane& lane = lanes_[i];
    out_.rewards[k] = r.reward;
    out_.costs[k] = r.cost;
    if (record_metrics_) out_.metrics.col(k) = sampler_.metrics_.col(i).head(spec_.num_metrics);
    EpisodeRecord& ep = lane.running;
    ep.ret += r.reward;
    ep.cost_return += lane.cost_discount * r.cost;
    ep.cost_sum += r.cost;
    ++ep.length;
    for (int m = 0; m < spec_.num_metrics; ++m) ep.metric_sums[m] += sampler_.metrics_(m, i);
    lane.cost_discount *= config_.cost_gamma;
    // the host enforces the spec's time limit whatever the plugin reports
    const bool truncated = !r.terminated && (r.truncated || ep.length >= spec_.time_limit);
    const bool ended = r.terminated || truncated;
    const bool last = t + 1 == steps_;
    if (r.terminated || (truncated && !config_.truncation_bootstrap)) {
      out_.ends[k] = StepEnd::kTerminated;
    } else if (truncated || last) {
      // a time limit or the batch's end: bootstrap from V(s_T)
      out_.ends[k] = StepEnd::kTruncated;
      lane.bootstrap.emplace_back(k, NetworkInput(normalizer, sampler_.next_obs_.col(i).data()));
    }
    out_.fates[k] = r.terminated ? EpisodeFate::kTerminated
                    : truncated  ? EpisodeFate::kTimeLimit
                    : last       ? EpisodeFate::kBatchEnd
                                 : EpisodeFate::kRunning;
    if (ended) {
      lane.episodes.emplace_back(k, std::move(ep));
      ep = EpisodeRecord{};
      ep.metric_sums.assign(spec_.num_metrics, 0.0);
      lane.cost_discount = 1.0;
      if (!last) Reset(i);
    } else {
      sampler_.raw_obs_.col(i) = sampler_.next_obs_.col(i);
    }
  }

  // The instances' lists joined in (time step, instance) order: the episodes, the bootstrap
  // states as one matrix (in the order of out.bootstrap_steps), the episodes cut by the end.
  void Finish() {
    const auto by_time = [&](int64_t a, int64_t b) {
      return std::pair(a % steps_, a / steps_) < std::pair(b % steps_, b / steps_);
    };
    std::vector<std::pair<int64_t, EpisodeRecord>> episodes;
    std::vector<std::pair<int64_t, NetVector>> bootstrap;
    for (Lane& lane : lanes_) {
      episodes.insert(episodes.end(), lane.episodes.begin(), lane.episodes.end());
      for (auto& b : lane.bootstrap) bootstrap.push_back(std::move(b));
      if (lane.running.length > 0) out_.partial.push_back(lane.running);
    }
    std::sort(episodes.begin(), episodes.end(),
              [&](const auto& a, const auto& b) { return by_time(a.first, b.first); });
    std::sort(bootstrap.begin(), bootstrap.end(),
              [&](const auto& a, const auto& b) { return by_time(a.first, b.first); });
    for (const auto& [k, ep] : episodes) out_.episodes.push_back(ep);
    out_.bootstrap_obs.resize(input_rows_, static_cast<Eigen::Index>(bootstrap.size()));
    for (size_t j = 0; j < bootstrap.size(); ++j) {
      out_.bootstrap_steps.push_back(bootstrap[j].first);
      out_.bootstrap_obs.col(j) = bootstrap[j].second;
    }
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
  const int input_rows_;  // of a network input: obs_dim, or 1 for a state index
  std::vector<Lane> lanes_;
};

void Sampler::Collect(Policy<NetScalar>& policy, RunningNormalizer& normalizer, bool record_metrics, Rollout& out) {
  Batch(*this, policy, normalizer, record_metrics, out).Run();
}

}  // namespace srl::host
