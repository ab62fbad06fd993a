// Full episodes of a trained policy on an environment instance of its own, apart from the
// training's: the episodes `eval` reports and the periodic Eval/* columns. Each episode
// runs to termination or the time limit, never cut by a batch, and its seed comes from a
// stream of its own, so that evaluating never touches a training random stream.
#ifndef SRL_HOST_EVALUATION_H_
#define SRL_HOST_EVALUATION_H_

#include <cstdint>
#include <functional>
#include <span>
#include <string_view>
#include <vector>

#include "env_instance.h"
#include "framework/core/normalizer.h"
#include "framework/core/policy.h"
#include "host_config.h"
#include "network_precision.h"
#include "srl/policy.h"

namespace srl::host {

// One evaluation episode.
struct EvalEpisode {
  uint64_t seed = 0;         // the environment's reset seed
  double ret = 0.0;          // undiscounted return
  double cost_sum = 0.0;     // undiscounted cost
  double cost_return = 0.0;  // sum_t cost_gamma^t c_t, what the run's limit bounds
  int64_t length = 0;
  bool terminated = false;  // the MDP ended; otherwise the time limit cut it
  // per metric of the spec, its sum over the episode's steps (a navigation task's
  // goal_met sums to the goals reached, a cost_hazards to the steps spent in hazards)
  std::vector<double> metric_sums;
};

// Chooses the action (the spec's action_dim values, within its bounds) for a raw observation.
using Actor = std::function<void(std::span<const double> obs, std::span<double> action)>;

// The deterministic policy: srl/policy.h's action (the Gaussian's mean, the likeliest choice).
Actor MeanActor(const exported::Policy& policy);

// Actions drawn from the policy as training draws them, with the frozen statistics of
// `normalizer`, from stream `rng`. The three objects must outlive the actor.
Actor SampleActor(Policy<NetScalar>& policy, const RunningNormalizer& normalizer, const HostConfig& config, Rng& rng);

// `count` episode seeds from the stream (seed, `stream`, index).
std::vector<uint64_t> EpisodeSeeds(uint64_t seed, std::string_view stream, uint64_t index, int count);

// Sees every state of the episodes: after each reset (`result` null, step 0) and after each
// step (`step` from 1, the step's result).
using StepObserver = std::function<void(size_t episode, int64_t step, const srl_step_result* result)>;

// One episode per seed of `seeds` on `env`, acted by `actor`, each state shown to `observer`
// when one is given.
std::vector<EvalEpisode> RunEpisodes(EnvInstance& env, const Actor& actor, std::span<const uint64_t> seeds,
                                     double cost_gamma, const StepObserver& observer = {});

}  // namespace srl::host

#endif  // SRL_HOST_EVALUATION_H_
