// What the host's guard on an environment call costs: one step of a bundled environment
// through EnvInstance (the call marked for the crash report, observations, metrics and
// action in fenced arrays, every value checked) against the same plugin's step called
// straight through its function table, with the same random actions.
#include <benchmark/benchmark.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bundled_plugins.h"
#include "framework/host/config_schema.h"
#include "framework/host/env_instance.h"
#include "framework/host/error.h"
#include "srl/sdk/rng.h"

namespace {

using srl::host::EnvInstance;

struct Env {
  srl::host::ComponentRef ref;
  nlohmann::json config;
};

Env Resolve(const std::string& name) {
  const srl::host::ComponentRef ref = srl::bench::BundledPlugins().Find(SRL_KIND_ENVIRONMENT, name);
  return {ref, srl::host::ResolveConfig(srl::host::ParseSchema(ref.component->config_schema, name),
                                        nlohmann::json::object(), name)};
}

// A uniform random action of the spec's space.
void RandomAction(const srl_env_spec& s, srl::Rng& rng, std::vector<double>& action) {
  for (int d = 0; d < s.action_dim; ++d) {
    action[d] = s.action_kind == SRL_SPACE_BOX ? rng.Uniform(s.action_low[d], s.action_high[d])
                                               : static_cast<double>(rng.Below(static_cast<uint64_t>(s.num_actions)));
  }
}

// Steps environment `name`, resetting at each episode's end, through
// the host's guarded call (kGuarded) or the plugin's own entry point.
template <bool kGuarded>
void StepLoop(benchmark::State& state, const std::string& name) {
  const Env env = Resolve(name);
  EnvInstance instance(env.ref, env.config);
  const srl_env_spec& s = instance.spec();
  srl_env* raw = nullptr;
  char message[256];
  srl_error err{message, sizeof(message)};
  const srl_env_api& api = *env.ref.env_api();
  if (api.create(env.ref.component->name, env.config.dump().c_str(), &raw, &err) != SRL_OK) {
    state.SkipWithError(message);
    return;
  }
  std::vector<double> obs(s.obs_dim), metrics(std::max(s.num_metrics, 1)), action(s.action_dim);
  srl::Rng rng(7);
  uint64_t episode = 0;
  const auto reset = [&] {
    if constexpr (kGuarded) {
      instance.Reset(episode++, obs);
    } else {
      api.reset(raw, episode++, obs.data(), &err);
    }
  };
  reset();
  for (auto _ : state) {
    RandomAction(s, rng, action);
    srl_step_result r{obs.data(), metrics.data(), 0.0, 0.0, 0, 0};
    if constexpr (kGuarded) {
      instance.Step(action, r);
    } else {
      api.step(raw, action.data(), s.action_dim, &r, &err);
    }
    benchmark::DoNotOptimize(r);
    if (r.terminated || r.truncated) reset();
  }
  api.destroy(raw);
  state.SetItemsProcessed(state.iterations());  // env steps
}

void BM_GuardedStep(benchmark::State& state, const char* env) { StepLoop<true>(state, env); }
void BM_DirectStep(benchmark::State& state, const char* env) { StepLoop<false>(state, env); }

BENCHMARK_CAPTURE(BM_DirectStep, hopper_speed, "hopper_speed");
BENCHMARK_CAPTURE(BM_GuardedStep, hopper_speed, "hopper_speed");
BENCHMARK_CAPTURE(BM_DirectStep, cartsafe, "cartsafe");
BENCHMARK_CAPTURE(BM_GuardedStep, cartsafe, "cartsafe");

}  // namespace
