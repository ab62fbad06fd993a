// Collects one iteration's batch: V environment instances, each reset at the start of the
// iteration and run for N/V steps on worker threads, observations normalized by the
// running statistics: in lockstep with policy inference batched across instances, or
// (normalizer_update per_batch) each instance on its own for the whole batch.
#ifndef SRL_HOST_SAMPLER_H_
#define SRL_HOST_SAMPLER_H_

#include <memory>
#include <vector>

#include "env_instance.h"
#include "framework/core/gae.h"
#include "framework/core/normalizer.h"
#include "framework/core/policy.h"
#include "host_config.h"
#include "network_precision.h"
#include "thread_pool.h"

namespace srl::host {

// One finished episode.
struct EpisodeRecord {
  double ret = 0.0;          // undiscounted return
  double cost_return = 0.0;  // sum_t cost_gamma^t c_t
  double cost_sum = 0.0;     // undiscounted cost
  int64_t length = 0;
  std::vector<double> metric_sums;  // per metric of the spec, its sum over the episode's steps
};

// How a step's episode went on after it.
enum class EpisodeFate : uint8_t { kRunning, kTerminated, kTimeLimit, kBatchEnd };

// A batch, sample index i = env * (N / V) + t, so each instance's steps are contiguous.
struct Rollout {
  NetMatrix obs;      // obs_dim x N, normalized as the policy saw them; 1 x N state indices with StateIndexInputs
  NetMatrix actions;  // action_dim x N, as sampled (before clipping to bounds)
  NetMatrix outputs;  // distribution outputs at sampling time
  NetVector log_std;  // Gaussian log-std at sampling time
  std::vector<double> logp, rewards, costs;
  std::vector<StepEnd> ends;
  std::vector<EpisodeFate> fates;
  Eigen::MatrixXd metrics;               // num_metrics x N, the env's per-step metrics; only when recorded
  NetMatrix bootstrap_obs;               // s_T of each kTruncated step as the networks take it, in order
  std::vector<int64_t> bootstrap_steps;  // the sample each column of bootstrap_obs belongs to
  std::vector<EpisodeRecord> episodes;   // episodes that ended inside the batch
  std::vector<EpisodeRecord> partial;    // episodes cut by the batch's end
};

// True when the networks take state indices instead of observation vectors: the
// environment declares one-hot observations (obs_kind, ABI 1.5), they reach the networks
// unnormalized (normalize_obs false) and embedding_lookup is on. The batch then holds one
// row, the index of each observation's 1, and the networks' first layer is a lookup.
bool StateIndexInputs(const srl_env_spec& spec, const HostConfig& config);

class Sampler {
 public:
  Sampler(const ComponentRef& env, const nlohmann::json& env_config, const HostConfig& config);

  const srl_env_spec& spec() const { return envs_.front()->spec(); }

  // Runs the policy for one batch, folding every observation acted on into `normalizer`;
  // keeps the env's per-step metrics in out.metrics when `record_metrics`.
  void Collect(Policy<NetScalar>& policy, RunningNormalizer& normalizer, bool record_metrics, Rollout& out);
  std::vector<std::string> metric_names() const { return envs_.front()->metric_names(); }

  // Per-instance random streams (episode seeds, action noise), for checkpoints.
  std::vector<Rng>& reset_rngs() { return reset_rngs_; }
  std::vector<Rng>& action_rngs() { return action_rngs_; }
  const std::vector<Rng>& reset_rngs() const { return reset_rngs_; }
  const std::vector<Rng>& action_rngs() const { return action_rngs_; }

 private:
  class Batch;  // one Collect call (sampler.cc)

  const HostConfig& config_;
  std::vector<std::unique_ptr<EnvInstance>> envs_;
  std::vector<Rng> reset_rngs_, action_rngs_;
  bool state_indices_ = false;  // StateIndexInputs
  ThreadPool pool_;
  // per-instance policy copies of the independent schedule (normalizer_update per_batch)
  std::vector<Policy<NetScalar>> policies_;
  // per-instance step buffers, allocated once
  Eigen::MatrixXd raw_obs_, next_obs_, metrics_, env_actions_;
  std::vector<srl_step_result> results_;
};

}  // namespace srl::host

#endif  // SRL_HOST_SAMPLER_H_
