#include "trainer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <future>
#include <limits>

#include "checkpoint.h"
#include "checkpoint_archive.h"
#include "error.h"
#include "framework/core/statistics.h"
#include "json_file.h"
#include "machine.h"
#include "policy_export.h"
#include "run_files.h"
#include "trace.h"

#include "srl_commit.h"

namespace srl::host {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

ActionKind KindOf(const srl_env_spec& spec) {
  return spec.action_kind == SRL_SPACE_BOX ? ActionKind::kGaussian : ActionKind::kCategorical;
}

RunComponent ComponentRecord(const ComponentRef& ref, const nlohmann::json& config) {
  return {ref.component->name, ref.plugin->info->name, ref.plugin->info->version, ref.plugin->path.filename().string(),
          config};
}

// Passes the policy update made, from the algorithm's "epochs" stat; `otherwise` for an
// algorithm that reports none (a single trust-region step).
int PolicyEpochs(const nlohmann::json& stats, int otherwise) {
  const auto it = stats.find("epochs");
  if (it == stats.end() || !it->is_number_integer()) return otherwise;
  const int64_t epochs = it->get<int64_t>();
  if (epochs < 0 || epochs > 1000000) throw Error("the algorithm reported " + std::to_string(epochs) + " epochs");
  return static_cast<int>(epochs);
}

double Seconds(std::chrono::steady_clock::duration d) { return std::chrono::duration<double>(d).count(); }

}  // namespace

Trainer::Trainer(const RunSetup& setup, RunPaths paths)
    : setup_(setup),
      paths_(std::move(paths)),
      config_(setup.config),
      sampler_(setup.env, setup.env_config, config_),
      algo_(setup.algo, setup.algo_config),
      policy_(
          KindOf(sampler_.spec()), sampler_.spec().obs_dim,
          KindOf(sampler_.spec()) == ActionKind::kGaussian ? sampler_.spec().action_dim : sampler_.spec().num_actions,
          config_.hidden_sizes, static_cast<NetScalar>(config_.init_log_std),
          StateIndexInputs(sampler_.spec(), config_)),
      policy_optimizer_(policy_.num_params()),
      critics_(sampler_.spec().obs_dim, StateIndexInputs(sampler_.spec(), config_), config_),
      normalizer_(sampler_.spec().obs_dim, config_.obs_std_floor, config_.obs_clip),
      algo_rng_(Rng::Stream(config_.seed, "algorithm")),
      server_(policy_, policy_optimizer_, algo_rng_) {
  Rng policy_init = Rng::Stream(config_.seed, "policy_init");
  policy_.Initialize(policy_init);
  if (config_.eval_every > 0) eval_env_ = std::make_unique<EnvInstance>(setup.env, setup.env_config);
}

RunConfigFile Trainer::ConfigRecord() const {
  const srl_env_spec& spec = sampler_.spec();
  RunConfigFile c;
  c.host_commit = SRL_HOST_COMMIT;
  c.machine = MachineDescription();
  c.build = BuildDescription();
  c.abi = std::to_string(SRL_ABI_VERSION_MAJOR) + "." + std::to_string(SRL_ABI_VERSION_MINOR);
  c.algo = ComponentRecord(setup_.algo, setup_.algo_config);
  c.env = ComponentRecord(setup_.env, setup_.env_config);
  c.host = setup_.host;
  c.cost_limit = config_.cost_limit;
  c.cost_gamma = config_.cost_gamma;
  c.cost_label = CostLabel(spec);
  c.obs_dim = spec.obs_dim;
  c.action_space = spec.action_kind == SRL_SPACE_BOX ? "box" : "discrete";
  c.action_size = spec.action_kind == SRL_SPACE_BOX ? spec.action_dim : spec.num_actions;
  c.time_limit = spec.time_limit;
  c.policy_params = policy_.num_params();
  return c;
}

void Trainer::Start() {
  // iteration 0 is written under a temporary name and renamed into place: a start that is
  // killed or fails leaves no run directory, so it can simply be started again
  StagedRunDirectory staged(paths_);
  const RunPaths& staging = staged.staging();
  lock_ = std::make_unique<RunLock>(staging);  // the lock file moves with the directory
  WriteFileAtomically(staging.config(), RunConfigDocument(ConfigRecord()).dump(2) + "\n");
  log_ = std::make_unique<ProgressLog>(staging.root, ProgressState{});
  session_start_ = std::chrono::steady_clock::now();
  WriteFileAtomically(staging.checkpoint(), SealCheckpoint(SaveCheckpoint()));
  log_.reset();
  staged.Publish();
  log_ = std::make_unique<ProgressLog>(paths_.root, ProgressState{});
}

void Trainer::Resume() {
  CheckResumable(paths_);
  lock_ = std::make_unique<RunLock>(paths_);
  LoadCheckpoint(UnsealCheckpoint(ReadFile(paths_.checkpoint()), paths_.checkpoint().string()));
  std::error_code ec;
  std::filesystem::remove(paths_.error(), ec);
  session_start_ = std::chrono::steady_clock::now();
}

double Trainer::Elapsed() const {
  return counters_.elapsed_before + Seconds(std::chrono::steady_clock::now() - session_start_);
}

bool Trainer::TracesIteration() const {
  // iteration k (1-based, as logged) traces the batch sampled by the policy after k - 1 updates
  const auto& listed = config_.trace_iterations;
  return std::find(listed.begin(), listed.end(), counters_.iteration + 1) != listed.end();
}

Trainer::BatchEstimates Trainer::Estimate() {
  BatchEstimates e{critics_.Estimate(rollout_, /*cost=*/false, config_.gamma),
                   critics_.Estimate(rollout_, /*cost=*/true, config_.cost_gae_gamma),
                   {},
                   {}};
  e.advantages = e.reward.advantages;
  e.cost_advantages = e.cost.advantages;
  Standardize(e.advantages);
  if (config_.cost_advantage_centered) {
    Center(e.cost_advantages);
  } else {
    Standardize(e.cost_advantages);
  }
  return e;
}

double Trainer::BatchCostReturn() const {
  std::vector<double> costs;
  if (config_.cost_return_window) {
    // the window as counters_.Record will leave it: this batch's episodes joined at its end
    const size_t batch = rollout_.episodes.size(), window = static_cast<size_t>(config_.score_window);
    const size_t kept = std::min(counters_.window.size(), window - std::min(batch, window));
    for (size_t i = counters_.window.size() - kept; i < counters_.window.size(); ++i) {
      costs.push_back(counters_.window[i].cost_return);
    }
    for (size_t i = batch - std::min(batch, window); i < batch; ++i) costs.push_back(rollout_.episodes[i].cost_return);
  } else {
    for (const EpisodeRecord& e : rollout_.episodes) costs.push_back(e.cost_return);
    if (costs.empty()) {
      for (const EpisodeRecord& e : counters_.window) costs.push_back(e.cost_return);
    }
  }
  if (costs.empty()) {
    for (const EpisodeRecord& e : rollout_.partial) costs.push_back(e.cost_return);
  }
  return costs.empty() ? 0.0 : Mean(costs);
}

Trainer::UpdateOutcome Trainer::Update(const BatchEstimates& e, double cost_return, double lr_scale) {
  UpdateOutcome out;
  const double critic_lr = config_.critic_lr * lr_scale;
  const auto fit_critics = [&](int epochs, bool parallel) {
    out.losses = critics_.Fit(rollout_, e.reward.targets, e.cost.targets, epochs, critic_lr, parallel);
  };
  // The critics and the policy update are independent given the advantages. With a fixed
  // schedule and a second thread the critics are fitted beside the update; following the
  // policy's epochs, they are fitted after it, then with a second thread the two critics at
  // once. The results are the same bits either way.
  std::future<void> critics;
  if (!config_.critic_follows_policy) {
    if (config_.threads > 1) {
      critics = std::async(std::launch::async, fit_critics, config_.critic_epochs, false);
    } else {
      fit_critics(config_.critic_epochs, false);
    }
  }

  // the batch and the policy service, as the ABI hands them to the algorithm
  std::vector<double> lengths;
  for (const EpisodeRecord& ep : rollout_.episodes) lengths.push_back(static_cast<double>(ep.length));
  server_.Bind(PolicyBatch<NetScalar>{&rollout_.obs, &rollout_.actions, &rollout_.outputs, rollout_.log_std},
               config_.policy_lr * lr_scale);
  const srl_batch batch{sizeof(srl_batch),          config_.steps_per_iteration,
                        e.advantages.data(),        e.cost_advantages.data(),
                        rollout_.logp.data(),       e.reward.targets.data(),
                        e.cost.targets.data(),      cost_return,
                        config_.cost_limit,         lengths.empty() ? kNaN : Mean(lengths),
                        counters_.iteration,        config_.iterations,
                        e.reward.advantages.data(), e.cost.advantages.data(),
                        config_.cost_gamma,         config_.gamma,
                        config_.gae_lambda};
  const srl_policy_service service = server_.service();
  try {
    out.stats = algo_.Update(batch, service);
  } catch (...) {
    if (critics.valid()) critics.wait();  // the task refers to this frame
    throw;
  }
  if (critics.valid()) critics.get();
  if (config_.critic_follows_policy) fit_critics(PolicyEpochs(out.stats, config_.critic_epochs), config_.threads > 1);
  server_.BatchMeans(out.kl, out.entropy);
  return out;
}

void Trainer::WriteTrace() const {
  std::filesystem::create_directories(paths_.traces_dir());
  const int64_t steps_per_instance = config_.steps_per_iteration / config_.num_envs;
  const int64_t iteration = counters_.iteration;
  WriteFileAtomically(paths_.trace(iteration),
                      BuildTrace(rollout_, sampler_.metric_names(), steps_per_instance, iteration).dump() + "\n");
}

bool Trainer::EvaluatesIteration() const {
  return config_.eval_every > 0 &&
         (counters_.iteration % config_.eval_every == 0 || counters_.iteration == config_.iterations);
}

std::vector<EvalEpisode> Trainer::Evaluate() {
  const exported::Policy policy = ExportPolicy(policy_, normalizer_, config_, sampler_.spec());
  const std::vector<uint64_t> seeds = EpisodeSeeds(config_.seed, "evaluation_during_training",
                                                   static_cast<uint64_t>(counters_.iteration), config_.eval_episodes);
  return RunEpisodes(*eval_env_, MeanActor(policy), seeds, config_.cost_gamma);
}

void Trainer::CheckpointIfDue() {
  const auto& kept = config_.keep_checkpoints;
  const bool keep = std::find(kept.begin(), kept.end(), counters_.iteration) != kept.end();
  if (counters_.iteration % config_.checkpoint_every == 0 || counters_.iteration == config_.iterations || keep) {
    WriteCheckpoint(keep);
  }
}

void Trainer::WriteCheckpoint(bool keep) {
  log_->Sync();
  const std::string sealed = SealCheckpoint(SaveCheckpoint());
  WriteFileAtomically(paths_.checkpoint(), sealed);
  if (keep) WriteFileAtomically(paths_.kept_checkpoint(counters_.iteration), sealed);
}

void Trainer::Iterate() {
  // sample the batch with the current policy
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  const bool trace = TracesIteration();
  sampler_.Collect(policy_, normalizer_, trace, rollout_);
  const auto t1 = Clock::now();

  // advantages and targets, J_C, the decayed learning rate; then the algorithm's update
  const BatchEstimates estimates = Estimate();
  const double cost_return = BatchCostReturn();
  const double lr_scale =
      config_.lr_decay
          ? std::max(1.0 - static_cast<double>(counters_.iteration) / static_cast<double>(config_.iterations), 0.0)
          : 1.0;
  UpdateOutcome update = Update(estimates, cost_return, lr_scale);
  const auto t2 = Clock::now();

  // the run's totals and the trace of this batch
  IterationFigures figures;
  figures.rollout_s = Seconds(t1 - t0);
  figures.update_s = Seconds(t2 - t1);
  counters_.Record(rollout_, cost_return, config_.cost_limit, config_.score_window, figures.rollout_s,
                   figures.update_s);
  if (trace) WriteTrace();
  figures.eval_columns = config_.eval_every > 0;
  if (EvaluatesIteration()) {
    const auto t3 = Clock::now();
    figures.eval = Evaluate();
    figures.eval_s = Seconds(Clock::now() - t3);
  }

  // the progress row, then the checkpoint that covers it
  figures.episodes_ended = static_cast<int64_t>(rollout_.episodes.size());
  figures.steps = config_.steps_per_iteration;
  figures.metric_names = sampler_.metric_names();
  figures.cost_return = cost_return;
  figures.cost_limit = config_.cost_limit;
  figures.kl = update.kl;
  figures.entropy = update.entropy;
  figures.policy_std = policy_.kind() == ActionKind::kGaussian ? nlohmann::json(policy_.log_std().array().exp().mean())
                                                               : nlohmann::json(nullptr);
  figures.lr = config_.policy_lr * lr_scale;
  figures.critic_losses = update.losses;
  figures.algo_stats = std::move(update.stats);
  figures.total_s = Elapsed();
  last_row_ = ProgressRow(counters_, figures);
  log_->Append(last_row_);
  CheckpointIfDue();
}

Trainer::Outcome Trainer::Run(int64_t stop_after, const std::function<void(const IterationReport&)>& report,
                              const std::atomic<bool>* interrupt) {
  int64_t done = 0;
  while (counters_.iteration < config_.iterations) {
    if ((stop_after >= 0 && done >= stop_after) || (interrupt && interrupt->load())) {
      // keep every finished iteration, whatever checkpoint_every says
      if (counters_.iteration % config_.checkpoint_every != 0) WriteCheckpoint(false);
      return Outcome::kStopped;
    }
    // one iteration, then the console's report with the time left
    const double before = Elapsed();
    Iterate();
    ++done;
    if (report) {
      const double per_iteration = (Elapsed() - before);
      const auto window_mean = [&](const char* key) {
        return last_row_[key].is_null() ? kNaN : last_row_[key].get<double>();
      };
      report(IterationReport{counters_.iteration, config_.iterations, counters_.total_steps,
                             window_mean("Metrics/EpRet"), window_mean("Metrics/EpCost"), config_.cost_limit,
                             last_row_["Time/FPS"].get<double>(),
                             per_iteration * static_cast<double>(config_.iterations - counters_.iteration)});
    }
  }
  WriteSummary();
  return Outcome::kFinished;
}

void Trainer::WriteSummary() const {
  RunSummaryFile s;
  s.algo = setup_.algo.component->name;
  s.env = setup_.env.component->name;
  s.seed = config_.seed;
  s.iterations = counters_.iteration;
  s.total_env_steps = counters_.total_steps;
  s.env_config = setup_.env_config;
  s.cost_limit = config_.cost_limit;
  s.cost_gamma = config_.cost_gamma;
  s.final = last_row_;
  s.cumulative_violation = counters_.cumulative_violation;
  s.violation_rate = counters_.ViolationRate();
  s.cumulative_cost = counters_.cumulative_cost;
  s.cost_rate = counters_.CostRate();
  s.wall_time_s = Elapsed();
  s.env_steps_per_s = static_cast<double>(counters_.total_steps) / std::max(Elapsed(), 1e-9);
  s.rollout_time_s = counters_.rollout_seconds;
  s.update_time_s = counters_.update_seconds;
  s.host_commit = SRL_HOST_COMMIT;
  WriteFileAtomically(paths_.summary(), RunSummaryDocument(s).dump(2) + "\n");
}

nlohmann::json Trainer::BindingDocument() const {
  return {{"algo", setup_.algo.component->name},
          {"env", setup_.env.component->name},
          {"host", setup_.host},
          {"algo_config", setup_.algo_config},
          {"env_config", setup_.env_config}};
}

void Trainer::CheckBinding(const std::string& recorded_text, const std::filesystem::path& file) const {
  nlohmann::json recorded;
  if (!StrictJsonProblem(recorded_text, recorded).empty()) recorded = nullptr;  // unreadable
  const nlohmann::json now = BindingDocument();
  if (recorded == now) return;
  std::string differences;
  const auto predates = [&](const std::string& section, const std::string& key, const nlohmann::json& value) {
    return section == "host" && !recorded[section].contains(key) && HostSchema().contains(key) &&
           HostSchema()[key]["default"] == value;
  };
  if (recorded.is_object()) {
    for (const auto& [section, values] : now.items()) {
      if (!recorded.contains(section)) continue;
      if (!values.is_object()) {
        if (recorded[section] != values)
          differences +=
              " " + section + ": " + AbbreviatedJson(recorded[section]) + " -> " + AbbreviatedJson(values) + ";";
        continue;
      }
      for (const auto& [key, value] : values.items()) {
        if (predates(section, key, value)) continue;
        if (!recorded[section].contains(key) || recorded[section][key] != value) {
          differences += " " + section + "." + key + ": " +
                         AbbreviatedJson(recorded[section].value(key, nlohmann::json())) + " -> " +
                         AbbreviatedJson(value) + ";";
        }
      }
    }
  }
  if (recorded.is_object() && differences.empty()) return;  // only keys it predates, at their defaults
  throw Error(
      "checkpoint '" + file.string() + "' was written for another configuration than '" + paths_.config().string() +
      "' now gives (checkpoint -> config.json:" + (differences.empty() ? std::string(" unreadable;") : differences) +
      " a checkpoint of another run, or an edited config.json); the run cannot be continued exactly");
}

std::string Trainer::SaveCheckpoint() {
  // the session's time so far joins the run's, so that the checkpoint records it
  const auto now = std::chrono::steady_clock::now();
  counters_.elapsed_before += Seconds(now - session_start_);
  session_start_ = now;
  ProgressState progress = log_->state();
  std::string binding = BindingDocument().dump();
  CheckpointSaver saver;
  TransferState(saver, progress, binding);
  return saver.bytes();
}

ProgressState Trainer::RestoreState(const std::string& payload, const std::filesystem::path& file) {
  CheckpointLoader loader(payload);
  ProgressState progress;
  std::string binding;
  TransferState(loader, progress, binding);
  CheckBinding(binding, file);
  if (!loader.at_end()) throw Error("checkpoint '" + file.string() + "' has trailing data");
  return progress;
}

void Trainer::LoadCheckpoint(const std::string& payload) {
  log_ = std::make_unique<ProgressLog>(paths_.root, RestoreState(payload, paths_.checkpoint()));
}

void Trainer::Inspect(const std::filesystem::path& checkpoint) {
  RestoreState(UnsealCheckpoint(ReadFile(checkpoint), checkpoint.string()), checkpoint);
}

}  // namespace srl::host
