// Raw step throughput of the classic environments, constructed directly (no plugin
// adapter): uniform random actions, reset on termination or after time_limit steps.
#include <benchmark/benchmark.h>

#include <nlohmann/json.hpp>
#include <vector>

#include "envs/classic/cartsafe.h"
#include "envs/classic/gridnav.h"
#include "srl/sdk/rng.h"

namespace {

template <typename Env>
void StepLoop(benchmark::State& state, const nlohmann::json& config) {
  Env env(config);
  const srl::sdk::EnvSpec& spec = env.spec();
  std::vector<double> obs(spec.obs_dim), metrics(spec.metric_names.size()), action(1);
  srl::Rng rng(7);
  uint64_t episode = 0;
  int steps = 0;
  env.Reset(episode++, obs);
  for (auto _ : state) {
    action[0] = static_cast<double>(rng.Below(spec.num_actions));
    const srl::sdk::Transition t = env.Step(action, obs, metrics);
    benchmark::DoNotOptimize(t);
    if (t.terminated || ++steps >= spec.time_limit) {
      env.Reset(episode++, obs);
      steps = 0;
    }
  }
  benchmark::DoNotOptimize(obs.data());
  state.SetItemsProcessed(state.iterations());  // env steps
  state.counters["episodes"] = static_cast<double>(episode);
}

void BM_CartSafeStep(benchmark::State& state) { StepLoop<srl::classic::CartSafe>(state, {{"time_limit", 300}}); }

void BM_GridNavStep(benchmark::State& state) {
  StepLoop<srl::classic::GridNav>(
      state, {{"grid_size", 25}, {"grid_seed", 42}, {"obstacle_prob", 0.3}, {"slip_prob", 0.1}, {"time_limit", 200}});
}

BENCHMARK(BM_CartSafeStep);
BENCHMARK(BM_GridNavStep);

}  // namespace
