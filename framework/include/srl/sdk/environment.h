// Base class and C adapter for environment plugins. The adapter validates actions,
// refuses step() before reset(), and truncates episodes at the spec's time limit, so an
// environment implements only its dynamics.
#ifndef SRL_SDK_ENVIRONMENT_H_
#define SRL_SDK_ENVIRONMENT_H_

#include <cmath>
#include <memory>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "srl/abi/srl_env.h"
#include "srl/sdk/status.h"

namespace srl::sdk {

// What an environment observes and accepts (the C++ side of srl_env_spec).
struct EnvSpec {
  int obs_dim = 0;
  srl_space_kind action_kind = SRL_SPACE_DISCRETE;
  int action_dim = 1;
  int num_actions = 0;
  std::vector<double> action_low, action_high;  // Box only
  int time_limit = 1000;
  double default_cost_limit = 0.0;
  double default_cost_gamma = 0.99;
  std::vector<std::string> metric_names;
  std::string cost_label;  // what the cost measures (srl_env_spec::cost_label); empty: "default"
  srl_obs_kind obs_kind = SRL_OBS_VECTOR;
};

// The result of one step of the dynamics; the adapter adds truncation.
struct Transition {
  double reward = 0.0;
  double cost = 0.0;
  bool terminated = false;
};

class Environment {
 public:
  explicit Environment(EnvSpec spec) : spec_(std::move(spec)) {
    for (const std::string& name : spec_.metric_names) metric_ptrs_.push_back(name.c_str());
  }
  virtual ~Environment() = default;

  const EnvSpec& spec() const { return spec_; }

  // Starts an episode whose randomness comes from `seed`; writes obs_dim values.
  virtual void Reset(uint64_t seed, std::span<double> obs) = 0;
  // Advances one step with a validated action; writes obs and metrics.
  virtual Transition Step(std::span<const double> action, std::span<double> obs, std::span<double> metrics) = 0;
  // Draws the current state (the last reset or step, the final one of an episode included)
  // as width x height RGB pixels, rows top to bottom, into `rgb` (width * height * 3 bytes),
  // seen from `camera` ("" for the default view). An environment that can draw itself
  // overrides it; this one refuses.
  virtual void Render(int width, int height, const std::string& camera, std::span<uint8_t> rgb) {
    (void)width, (void)height, (void)camera, (void)rgb;
    throw Error(SRL_ERR_STATE, "this environment cannot render");
  }

  // C view of the spec, valid while this object lives.
  srl_env_spec CSpec() const {
    const bool box = spec_.action_kind == SRL_SPACE_BOX;
    return srl_env_spec{sizeof(srl_env_spec),
                        spec_.obs_dim,
                        spec_.action_kind,
                        box ? spec_.action_dim : 1,
                        box ? 0 : spec_.num_actions,
                        box ? spec_.action_low.data() : nullptr,
                        box ? spec_.action_high.data() : nullptr,
                        spec_.time_limit,
                        spec_.default_cost_limit,
                        spec_.default_cost_gamma,
                        static_cast<int32_t>(metric_ptrs_.size()),
                        metric_ptrs_.data(),
                        spec_.cost_label.empty() ? nullptr : spec_.cost_label.c_str(),
                        spec_.obs_kind};
  }

  // Steps taken in the current episode; -1 before the first reset.
  int episode_steps() const { return episode_steps_; }
  void set_episode_steps(int steps) { episode_steps_ = steps; }

 private:
  EnvSpec spec_;
  std::vector<const char*> metric_ptrs_;
  int episode_steps_ = -1;
};

// Makes the C function table for environments built by `Make(name, config)`.
template <std::unique_ptr<Environment> (*Make)(std::string_view, const nlohmann::json&)>
struct EnvAdapter {
  static srl_status Create(const char* name, const char* config_json, srl_env** out, srl_error* err) {
    return Guard(err, [&] {
      *out = nullptr;
      auto env = Make(name, nlohmann::json::parse(config_json));
      *out = reinterpret_cast<srl_env*>(env.release());
    });
  }
  static void Destroy(srl_env* env) { delete reinterpret_cast<Environment*>(env); }
  static srl_status Spec(const srl_env* env, srl_env_spec* out, srl_error* err) {
    return Guard(err, [&] { *out = reinterpret_cast<const Environment*>(env)->CSpec(); });
  }
  static srl_status Reset(srl_env* handle, uint64_t seed, double* obs, srl_error* err) {
    return Guard(err, [&] {
      auto* env = reinterpret_cast<Environment*>(handle);
      env->set_episode_steps(-1);  // a reset that throws leaves no episode to step
      env->Reset(seed, std::span<double>(obs, env->spec().obs_dim));
      env->set_episode_steps(0);
    });
  }
  static srl_status Step(srl_env* handle, const double* action, int32_t action_len, srl_step_result* out,
                         srl_error* err) {
    return Guard(err, [&] {
      auto* env = reinterpret_cast<Environment*>(handle);
      const EnvSpec& spec = env->spec();
      if (env->episode_steps() < 0) throw Error(SRL_ERR_STATE, "step() called before reset()");
      CheckAction(spec, action, action_len);
      Transition t;
      try {
        t = env->Step(std::span<const double>(action, action_len), std::span<double>(out->obs, spec.obs_dim),
                      std::span<double>(out->metrics, spec.metric_names.size()));
      } catch (...) {
        env->set_episode_steps(-1);  // a failed step ends the episode: reset before stepping again
        throw;
      }
      env->set_episode_steps(env->episode_steps() + 1);
      out->reward = t.reward;
      out->cost = t.cost;
      out->terminated = t.terminated;
      out->truncated = !t.terminated && env->episode_steps() >= spec.time_limit;
      // a finished episode must be reset before the next step
      if (out->terminated || out->truncated) env->set_episode_steps(-1);
    });
  }

  static srl_status Render(srl_env* handle, int32_t width, int32_t height, const char* camera, uint8_t* rgb,
                           srl_error* err) {
    return Guard(err, [&] {
      auto* env = reinterpret_cast<Environment*>(handle);
      if (width < 1 || height < 1 || width > 8192 || height > 8192) {
        throw Error(SRL_ERR_INVALID_ARGUMENT, "a frame of " + std::to_string(width) + " x " + std::to_string(height) +
                                                  " pixels is outside 1 to 8192 on a side");
      }
      env->Render(width, height, camera ? camera : "",
                  std::span<uint8_t>(rgb, static_cast<size_t>(width) * static_cast<size_t>(height) * 3));
    });
  }

  // Without a Render of its own the instance refuses render() with SRL_ERR_STATE.
  static constexpr srl_env_api kApi = {sizeof(srl_env_api), &Create, &Destroy, &Spec, &Reset, &Step, &Render};

 private:
  static void CheckAction(const EnvSpec& spec, const double* action, int32_t len) {
    const int expected = spec.action_kind == SRL_SPACE_BOX ? spec.action_dim : 1;
    if (len != expected) {
      throw Error(SRL_ERR_INVALID_ARGUMENT,
                  "action has " + std::to_string(len) + " values; this environment takes " + std::to_string(expected));
    }
    for (int i = 0; i < len; ++i) {
      if (!std::isfinite(action[i])) {
        throw Error(SRL_ERR_NUMERIC, "action[" + std::to_string(i) + "] is not finite");
      }
    }
    if (spec.action_kind == SRL_SPACE_DISCRETE) {
      const double a = action[0];
      if (a != std::floor(a) || a < 0 || a >= spec.num_actions) {
        throw Error(SRL_ERR_INVALID_ARGUMENT, "discrete action " + std::to_string(a) + " is not an integer in [0, " +
                                                  std::to_string(spec.num_actions) + ")");
      }
    }
  }
};

}  // namespace srl::sdk

#endif  // SRL_SDK_ENVIRONMENT_H_
