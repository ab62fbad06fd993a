#include "check_command.h"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <vector>

#include "framework/core/adam.h"
#include "framework/core/policy.h"
#include "framework/core/statistics.h"
#include "framework/host/algo_instance.h"
#include "framework/host/child_process.h"
#include "framework/host/config_schema.h"
#include "framework/host/env_instance.h"
#include "framework/host/error.h"
#include "framework/host/fatal_signal.h"
#include "framework/host/network_precision.h"
#include "framework/host/plugin_registry.h"
#include "framework/host/policy_server.h"
#include "standard_output.h"

namespace srl::app {
namespace {

using host::Error;
using host::NetMatrix;
using host::NetScalar;
using host::NetVector;
using host::PolicyBatch;
using nlohmann::json;

// Runs checks, printing a PASS or FAIL line for each. A check returns "" when it passes,
// else the problem; an exception it throws is its problem. Each runs in a child process,
// so that a plugin that crashes or hangs fails that check alone, by the plugin call and
// signal, and the remaining checks still run.
class Report {
 public:
  void Check(const std::string& what, const std::function<std::string()>& check) {
    const host::ChildOutcome outcome = host::RunInChild(
        [&](int report_fd) {
          host::InstallFatalSignalReport(report_fd);  // a crash writes "error: <what struck>\n"
          const std::string problem = "problem: " + Problem(check);
          (void)!::write(report_fd, problem.data(), problem.size());
        },
        kTimeout);
    Print(what, Decode(outcome));
  }
  // For a check whose effects later checks need (loading the library, resolving a
  // configuration): run in this process.
  void CheckHere(const std::string& what, const std::function<std::string()>& check) { Print(what, Problem(check)); }
  int failures() const { return failures_; }

 private:
  static constexpr std::chrono::minutes kTimeout{5};

  static std::string Problem(const std::function<std::string()>& check) {
    try {
      return check();
    } catch (const std::exception& e) {
      return e.what();
    }
  }
  // The problem a child reported, or how it ended when it could not say.
  static std::string Decode(const host::ChildOutcome& outcome) {
    const std::string& report = outcome.report;
    if (outcome.Failure().empty() && report.rfind("problem: ", 0) == 0) return report.substr(9);
    if (outcome.timed_out) return "did not finish within " + std::to_string(kTimeout.count()) + " minutes";
    if (report.rfind("error: ", 0) == 0) return report.substr(7, report.find('\n') - 7);  // the crash report
    return outcome.Failure();
  }
  void Print(const std::string& what, const std::string& problem) {
    std::printf("%s  %s%s%s\n", problem.empty() ? "PASS" : "FAIL", what.c_str(), problem.empty() ? "" : ": ",
                problem.c_str());
    FlushOutput(stdout);  // before the next check's child copies the buffer
    failures_ += !problem.empty();
  }

  int failures_ = 0;
};

// Whether `call` fails with an Error (a refused call), rather than returning.
bool Refused(const std::function<void()>& call) {
  try {
    call();
  } catch (const Error&) {
    return true;
  }
  return false;
}

// ---- environments ---------------------------------------------------------------------

// One step as an environment reported it.
struct StepRecord {
  std::vector<double> obs, metrics;
  double reward, cost;
  int terminated, truncated;
  bool operator==(const StepRecord&) const = default;
};

// A random action within the spec's space, from `rng`.
std::vector<double> RandomAction(const srl_env_spec& s, Rng& rng) {
  std::vector<double> a(static_cast<size_t>(s.action_dim));
  for (int d = 0; d < s.action_dim; ++d) {
    a[d] = s.action_kind == SRL_SPACE_BOX ? rng.Uniform(s.action_low[d], s.action_high[d])
                                          : static_cast<double>(rng.Below(static_cast<uint64_t>(s.num_actions)));
  }
  return a;
}

// `steps` steps of random actions from reset seed 7, resetting (seed + 1) after each end.
std::vector<StepRecord> Rollout(host::EnvInstance& env, int64_t steps) {
  const srl_env_spec& s = env.spec();
  std::vector<double> obs(s.obs_dim), metrics(std::max(s.num_metrics, 1));
  Rng actions(11);
  uint64_t seed = 7;
  env.Reset(seed, obs);
  std::vector<StepRecord> out;
  for (int64_t t = 0; t < steps; ++t) {
    srl_step_result r{obs.data(), metrics.data(), 0.0, 0.0, 0, 0};
    env.Step(RandomAction(s, actions), r);
    out.push_back({obs, std::vector<double>(metrics.begin(), metrics.begin() + s.num_metrics), r.reward, r.cost,
                   r.terminated, r.truncated});
    if (r.terminated || r.truncated) env.Reset(++seed, obs);
  }
  return out;
}

void CheckEnvironment(Report& report, const host::ComponentRef& ref, const json& config) {
  const std::string name = std::string("environment '") + ref.component->name + "'";
  report.Check(name + ": creates with its defaults and a valid spec", [&] {
    host::EnvInstance env(ref, config);
    return std::string();
  });
  report.Check(name + ": creates and destroys 50 instances", [&] {
    for (int i = 0; i < 50; ++i) host::EnvInstance env(ref, config);
    return std::string();
  });
  report.Check(name + ": reset is seeded and restores the whole state", [&]() -> std::string {
    host::EnvInstance a(ref, config), b(ref, config);
    const int n = a.spec().obs_dim;
    std::vector<double> first(n), other(n), again(n);
    a.Reset(42, first);
    b.Reset(42, other);
    if (first != other) return "two instances reset with seed 42 observe different values";
    Rollout(a, 5);  // leaves a mid-episode
    a.Reset(42, again);
    if (again != first) return "a reset with seed 42 after some steps observes other values than the first";
    return "";
  });
  const int64_t steps = 600;
  report.Check(name + ": " + std::to_string(steps) + " random steps give finite outputs", [&] {
    host::EnvInstance env(ref, config);
    Rollout(env, steps);  // the instance refuses a non-finite value with an Error
    return std::string();
  });
  report.Check(name + ": two instances with one seed and one action sequence step identically", [&]() -> std::string {
    host::EnvInstance a(ref, config), b(ref, config);
    const std::vector<StepRecord> x = Rollout(a, steps), y = Rollout(b, steps);
    for (size_t t = 0; t < x.size(); ++t) {
      if (!(x[t] == y[t])) return "they differ at step " + std::to_string(t);
    }
    return "";
  });
  report.Check(name + ": terminated and truncated are never both set", [&]() -> std::string {
    host::EnvInstance env(ref, config);
    for (const StepRecord& r : Rollout(env, steps)) {
      if (r.terminated && r.truncated) return "a step reported both";
    }
    return "";
  });
  report.Check(name + ": a step after the episode ended is refused", [&]() -> std::string {
    host::EnvInstance env(ref, config);
    const srl_env_spec& s = env.spec();
    if (s.time_limit > 100000) return "";  // too long an episode to run out here
    std::vector<double> obs(s.obs_dim), metrics(std::max(s.num_metrics, 1));
    Rng actions(3);
    env.Reset(5, obs);
    srl_step_result r{obs.data(), metrics.data(), 0.0, 0.0, 0, 0};
    for (int64_t t = 0; t <= s.time_limit && !r.terminated && !r.truncated; ++t) env.Step(RandomAction(s, actions), r);
    if (!r.terminated && !r.truncated) return "no episode ended within time_limit steps";
    return Refused([&] { env.Step(RandomAction(s, actions), r); }) ? "" : "the step was accepted";
  });
  report.Check(name + ": non-finite and out-of-range actions are refused", [&]() -> std::string {
    host::EnvInstance env(ref, config);
    const srl_env_spec& s = env.spec();
    std::vector<double> obs(s.obs_dim), metrics(std::max(s.num_metrics, 1));
    srl_step_result r{obs.data(), metrics.data(), 0.0, 0.0, 0, 0};
    Rng actions(5);
    env.Reset(9, obs);
    std::vector<double> bad = RandomAction(s, actions);
    bad[0] = std::nan("");
    if (!Refused([&] { env.Step(bad, r); })) return "a NaN action was accepted";
    if (s.action_kind == SRL_SPACE_DISCRETE) {
      for (const double a : {static_cast<double>(s.num_actions), -1.0, 0.5}) {
        env.Reset(9, obs);
        if (!Refused([&] { env.Step(std::vector<double>{a}, r); })) {
          return "the discrete action " + std::to_string(a) + " was accepted";
        }
      }
    }
    return "";
  });
}

// ---- algorithms -----------------------------------------------------------------------

// A synthetic iteration for an algorithm: a small policy of the host's kind, its service,
// and a batch of random observations, sampled actions and random advantages. Two benches
// of one kind are equal in every bit.
class AlgorithmBench {
 public:
  static constexpr int kObs = 4, kSamples = 256;

  explicit AlgorithmBench(ActionKind kind)
      : policy_(kind, kObs, kind == ActionKind::kGaussian ? 2 : 3, {16}, static_cast<NetScalar>(-0.5)),
        optimizer_(policy_.num_params()),
        rng_(Rng::Stream(1, "algorithm")),
        server_(policy_, optimizer_, rng_) {
    Rng init = Rng::Stream(1, "policy_init");
    policy_.Initialize(init);
    Rng data(2);
    obs_.resize(kObs, kSamples);
    for (int j = 0; j < kSamples; ++j) {
      for (int i = 0; i < kObs; ++i) obs_(i, j) = static_cast<NetScalar>(data.Normal());
    }
    std::vector<Rng> streams;
    for (int j = 0; j < kSamples; ++j) streams.push_back(Rng::Stream(3, "action", static_cast<uint64_t>(j)));
    NetVector logp;
    policy_.Sample(obs_, streams, actions_, logp, outputs_);
    for (int j = 0; j < kSamples; ++j) {
      logp_.push_back(static_cast<double>(logp[j]));
      raw_.push_back(3.0 * data.Normal());
      raw_cost_.push_back(1.0 + data.Normal());
      returns_.push_back(data.Normal());
      cost_returns_.push_back(data.Normal());
    }
    advantages_ = raw_;
    cost_advantages_ = raw_cost_;
    Standardize(advantages_);
    Standardize(cost_advantages_);
  }

  // One update of `algo` on the batch as iteration `iteration`: its statistics, and theta after.
  std::pair<json, std::vector<double>> Update(host::AlgoInstance& algo, int64_t iteration) {
    server_.Bind(PolicyBatch<NetScalar>{&obs_, &actions_, &outputs_, policy_.log_std()}, 3e-4);
    const srl_batch batch{sizeof(srl_batch),
                          kSamples,
                          advantages_.data(),
                          cost_advantages_.data(),
                          logp_.data(),
                          returns_.data(),
                          cost_returns_.data(),
                          /*cost_return=*/5.0,
                          /*cost_limit=*/4.0,
                          /*mean_episode_length=*/50.0,
                          iteration,
                          /*num_iterations=*/10,
                          raw_.data(),
                          raw_cost_.data(),
                          /*cost_gamma=*/0.99,
                          /*gamma=*/0.99,
                          /*gae_lambda=*/0.95};
    json stats = algo.Update(batch, server_.service());
    const auto& theta = policy_.params();
    return {stats, std::vector<double>(theta.begin(), theta.end())};
  }

 private:
  Policy<NetScalar> policy_;
  Adam<NetScalar> optimizer_;
  Rng rng_;
  host::PolicyServer<NetScalar> server_;
  NetMatrix obs_, actions_, outputs_;
  std::vector<double> logp_, raw_, raw_cost_, returns_, cost_returns_, advantages_, cost_advantages_;
};

std::string NonFinite(const std::vector<double>& theta) {
  for (const double x : theta) {
    if (!std::isfinite(x)) return "the update left a non-finite parameter";
  }
  return "";
}

void CheckAlgorithm(Report& report, const host::ComponentRef& ref, const json& config) {
  const std::string name = std::string("algorithm '") + ref.component->name + "'";
  report.Check(name + ": creates and destroys 50 instances", [&] {
    for (int i = 0; i < 50; ++i) host::AlgoInstance algo(ref, config);
    return std::string();
  });
  for (const ActionKind kind : {ActionKind::kGaussian, ActionKind::kCategorical}) {
    const std::string space = kind == ActionKind::kGaussian ? " (Gaussian policy)" : " (categorical policy)";
    report.Check(name + ": updates a synthetic batch, returning numbers" + space, [&] {
      AlgorithmBench bench(kind);
      host::AlgoInstance algo(ref, config);
      return NonFinite(bench.Update(algo, 0).second);  // AlgoInstance refuses statistics that are not numbers
    });
    report.Check(name + ": two instances update identically" + space, [&]() -> std::string {
      AlgorithmBench x(kind), y(kind);
      host::AlgoInstance a(ref, config), b(ref, config);
      for (int64_t k = 0; k < 2; ++k) {
        if (x.Update(a, k) != y.Update(b, k)) return "they differ at update " + std::to_string(k + 1);
      }
      return "";
    });
    report.Check(name + ": continues identically after SaveState and LoadState" + space, [&]() -> std::string {
      AlgorithmBench x(kind), y(kind);
      host::AlgoInstance a(ref, config), warm_up(ref, config), b(ref, config);
      x.Update(a, 0);
      y.Update(warm_up, 0);  // y's policy and optimizer where x's are
      b.LoadState(a.SaveState());
      return x.Update(a, 1) == y.Update(b, 1) ? "" : "the reloaded instance's next update differs";
    });
  }
  report.Check(name + ": a corrupt state is refused", [&]() -> std::string {
    host::AlgoInstance algo(ref, config);
    return Refused([&] { algo.LoadState(std::string("\x01\xff not a state", 15)); }) ? "" : "it was loaded";
  });
}

}  // namespace

int RunCheck(const std::string& path, const json& config) {
  Report report;
  host::PluginRegistry registry;
  const host::LoadedPlugin* plugin = nullptr;
  report.CheckHere("descriptor: loads, ABI version, name, version, components, function table", [&] {
    plugin = &registry.Load(path);
    return std::string();
  });
  if (plugin == nullptr) return 1;
  for (uint32_t i = 0; i < plugin->info->num_components; ++i) {
    const host::ComponentRef ref{plugin, &plugin->info->components[i]};
    const bool env = plugin->info->kind == SRL_KIND_ENVIRONMENT;
    const std::string owner = std::string(env ? "environment '" : "algorithm '") + ref.component->name + "'";
    json resolved;
    report.CheckHere(owner + ": its schema parses and its defaults are valid", [&] {
      resolved = host::ResolveConfig(host::ParseSchema(ref.component->config_schema, owner), config, owner);
      return std::string();
    });
    if (resolved.is_null()) continue;
    if (env) {
      CheckEnvironment(report, ref, resolved);
    } else {
      CheckAlgorithm(report, ref, resolved);
    }
  }
  std::printf("%s: %d check%s failed\n", path.c_str(), report.failures(), report.failures() == 1 ? "" : "s");
  return report.failures() == 0 ? 0 : 1;
}

}  // namespace srl::app
