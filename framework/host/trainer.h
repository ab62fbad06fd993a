// The training pipeline every algorithm runs through: sample, normalize, GAE for reward
// and cost, fit critics, the plugin's update through the policy service, log, checkpoint.
#ifndef SRL_HOST_TRAINER_H_
#define SRL_HOST_TRAINER_H_

#include <atomic>
#include <chrono>
#include <deque>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>

#include "algo_instance.h"
#include "critics.h"
#include "evaluation.h"
#include "framework/core/adam.h"
#include "framework/core/normalizer.h"
#include "framework/core/policy.h"
#include "host_config.h"
#include "plugin_registry.h"
#include "policy_server.h"
#include "progress_log.h"
#include "progress_row.h"
#include "run_counters.h"
#include "run_directory.h"
#include "run_files.h"
#include "run_setup.h"
#include "sampler.h"

namespace srl::host {

// What the progress display shows after each iteration.
struct IterationReport {
  int64_t iteration;   // completed iterations
  int64_t iterations;  // K
  int64_t total_steps;
  double ep_ret, ep_cost, cost_limit;  // window means (NaN before any episode ended)
  double steps_per_second;
  double eta_seconds;
};

class Trainer {
 public:
  // Builds environments, networks and the algorithm; writes nothing.
  Trainer(const RunSetup& setup, RunPaths paths);

  // Creates the run directory and writes config.json, or restores the last checkpoint.
  void Start();
  void Resume();

  enum class Outcome { kFinished, kStopped };
  // Runs the remaining iterations; stops early (resumable) after `stop_after` iterations
  // of this call (-1: never) or when `*interrupt` becomes true. Writes summary.json last.
  Outcome Run(int64_t stop_after, const std::function<void(const IterationReport&)>& report,
              const std::atomic<bool>* interrupt);

  // The progress row of the last iteration (empty before the first).
  const nlohmann::ordered_json& last_row() const { return last_row_; }

  // Reads `checkpoint` (the run's latest, or one it kept) into the networks, statistics and
  // counters, to use the trained policy: takes no lock and writes nothing, so the run may be
  // training meanwhile. Throws Error if the file is not a complete checkpoint of this run.
  void Inspect(const std::filesystem::path& checkpoint);
  int64_t iteration() const { return counters_.iteration; }
  const Policy<NetScalar>& policy() const { return policy_; }
  const RunningNormalizer& normalizer() const { return normalizer_; }
  const srl_env_spec& spec() const { return sampler_.spec(); }

  // Calls `archive(field)` for every field of the run's resumable state, in checkpoint
  // order: the one description that CheckpointSaver and CheckpointLoader both follow.
  // `progress` and `binding` are the progress files' record and the run's binding document,
  // which the caller takes from or gives to the progress log and the binding check.
  template <typename Archive>
  void TransferState(Archive& archive, ProgressState& progress, std::string& binding);

 private:
  // The steps of one iteration, in order.
  void Iterate();
  bool TracesIteration() const;
  // Reward and cost estimates of the batch just sampled.
  struct BatchEstimates {
    Estimates reward, cost;
    std::vector<double> advantages, cost_advantages;  // standardized, as the update sees them
  };
  // GAE of both critics on the batch, and the advantages standardized for the update.
  BatchEstimates Estimate();
  // J_C the update is given (cost_return): the mean cost return of the episodes that ended
  // in the batch, without any of the window; or of the window this batch's episodes join.
  // Without either, of the episodes the batch cut.
  double BatchCostReturn() const;
  // The algorithm's update and the critics' fit (beside it or after it, by the schedule).
  struct UpdateOutcome {
    nlohmann::json stats;
    Critics::Losses losses;
    double kl = 0.0, entropy = 0.0;
  };
  // The algorithm's update and the critics' fit, beside or after it (critic_schedule).
  UpdateOutcome Update(const BatchEstimates& estimates, double cost_return, double lr_scale);
  // traces/iteration-K.json of the batch just sampled.
  void WriteTrace() const;
  // Whether the iteration just completed is evaluated (every eval_every, and the last).
  bool EvaluatesIteration() const;
  // eval_episodes deterministic episodes of the current policy on the evaluation instance,
  // seeded by the stream ("evaluation_during_training", iteration).
  std::vector<EvalEpisode> Evaluate();
  // Writes the checkpoint every checkpoint_every iterations, after the last, and at every
  // iteration of keep_checkpoints (kept under its own name too).
  void CheckpointIfDue();
  // Syncs the progress rows, then writes the checkpoint that records them (and, with
  // `keep`, its copy for this iteration).
  void WriteCheckpoint(bool keep);

  std::string SaveCheckpoint();
  // Reads a checkpoint's payload into the run's state; `file` names it in errors. Returns
  // the progress files' record it holds.
  ProgressState RestoreState(const std::string& payload, const std::filesystem::path& file);
  void LoadCheckpoint(const std::string& payload);
  // What binds a checkpoint to its run: the components and resolved configurations.
  nlohmann::json BindingDocument() const;
  // Throws Error naming what differs when checkpoint `file`'s binding is not this run's. A
  // host key the checkpoint predates is no difference while it has its default.
  void CheckBinding(const std::string& recorded_text, const std::filesystem::path& file) const;
  // What config.json records of this run.
  RunConfigFile ConfigRecord() const;
  void WriteSummary() const;
  double Elapsed() const;

  RunSetup setup_;
  RunPaths paths_;
  HostConfig config_;
  Sampler sampler_;
  AlgoInstance algo_;
  Policy<NetScalar> policy_;
  Adam<NetScalar> policy_optimizer_;
  Critics critics_;
  RunningNormalizer normalizer_;
  Rng algo_rng_;
  PolicyServer<NetScalar> server_;
  std::unique_ptr<EnvInstance> eval_env_;  // only with eval_every > 0
  std::unique_ptr<RunLock> lock_;          // held from Start or Resume on
  std::unique_ptr<ProgressLog> log_;
  Rollout rollout_;
  RunCounters counters_;  // all in the checkpoint, with the networks, streams and last_row_
  nlohmann::ordered_json last_row_;
  std::chrono::steady_clock::time_point session_start_;
};

template <typename Archive>
void Trainer::TransferState(Archive& a, ProgressState& progress, std::string& binding) {
  a(counters_.iteration);
  a(counters_.total_steps);
  a(counters_.cumulative_violation);
  a(counters_.violating_iterations);
  a(counters_.cumulative_cost);
  a(counters_.elapsed_before);
  a(counters_.rollout_seconds);
  a(counters_.update_seconds);
  a(policy_.params());
  a(policy_optimizer_);
  a(critics_.value_params());
  a(critics_.value_optimizer());
  a(critics_.cost_value_params());
  a(critics_.cost_value_optimizer());
  a(normalizer_);
  for (Rng& rng : sampler_.reset_rngs()) a(rng);
  for (Rng& rng : sampler_.action_rngs()) a(rng);
  a(algo_rng_);
  a(critics_.minibatch_rng());
  a(counters_.window);
  a(last_row_);
  a(algo_);
  a(progress);
  a(binding);
}

}  // namespace srl::host

#endif  // SRL_HOST_TRAINER_H_
