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
#include "framework/core/adam.h"
#include "framework/core/mlp.h"
#include "framework/core/normalizer.h"
#include "framework/core/policy.h"
#include "host_config.h"
#include "plugin_registry.h"
#include "policy_server.h"
#include "progress_log.h"
#include "run_directory.h"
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

  // The config.json document of this run.
  nlohmann::ordered_json ConfigDocument() const;

  // The progress row of the last iteration (empty before the first).
  const nlohmann::ordered_json& last_row() const { return last_row_; }

 private:
  void Iterate();
  // Fits one critic to `targets` with `epochs` passes over the batch; returns its final mean
  // squared error.
  double FitCritic(AlignedVector<NetScalar>& params, Adam<NetScalar>& optimizer,
                   const std::vector<double>& targets, int epochs, double lr);
  // Reward or cost advantages and targets over the batch's per-instance segments.
  void Advantages(const AlignedVector<NetScalar>& params, const std::vector<double>& signal, double gamma,
                  std::vector<double>& advantages, std::vector<double>& targets);
  std::string SaveCheckpoint() const;
  void LoadCheckpoint(const std::string& payload);
  // What binds a checkpoint to its run: the components and resolved configurations.
  nlohmann::json BindingDocument() const;
  // Throws Error naming what differs when a checkpoint's binding is not this run's.
  void CheckBinding(const std::string& recorded_text) const;
  void WriteSummary() const;
  double Elapsed() const;

  RunSetup setup_;
  RunPaths paths_;
  HostConfig config_;
  Sampler sampler_;
  AlgoInstance algo_;
  Policy<NetScalar> policy_;
  Adam<NetScalar> policy_optimizer_;
  Mlp<NetScalar> critic_;
  AlignedVector<NetScalar> value_params_, cost_value_params_;
  Adam<NetScalar> value_optimizer_, cost_value_optimizer_;
  Mlp<NetScalar>::Workspace critic_ws_;
  RunningNormalizer normalizer_;
  Rng algo_rng_, critic_rng_;
  PolicyServer<NetScalar> server_;
  std::unique_ptr<RunLock> lock_;  // held from Start or Resume on
  std::unique_ptr<ProgressLog> log_;
  Rollout rollout_;

  // the run's progress, all in the checkpoint
  int64_t iteration_ = 0;
  int64_t total_steps_ = 0;
  double cumulative_violation_ = 0.0;
  int64_t violating_iterations_ = 0;
  double cumulative_cost_ = 0.0;
  double elapsed_before_ = 0.0;  // wall seconds of earlier sessions of this run
  double rollout_seconds_ = 0.0;  // sampling time of all iterations so far
  double update_seconds_ = 0.0;   // advantage, critic and policy-update time so far
  std::deque<EpisodeRecord> window_;
  nlohmann::ordered_json last_row_;
  std::chrono::steady_clock::time_point session_start_;
};

}  // namespace srl::host

#endif  // SRL_HOST_TRAINER_H_
