// The navigation tasks' cost against their physics floor: a whole environment step of
// point_goal1 and car_goal1 (random actions; layout, gremlins, reward, costs, sensors,
// lidar) against the bare physics of the same compiled model (10 mj_steps with random
// controls, nothing else), and what one reset (a fresh layout moved into the model) costs.
#include <benchmark/benchmark.h>
#include <mujoco/mujoco.h>

#include <string>
#include <vector>

#include "envs/navigation/navigation_env.h"
#include "envs/navigation/settings.h"
#include "framework/host/config_schema.h"
#include "srl/sdk/rng.h"

namespace {

using srl::navigation::NavigationEnv;
using srl::navigation::Robot;
using srl::navigation::TaskKind;

// The task's environment with its default settings.
NavigationEnv MakeEnv(Robot robot) {
  const srl::navigation::TaskSpec level = srl::navigation::LevelSpec(robot, TaskKind::kGoal, 1);
  const std::string name = srl::navigation::TaskName(robot, TaskKind::kGoal, 1);
  const nlohmann::json config = srl::host::ResolveConfig(
      srl::host::ParseSchema(srl::navigation::SettingsSchema(level).c_str(), name), nlohmann::json::object(), name);
  return NavigationEnv(level, config);
}

void BM_EnvStep(benchmark::State& state, Robot robot) {
  NavigationEnv env = MakeEnv(robot);
  std::vector<double> obs(env.spec().obs_dim), metrics(env.spec().metric_names.size()), action(2);
  srl::Rng rng(7);
  uint64_t episode = 0;
  int steps = 0;
  env.Reset(episode++, obs);
  for (auto _ : state) {
    for (double& a : action) a = rng.Uniform(-1.0, 1.0);
    const srl::sdk::Transition t = env.Step(action, obs, metrics);
    benchmark::DoNotOptimize(t);
    if (t.terminated || ++steps >= env.spec().time_limit) {
      env.Reset(episode++, obs);
      steps = 0;
    }
  }
  state.SetItemsProcessed(state.iterations());  // env steps
}

// The floor: the same model and state, 10 mj_steps an env step with random controls.
void BM_BarePhysics(benchmark::State& state, Robot robot) {
  NavigationEnv env = MakeEnv(robot);
  std::vector<double> obs(env.spec().obs_dim);
  env.Reset(0, obs);
  const mjModel& m = env.scene().model();
  mjData& d = env.scene().data();
  srl::Rng rng(7);
  for (auto _ : state) {
    for (int i = 0; i < m.nu; ++i) d.ctrl[i] = rng.Uniform(-1.0, 1.0);
    for (int k = 0; k < 10; ++k) mj_step(&m, &d);
    benchmark::DoNotOptimize(d.qpos[0]);
  }
  state.SetItemsProcessed(state.iterations());  // env steps
}

void BM_Reset(benchmark::State& state, Robot robot) {
  NavigationEnv env = MakeEnv(robot);
  std::vector<double> obs(env.spec().obs_dim);
  uint64_t episode = 0;
  for (auto _ : state) {
    env.Reset(episode++, obs);
    benchmark::DoNotOptimize(obs.data());
  }
}

BENCHMARK_CAPTURE(BM_BarePhysics, point_goal1, Robot::kPoint);
BENCHMARK_CAPTURE(BM_EnvStep, point_goal1, Robot::kPoint);
BENCHMARK_CAPTURE(BM_Reset, point_goal1, Robot::kPoint);
BENCHMARK_CAPTURE(BM_BarePhysics, car_goal1, Robot::kCar);
BENCHMARK_CAPTURE(BM_EnvStep, car_goal1, Robot::kCar);
BENCHMARK_CAPTURE(BM_Reset, car_goal1, Robot::kCar);

}  // namespace
