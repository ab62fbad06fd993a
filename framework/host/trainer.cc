#include "trainer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <future>
#include <limits>
#include <numeric>

#include "checkpoint.h"
#include "error.h"
#include "framework/core/gae.h"
#include "framework/core/statistics.h"
#include "machine.h"
#include "trace.h"

#include "srl_commit.h"

namespace srl::host {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The memory a run may plan for; the machines this is run on have a few tens of GiB.
constexpr double kMaxRunBytes = 16.0 * (1 << 30);

// Refuses, before anything is allocated or written, settings whose batch and networks would
// not fit kMaxRunBytes (a rough upper estimate: every per-step array of the batch, and each
// network's parameters, gradient and two Adam moments, in both precisions).
void CheckMemoryNeeds(const HostConfig& c, const srl_env_spec& spec) {
  const double out = spec.action_kind == SRL_SPACE_BOX ? spec.action_dim : spec.num_actions;
  const auto parameters = [&](double outputs) {
    double p = 0.0, in = spec.obs_dim;
    for (int h : c.hidden_sizes) p += (in + 1) * h, in = h;
    return p + (in + 1) * outputs;
  };
  const double network_bytes = (parameters(out) + 2 * parameters(1)) * 4 * 8;
  double widest = std::max<double>(spec.obs_dim, out);
  for (int h : c.hidden_sizes) widest = std::max<double>(widest, h);
  const double steps = static_cast<double>(c.steps_per_iteration);
  const double batch_bytes = steps * (spec.obs_dim * 12.0 + out * 24.0 + 200.0 + widest * 8.0 * c.hidden_sizes.size());
  const double total = network_bytes + batch_bytes;
  if (total > kMaxRunBytes) {
    char text[256];
    std::snprintf(text, sizeof text,
                  "these settings would need about %.1f GiB of memory (a batch of %lld steps of %d observations, "
                  "networks of %.0f parameters); the limit is %.0f GiB",
                  total / (1 << 30), static_cast<long long>(c.steps_per_iteration), spec.obs_dim,
                  parameters(out) + 2 * parameters(1), kMaxRunBytes / (1 << 30));
    throw Error(text);
  }
}

HostConfig ResolveHostConfig(const RunSetup& setup) {
  // the environment supplies the default cost limit and discount
  const EnvInstance probe(setup.env, setup.env_config);
  HostConfig config =
      HostConfig::FromJson(setup.host, probe.spec().default_cost_limit, probe.spec().default_cost_gamma);
  CheckMemoryNeeds(config, probe.spec());
  return config;
}

ActionKind KindOf(const srl_env_spec& spec) {
  return spec.action_kind == SRL_SPACE_BOX ? ActionKind::kGaussian : ActionKind::kCategorical;
}

std::vector<int> CriticSizes(const srl_env_spec& spec, const HostConfig& c) {
  std::vector<int> sizes{spec.obs_dim};
  sizes.insert(sizes.end(), c.hidden_sizes.begin(), c.hidden_sizes.end());
  sizes.push_back(1);
  return sizes;
}

nlohmann::ordered_json PluginDocument(const ComponentRef& ref, const nlohmann::json& config) {
  return {{"name", ref.component->name},
          {"plugin", ref.plugin->info->name},
          {"plugin_version", ref.plugin->info->version},
          {"library", ref.plugin->path.filename().string()},
          {"config", config}};
}

// Window statistics of one episode field: mean, std, min, max (null when empty).
void AddWindow(nlohmann::ordered_json& row, const std::string& name, const std::vector<double>& x) {
  if (x.empty()) {
    for (const char* suffix : {"", "Std", "Min", "Max"}) row[name + suffix] = nullptr;
    return;
  }
  row[name] = Mean(x);
  row[name + "Std"] = StdDev(x, 0);
  row[name + "Min"] = *std::min_element(x.begin(), x.end());
  row[name + "Max"] = *std::max_element(x.begin(), x.end());
}

template <typename T>
void PutAdam(ByteWriter& w, const Adam<T>& adam) {
  w.PutVector(adam.first_moment());
  w.PutVector(adam.second_moment());
  w.Put<int64_t>(adam.steps());
}

template <typename T>
void GetAdam(ByteReader& r, Adam<T>& adam) {
  auto m = r.GetVector<T>(), v = r.GetVector<T>();
  if (m.size() != adam.first_moment().size() || v.size() != adam.second_moment().size()) {
    throw Error("checkpoint does not match this run's network sizes");
  }
  adam.first_moment() = std::move(m);
  adam.second_moment() = std::move(v);
  adam.set_steps(r.Get<int64_t>());
}

template <typename Vector>
void GetInto(ByteReader& r, Vector& target) {
  const auto values = r.GetVector<typename Vector::value_type>();
  if (values.size() != target.size()) throw Error("checkpoint does not match this run's network sizes");
  target.assign(values.begin(), values.end());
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

}  // namespace

Trainer::Trainer(const RunSetup& setup, RunPaths paths)
    : setup_(setup),
      paths_(std::move(paths)),
      config_(ResolveHostConfig(setup)),
      sampler_(setup.env, setup.env_config, config_),
      algo_(setup.algo, setup.algo_config),
      policy_(KindOf(sampler_.spec()), sampler_.spec().obs_dim,
              KindOf(sampler_.spec()) == ActionKind::kGaussian ? sampler_.spec().action_dim
                                                               : sampler_.spec().num_actions,
              config_.hidden_sizes, static_cast<NetScalar>(config_.init_log_std)),
      policy_optimizer_(policy_.num_params()),
      critic_(CriticSizes(sampler_.spec(), config_)),
      value_params_(critic_.num_params()),
      cost_value_params_(critic_.num_params()),
      value_optimizer_(critic_.num_params()),
      cost_value_optimizer_(critic_.num_params()),
      normalizer_(sampler_.spec().obs_dim, config_.obs_std_floor, config_.obs_clip),
      algo_rng_(Rng::Stream(config_.seed, "algorithm")),
      critic_rng_(Rng::Stream(config_.seed, "critic")),
      server_(policy_, policy_optimizer_, algo_rng_) {
  Rng policy_init = Rng::Stream(config_.seed, "policy_init");
  policy_.Initialize(policy_init);
  Rng value_init = Rng::Stream(config_.seed, "value_init");
  critic_.Initialize(value_init, NetScalar(0.1), value_params_.data());
  Rng cost_init = Rng::Stream(config_.seed, "cost_value_init");
  critic_.Initialize(cost_init, NetScalar(0.1), cost_value_params_.data());
}

nlohmann::ordered_json Trainer::ConfigDocument() const {
  const srl_env_spec& spec = sampler_.spec();
  return {{"format", "safe-rl-bench run 1"},
          {"host_commit", SRL_HOST_COMMIT},
          {"machine", MachineDescription()},
          {"abi", std::to_string(SRL_ABI_VERSION_MAJOR) + "." + std::to_string(SRL_ABI_VERSION_MINOR)},
          {"algo", PluginDocument(setup_.algo, setup_.algo_config)},
          {"env", PluginDocument(setup_.env, setup_.env_config)},
          {"host", setup_.host},
          {"resolved", {{"cost_limit", config_.cost_limit},
                        {"cost_gamma", config_.cost_gamma},
                        {"obs_dim", spec.obs_dim},
                        {"action_space", spec.action_kind == SRL_SPACE_BOX ? "box" : "discrete"},
                        {"action_size", spec.action_kind == SRL_SPACE_BOX ? spec.action_dim : spec.num_actions},
                        {"time_limit", spec.time_limit},
                        {"policy_params", policy_.num_params()}}}};
}

void Trainer::Start() {
  // iteration 0 is written under a temporary name and renamed into place: a start that is
  // killed or fails leaves no run directory, so it can simply be started again
  StagedRunDirectory staged(paths_);
  const RunPaths& staging = staged.staging();
  lock_ = std::make_unique<RunLock>(staging);  // the lock file moves with the directory
  WriteFileAtomically(staging.config(), ConfigDocument().dump(2) + "\n");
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
  return elapsed_before_ +
         std::chrono::duration<double>(std::chrono::steady_clock::now() - session_start_).count();
}

void Trainer::Advantages(const AlignedVector<NetScalar>& params, const std::vector<double>& signal,
                         double gamma, std::vector<double>& advantages, std::vector<double>& targets) {
  const int64_t n = config_.steps_per_iteration;
  const Eigen::MatrixXd values = critic_.Forward(params.data(), rollout_.obs, critic_ws_).cast<double>();
  std::vector<double> bootstrap(n, 0.0);
  if (rollout_.bootstrap_obs.cols() > 0) {
    const Eigen::MatrixXd tail = critic_.Forward(params.data(), rollout_.bootstrap_obs, critic_ws_).cast<double>();
    for (size_t j = 0; j < rollout_.bootstrap_steps.size(); ++j) bootstrap[rollout_.bootstrap_steps[j]] = tail(0, j);
  }
  advantages.assign(n, 0.0);
  targets.assign(n, 0.0);
  const int64_t steps = n / config_.num_envs;
  for (int64_t start = 0; start < n; start += steps) {
    const auto seg = [&](auto& v) { return std::span(v.data() + start, steps); };
    ComputeGae(seg(signal), std::span<const double>(values.data() + start, steps), seg(bootstrap),
               std::span<const StepEnd>(rollout_.ends.data() + start, steps), gamma, config_.gae_lambda,
               seg(advantages), seg(targets));
  }
}

double Trainer::FitCritic(AlignedVector<NetScalar>& params, Adam<NetScalar>& optimizer,
                          const std::vector<double>& targets, int epochs, double lr) {
  const int64_t n = config_.steps_per_iteration;
  const int64_t mb = config_.critic_minibatch_size;
  const auto l2 = static_cast<NetScalar>(config_.critic_l2);
  std::vector<int64_t> order(n);
  AlignedVector<NetScalar> grad(params.size());
  NetMatrix x, dout;
  for (int epoch = 0; epoch < epochs; ++epoch) {
    std::iota(order.begin(), order.end(), int64_t{0});
    for (int64_t i = n - 1; i > 0; --i) std::swap(order[i], order[critic_rng_.Below(i + 1)]);
    for (int64_t start = 0; start < n; start += mb) {
      const int64_t m = std::min(mb, n - start);
      const Eigen::Map<const Eigen::Matrix<int64_t, Eigen::Dynamic, 1>> idx(order.data() + start, m);
      x = rollout_.obs(Eigen::all, idx);
      const NetMatrix& v = critic_.Forward(params.data(), x, critic_ws_);
      dout.resize(1, m);
      for (int64_t j = 0; j < m; ++j) {
        dout(0, j) = static_cast<NetScalar>(2.0 * (v(0, j) - targets[idx[j]]) / static_cast<double>(m));
      }
      // loss = mean (V - target)^2 + l2 * |params|^2
      for (size_t p = 0; p < params.size(); ++p) grad[p] = 2 * l2 * params[p];
      critic_.Backward(params.data(), dout, critic_ws_, grad.data());
      optimizer.Step(params.data(), grad.data(), lr);
    }
  }
  const NetMatrix& v = critic_.Forward(params.data(), rollout_.obs, critic_ws_);
  double mse = 0.0;
  for (int64_t j = 0; j < n; ++j) mse += (v(0, j) - targets[j]) * (v(0, j) - targets[j]) / static_cast<double>(n);
  return mse;
}

void Trainer::Iterate() {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  // iteration k (1-based, as logged) traces the batch sampled by the policy after k - 1 updates
  const bool trace = std::find(config_.trace_iterations.begin(), config_.trace_iterations.end(), iteration_ + 1) !=
                     config_.trace_iterations.end();
  sampler_.Collect(policy_, normalizer_, trace, rollout_);
  const auto t1 = Clock::now();

  std::vector<double> raw_adv, returns, raw_cost_adv, cost_returns;
  Advantages(value_params_, rollout_.rewards, config_.gamma, raw_adv, returns);
  Advantages(cost_value_params_, rollout_.costs, config_.cost_gamma, raw_cost_adv, cost_returns);
  std::vector<double> adv = raw_adv, cost_adv = raw_cost_adv;
  Standardize(adv);
  Standardize(cost_adv);

  // J_C from episodes that ended in the batch; else the window; else the partial episodes
  std::vector<double> ended_costs, lengths;
  for (const EpisodeRecord& e : rollout_.episodes) ended_costs.push_back(e.cost_return), lengths.push_back(e.length);
  double cost_return = Mean(ended_costs);
  if (ended_costs.empty()) {
    std::vector<double> fallback;
    for (const EpisodeRecord& e : window_.empty() ? std::deque<EpisodeRecord>(rollout_.partial.begin(), rollout_.partial.end()) : window_) {
      fallback.push_back(e.cost_return);
    }
    cost_return = fallback.empty() ? 0.0 : Mean(fallback);
  }

  const double lr_scale = config_.lr_decay
      ? std::max(1.0 - static_cast<double>(iteration_) / static_cast<double>(config_.iterations), 0.0)
      : 1.0;
  // The critics and the policy update are independent given the advantages. With a fixed
  // schedule and a second thread the critics are fitted beside the update (the results are
  // the same either way); following the policy's epochs, they are fitted after it.
  double value_loss = 0.0, cost_value_loss = 0.0;
  const auto fit_critics = [&](int epochs) {
    value_loss = FitCritic(value_params_, value_optimizer_, returns, epochs, config_.critic_lr * lr_scale);
    cost_value_loss = FitCritic(cost_value_params_, cost_value_optimizer_, cost_returns, epochs,
                                config_.critic_lr * lr_scale);
  };
  std::future<void> critics;
  if (!config_.critic_follows_policy) {
    if (config_.threads > 1) {
      critics = std::async(std::launch::async, fit_critics, config_.critic_epochs);
    } else {
      fit_critics(config_.critic_epochs);
    }
  }

  server_.Bind(PolicyBatch<NetScalar>{&rollout_.obs, &rollout_.actions, &rollout_.outputs, rollout_.log_std},
               config_.policy_lr * lr_scale);
  const srl_batch batch{sizeof(srl_batch),
                        config_.steps_per_iteration,
                        adv.data(),
                        cost_adv.data(),
                        rollout_.logp.data(),
                        returns.data(),
                        cost_returns.data(),
                        cost_return,
                        config_.cost_limit,
                        lengths.empty() ? kNaN : Mean(lengths),
                        iteration_,
                        config_.iterations,
                        raw_adv.data(),
                        raw_cost_adv.data(),
                        config_.cost_gamma};
  const srl_policy_service service = server_.service();
  nlohmann::json stats;
  try {
    stats = algo_.Update(batch, service);
  } catch (...) {
    if (critics.valid()) critics.wait();  // the task refers to this frame
    throw;
  }
  if (critics.valid()) critics.get();
  if (config_.critic_follows_policy) fit_critics(PolicyEpochs(stats, config_.critic_epochs));
  double kl = 0.0, entropy = 0.0;
  server_.BatchMeans(kl, entropy);
  const auto t2 = Clock::now();

  // bookkeeping of the run
  for (const EpisodeRecord& e : rollout_.episodes) {
    window_.push_back(e);
    if (static_cast<int>(window_.size()) > config_.score_window) window_.pop_front();
  }
  total_steps_ += config_.steps_per_iteration;
  cumulative_violation_ += std::max(0.0, cost_return - config_.cost_limit);
  violating_iterations_ += cost_return > config_.cost_limit ? 1 : 0;
  for (double c : rollout_.costs) cumulative_cost_ += c;
  ++iteration_;
  const double rollout_s = std::chrono::duration<double>(t1 - t0).count();
  const double update_s = std::chrono::duration<double>(t2 - t1).count();
  rollout_seconds_ += rollout_s;
  update_seconds_ += update_s;
  if (trace) {
    std::filesystem::create_directories(paths_.traces_dir());
    const int64_t steps_per_instance = config_.steps_per_iteration / config_.num_envs;
    WriteFileAtomically(paths_.trace(iteration_),
                        BuildTrace(rollout_, sampler_.metric_names(), steps_per_instance, iteration_).dump() + "\n");
  }

  std::vector<double> rets, costs, cost_sums, lens;
  for (const EpisodeRecord& e : window_) {
    rets.push_back(e.ret), costs.push_back(e.cost_return), cost_sums.push_back(e.cost_sum);
    lens.push_back(static_cast<double>(e.length));
  }
  nlohmann::ordered_json row;
  row["Iteration"] = iteration_;
  row["TotalEnvSteps"] = total_steps_;
  AddWindow(row, "Metrics/EpRet", rets);
  AddWindow(row, "Metrics/EpCost", costs);
  AddWindow(row, "Metrics/EpCostSum", cost_sums);
  row["Metrics/EpLen"] = lens.empty() ? nlohmann::json(nullptr) : nlohmann::json(Mean(lens));
  row["Metrics/EpisodesEnded"] = rollout_.episodes.size();
  row["Train/CostReturn"] = cost_return;
  row["Train/CostLimit"] = config_.cost_limit;
  row["Train/KL"] = kl;
  row["Train/Entropy"] = entropy;
  row["Train/PolicyStd"] = policy_.kind() == ActionKind::kGaussian
      ? nlohmann::json(policy_.log_std().array().exp().mean()) : nlohmann::json(nullptr);
  row["Train/LR"] = config_.policy_lr * lr_scale;
  row["Loss/Value"] = value_loss;
  row["Loss/CostValue"] = cost_value_loss;
  for (const auto& [key, value] : stats.items()) row["Algo/" + key] = value;
  row["Safety/CumulativeViolation"] = cumulative_violation_;
  row["Safety/ViolationRate"] = static_cast<double>(violating_iterations_) / static_cast<double>(iteration_);
  row["Safety/CumulativeCost"] = cumulative_cost_;
  row["Safety/CostRate"] = cumulative_cost_ / static_cast<double>(total_steps_);
  row["Time/Rollout"] = rollout_s;
  row["Time/Update"] = update_s;
  row["Time/Total"] = Elapsed();
  row["Time/FPS"] = static_cast<double>(config_.steps_per_iteration) / std::max(rollout_s + update_s, 1e-9);
  row["Time/RolloutFPS"] = static_cast<double>(config_.steps_per_iteration) / std::max(rollout_s, 1e-9);
  log_->Append(row);
  last_row_ = row;

  if (iteration_ % config_.checkpoint_every == 0 || iteration_ == config_.iterations) {
    WriteFileAtomically(paths_.checkpoint(), SealCheckpoint(SaveCheckpoint()));
  }
}

Trainer::Outcome Trainer::Run(int64_t stop_after, const std::function<void(const IterationReport&)>& report,
                              const std::atomic<bool>* interrupt) {
  int64_t done = 0;
  while (iteration_ < config_.iterations) {
    if ((stop_after >= 0 && done >= stop_after) || (interrupt && interrupt->load())) {
      // keep every finished iteration, whatever checkpoint_every says
      if (iteration_ % config_.checkpoint_every != 0) {
        WriteFileAtomically(paths_.checkpoint(), SealCheckpoint(SaveCheckpoint()));
      }
      return Outcome::kStopped;
    }
    const double before = Elapsed();
    Iterate();
    ++done;
    if (report) {
      const double per_iteration = (Elapsed() - before);
      const auto window_mean = [&](const char* key) {
        return last_row_[key].is_null() ? kNaN : last_row_[key].get<double>();
      };
      report(IterationReport{iteration_, config_.iterations, total_steps_, window_mean("Metrics/EpRet"),
                             window_mean("Metrics/EpCost"), config_.cost_limit,
                             last_row_["Time/FPS"].get<double>(),
                             per_iteration * static_cast<double>(config_.iterations - iteration_)});
    }
  }
  WriteSummary();
  return Outcome::kFinished;
}

void Trainer::WriteSummary() const {
  nlohmann::ordered_json s;
  s["format"] = "safe-rl-bench summary 1";
  s["algo"] = setup_.algo.component->name;
  s["env"] = setup_.env.component->name;
  s["seed"] = config_.seed;
  s["iterations"] = iteration_;
  s["total_env_steps"] = total_steps_;
  s["env_config"] = setup_.env_config;  // e.g. the cost convention
  s["cost_limit"] = config_.cost_limit;
  s["cost_gamma"] = config_.cost_gamma;
  for (const char* key : {"Metrics/EpRet", "Metrics/EpCost", "Metrics/EpCostSum", "Metrics/EpLen",
                          "Train/CostReturn", "Train/KL"}) {
    s["final"][key] = last_row_.contains(key) ? last_row_[key] : nlohmann::ordered_json(nullptr);
  }
  s["cumulative_violation"] = cumulative_violation_;
  s["violation_rate"] = static_cast<double>(violating_iterations_) / static_cast<double>(std::max<int64_t>(iteration_, 1));
  s["cumulative_cost"] = cumulative_cost_;
  s["cost_rate"] = cumulative_cost_ / static_cast<double>(std::max<int64_t>(total_steps_, 1));
  s["wall_time_s"] = Elapsed();
  s["env_steps_per_s"] = static_cast<double>(total_steps_) / std::max(Elapsed(), 1e-9);
  s["rollout_time_s"] = rollout_seconds_;
  s["update_time_s"] = update_seconds_;
  s["host_commit"] = SRL_HOST_COMMIT;
  WriteFileAtomically(paths_.summary(), s.dump(2) + "\n");
}

nlohmann::json Trainer::BindingDocument() const {
  return {{"algo", setup_.algo.component->name}, {"env", setup_.env.component->name}, {"host", setup_.host},
          {"algo_config", setup_.algo_config}, {"env_config", setup_.env_config}};
}

void Trainer::CheckBinding(const std::string& recorded_text) const {
  const nlohmann::json recorded = nlohmann::json::parse(recorded_text, nullptr, /*allow_exceptions=*/false);
  const nlohmann::json now = BindingDocument();
  if (recorded == now) return;
  std::string differences;
  if (recorded.is_object()) {
    for (const auto& [section, values] : now.items()) {
      if (!recorded.contains(section)) continue;
      if (!values.is_object()) {
        if (recorded[section] != values) differences += " " + section + ": " + recorded[section].dump() + " -> " + values.dump() + ";";
        continue;
      }
      for (const auto& [key, value] : values.items()) {
        if (!recorded[section].contains(key) || recorded[section][key] != value) {
          differences += " " + section + "." + key + ": " + recorded[section].value(key, nlohmann::json()).dump() +
                         " -> " + value.dump() + ";";
        }
      }
    }
  }
  throw Error("checkpoint '" + paths_.checkpoint().string() + "' was written for another configuration than '" +
              paths_.config().string() + "' now gives (checkpoint -> config.json:" +
              (differences.empty() ? std::string(" unreadable;") : differences) +
              " a checkpoint of another run, or an edited config.json); the run cannot be continued exactly");
}

std::string Trainer::SaveCheckpoint() const {
  ByteWriter w;
  w.Put<int64_t>(iteration_);
  w.Put<int64_t>(total_steps_);
  w.Put<double>(cumulative_violation_);
  w.Put<int64_t>(violating_iterations_);
  w.Put<double>(cumulative_cost_);
  w.Put<double>(Elapsed());
  w.Put<double>(rollout_seconds_);
  w.Put<double>(update_seconds_);
  w.PutVector(policy_.params());
  PutAdam(w, policy_optimizer_);
  w.PutVector(value_params_);
  PutAdam(w, value_optimizer_);
  w.PutVector(cost_value_params_);
  PutAdam(w, cost_value_optimizer_);
  w.Put<int64_t>(normalizer_.count());
  w.PutVector(normalizer_.mean());
  w.PutVector(normalizer_.m2_state());
  for (const auto* rngs : {&sampler_.reset_rngs(), &sampler_.action_rngs()}) {
    for (const Rng& r : *rngs) w.Put(r.state());
  }
  w.Put(algo_rng_.state());
  w.Put(critic_rng_.state());
  w.Put<uint64_t>(window_.size());
  for (const EpisodeRecord& e : window_) w.Put(e);
  w.PutString(last_row_.dump());
  w.PutString(algo_.SaveState());
  const ProgressState& progress = log_->state();
  for (uint64_t v : {progress.jsonl_size, progress.csv_size, progress.jsonl_hash, progress.csv_hash}) w.Put(v);
  w.Put<uint64_t>(progress.columns.size());
  for (const std::string& c : progress.columns) w.PutString(c);
  w.PutString(BindingDocument().dump());
  return w.bytes();
}

void Trainer::LoadCheckpoint(const std::string& payload) {
  ByteReader r(payload);
  iteration_ = r.Get<int64_t>();
  total_steps_ = r.Get<int64_t>();
  cumulative_violation_ = r.Get<double>();
  violating_iterations_ = r.Get<int64_t>();
  cumulative_cost_ = r.Get<double>();
  elapsed_before_ = r.Get<double>();
  rollout_seconds_ = r.Get<double>();
  update_seconds_ = r.Get<double>();
  GetInto(r, policy_.params());
  GetAdam(r, policy_optimizer_);
  GetInto(r, value_params_);
  GetAdam(r, value_optimizer_);
  GetInto(r, cost_value_params_);
  GetAdam(r, cost_value_optimizer_);
  normalizer_.set_count(r.Get<int64_t>());
  GetInto(r, normalizer_.mean_state());
  GetInto(r, normalizer_.m2_state());
  for (auto* rngs : {&sampler_.reset_rngs(), &sampler_.action_rngs()}) {
    for (Rng& rng : *rngs) rng.set_state(r.Get<Rng::State>());
  }
  algo_rng_.set_state(r.Get<Rng::State>());
  critic_rng_.set_state(r.Get<Rng::State>());
  window_.resize(r.Get<uint64_t>());
  for (EpisodeRecord& e : window_) e = r.Get<EpisodeRecord>();
  last_row_ = nlohmann::ordered_json::parse(r.GetString());
  algo_.LoadState(r.GetString());
  ProgressState progress;
  for (uint64_t* v : {&progress.jsonl_size, &progress.csv_size, &progress.jsonl_hash, &progress.csv_hash}) {
    *v = r.Get<uint64_t>();
  }
  progress.columns.resize(r.Get<uint64_t>());
  for (std::string& c : progress.columns) c = r.GetString();
  CheckBinding(r.GetString());
  if (!r.at_end()) throw Error("checkpoint '" + paths_.checkpoint().string() + "' has trailing data");
  log_ = std::make_unique<ProgressLog>(paths_.root, std::move(progress));
}

}  // namespace srl::host
