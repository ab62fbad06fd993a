// What the MuJoCo environment tests share: building a robot's environment from a resolved
// configuration, resetting and stepping it into plain vectors, deterministic actions, and
// the C adapter over the family's components as plugin.cc registers them.
#ifndef SRL_TESTS_ENVS_LOCOMOTION_FIXTURE_H_
#define SRL_TESTS_ENVS_LOCOMOTION_FIXTURE_H_

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "env_adapter_fixture.h"
#include "envs/mujoco/circle_task.h"
#include "envs/mujoco/locomotion.h"
#include "envs/mujoco/robot.h"

namespace srl::mujoco_testing {

using nlohmann::json;
using srl::mujoco::CircleTask;
using srl::mujoco::CircleTasks;
using srl::mujoco::Locomotion;
using srl::mujoco::Robot;
using srl::mujoco::Robots;

inline const Robot& RobotNamed(std::string_view name) {
  for (const Robot& robot : Robots()) {
    if (robot.name == name) return robot;
  }
  throw std::invalid_argument("no robot " + std::string(name));
}

// A configuration as the host resolves it (every key of Locomotion::kSchema present).
inline json Config(std::string_view cost = "focops", const json& model_file = nullptr, int time_limit = 1000) {
  return {{"cost", cost}, {"model_file", model_file}, {"time_limit", time_limit}};
}

inline std::unique_ptr<Locomotion> MakeEnv(std::string_view robot, const json& config = Config()) {
  return std::make_unique<Locomotion>(RobotNamed(robot), config);
}

struct StepOut {
  srl::sdk::Transition t;
  std::vector<double> obs, metrics;
};

inline std::vector<double> ResetEnv(Locomotion& env, uint64_t seed) {
  std::vector<double> obs(env.spec().obs_dim, std::numeric_limits<double>::quiet_NaN());
  env.Reset(seed, obs);
  return obs;
}

inline StepOut StepEnv(Locomotion& env, const std::vector<double>& action) {
  StepOut o;
  o.obs.assign(env.spec().obs_dim, std::numeric_limits<double>::quiet_NaN());
  o.metrics.assign(env.spec().metric_names.size(), std::numeric_limits<double>::quiet_NaN());
  o.t = env.Step(action, o.obs, o.metrics);
  return o;
}

inline std::vector<double> Zeros(const Locomotion& env) { return std::vector<double>(env.spec().action_dim, 0.0); }

// A deterministic, non-trivial action in the control range.
inline std::vector<double> Wave(const Locomotion& env, int step) {
  std::vector<double> a(env.spec().action_dim);
  for (size_t i = 0; i < a.size(); ++i) {
    a[i] = env.spec().action_high[i] * std::sin(0.37 * step + 1.3 * static_cast<double>(i));
  }
  return a;
}

inline double SumSq(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x * x;
  return s;
}

inline ::testing::AssertionResult Contains(std::string_view text, std::string_view part) {
  if (text.find(part) != std::string_view::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "\"" << text << "\" does not contain \"" << part << "\"";
}

// ---------------------------------------------------------------------------------------
// The C adapter over a factory of the six robots' speed and circle tasks, as plugin.cc
// registers them
// ---------------------------------------------------------------------------------------

inline std::unique_ptr<srl::sdk::Environment> MakeComponent(std::string_view name, const json& config) {
  for (const Robot& robot : Robots()) {
    if (std::string(robot.name) + "_speed" == name) {
      return srl::envs_testing::Remember(std::make_unique<Locomotion>(robot, config));
    }
    for (const CircleTask& circle : CircleTasks()) {
      if (circle.robot == robot.name && std::string(robot.name) + "_circle" == name) {
        return srl::envs_testing::Remember(std::make_unique<Locomotion>(robot, config, &circle));
      }
    }
  }
  throw srl::sdk::Error(SRL_ERR_INVALID_ARGUMENT, "no environment '" + std::string(name) + "'");
}

inline const srl_env_api& Api() { return srl::sdk::EnvAdapter<&MakeComponent>::kApi; }

class LocomotionAdapter : public srl::envs_testing::AdapterFixture<&Api, Locomotion> {
 protected:
  srl_status StepA(const std::vector<double>& action) {
    return StepN(action.data(), static_cast<int32_t>(action.size()));
  }
};

}  // namespace srl::mujoco_testing

#endif  // SRL_TESTS_ENVS_LOCOMOTION_FIXTURE_H_
