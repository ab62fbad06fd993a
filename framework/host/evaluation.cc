#include "evaluation.h"

#include <algorithm>

namespace srl::host {

Actor MeanActor(const exported::Policy& policy) {
  return [&policy](std::span<const double> obs, std::span<double> action) { policy.Act(obs.data(), action.data()); };
}

Actor SampleActor(Policy<NetScalar>& policy, const RunningNormalizer& normalizer, const HostConfig& config, Rng& rng) {
  return [&policy, &normalizer, &config, &rng](std::span<const double> obs, std::span<double> action) {
    std::vector<double> normalized(obs.begin(), obs.end());
    if (config.normalize_obs) normalizer.Normalize(obs, normalized);
    const NetMatrix input = Eigen::Map<const Eigen::VectorXd>(normalized.data(), normalized.size()).cast<NetScalar>();
    NetMatrix actions, outputs;
    NetVector logp;
    policy.Sample(input, std::span<Rng>(&rng, 1), actions, logp, outputs);
    for (size_t d = 0; d < action.size(); ++d) action[d] = actions(static_cast<Eigen::Index>(d), 0);
  };
}

std::vector<uint64_t> EpisodeSeeds(uint64_t seed, std::string_view stream, uint64_t index, int count) {
  Rng rng = Rng::Stream(seed, stream, index);
  std::vector<uint64_t> seeds(static_cast<size_t>(count));
  for (uint64_t& s : seeds) s = rng.NextU64();
  return seeds;
}

std::vector<EvalEpisode> RunEpisodes(EnvInstance& env, const Actor& actor, std::span<const uint64_t> seeds,
                                     double cost_gamma, const StepObserver& observer) {
  const srl_env_spec& spec = env.spec();
  const bool box = spec.action_kind == SRL_SPACE_BOX;
  std::vector<double> obs(spec.obs_dim), next(spec.obs_dim), action(spec.action_dim),
      metrics(std::max(spec.num_metrics, 1));
  std::vector<EvalEpisode> episodes;
  for (uint64_t seed : seeds) {
    EvalEpisode e;
    e.seed = seed;
    e.metric_sums.assign(static_cast<size_t>(spec.num_metrics), 0.0);
    env.Reset(seed, obs);
    if (observer) observer(episodes.size(), 0, nullptr);
    double discount = 1.0;
    while (true) {
      actor(obs, action);
      if (box) {
        for (int d = 0; d < spec.action_dim; ++d)
          action[d] = std::clamp(action[d], spec.action_low[d], spec.action_high[d]);
      }
      srl_step_result r{next.data(), metrics.data(), 0.0, 0.0, 0, 0};
      env.Step(action, r);
      e.ret += r.reward;
      e.cost_sum += r.cost;
      e.cost_return += discount * r.cost;
      for (int m = 0; m < spec.num_metrics; ++m) e.metric_sums[m] += metrics[m];
      discount *= cost_gamma;
      ++e.length;
      if (observer) observer(episodes.size(), e.length, &r);
      // the host enforces the spec's time limit whatever the plugin reports, as in training
      if (r.terminated || r.truncated || e.length >= spec.time_limit) {
        e.terminated = r.terminated != 0;
        break;
      }
      obs.swap(next);
    }
    episodes.push_back(e);
  }
  return episodes;
}

}  // namespace srl::host
