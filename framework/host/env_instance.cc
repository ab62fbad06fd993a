#include "env_instance.h"

#include <cmath>
#include <cstddef>
#include <set>
#include <string_view>

#include "abi_enum.h"
#include "error.h"
#include "framework/core/finite.h"
#include "plain_name.h"

namespace srl::host {

EnvInstance::EnvInstance(const ComponentRef& ref, const nlohmann::json& config)
    : env_(ref.env_api(), "environment", ref.component->name, config) {
  env_.Check("spec", env_.api().spec(env_.handle(), &spec_, env_.err()));
  CheckEnvSpec(spec_, ref.component->name);
}

void CheckEnvSpec(const srl_env_spec& s, const std::string& name) {
  const auto invalid = [&](const std::string& what) {
    return Error("environment '" + name + "' reports an invalid spec: " + what);
  };
  if (s.obs_dim <= 0) throw invalid("obs_dim " + std::to_string(s.obs_dim) + " is not positive");
  if (s.time_limit <= 0) throw invalid("time_limit " + std::to_string(s.time_limit) + " is not positive");
  const uint32_t action_kind = RawEnumValue(s.action_kind);
  if (action_kind == SRL_SPACE_BOX) {
    if (s.action_dim <= 0) throw invalid("action_dim " + std::to_string(s.action_dim) + " is not positive");
    if (s.action_low == nullptr || s.action_high == nullptr) throw invalid("a Box space without action bounds");
    for (int32_t i = 0; i < s.action_dim; ++i) {
      const double low = s.action_low[i], high = s.action_high[i];
      if (!std::isfinite(low) || !std::isfinite(high) || !(low < high)) {
        throw invalid("action bounds [" + std::to_string(low) + ", " + std::to_string(high) + "] of dimension " +
                      std::to_string(i) + " are not finite with low < high");
      }
    }
  } else if (action_kind == SRL_SPACE_DISCRETE) {
    if (s.num_actions <= 0 || s.action_dim != 1) {
      throw invalid("a Discrete space needs num_actions > 0 (got " + std::to_string(s.num_actions) +
                    ") and action_dim 1 (got " + std::to_string(s.action_dim) + ")");
    }
  } else {
    throw invalid("action_kind " + std::to_string(static_cast<int32_t>(action_kind)) + " is neither Box nor Discrete");
  }
  if (!std::isfinite(s.default_cost_limit)) throw invalid("default_cost_limit is not finite");
  if (!(s.default_cost_gamma >= 0.0 && s.default_cost_gamma <= 1.0)) {
    throw invalid("default_cost_gamma " + std::to_string(s.default_cost_gamma) + " is outside [0, 1]");
  }
  if (s.num_metrics < 0) throw invalid("num_metrics " + std::to_string(s.num_metrics) + " is negative");
  if (s.num_metrics > 0 && s.metric_names == nullptr) throw invalid("metric_names is NULL");
  std::set<std::string_view> seen;
  for (int32_t i = 0; i < s.num_metrics; ++i) {
    const std::string where = "metric_names[" + std::to_string(i) + "]";
    if (s.metric_names[i] == nullptr) throw invalid(where + " is NULL");
    // the names become progress columns (Metrics/<name>) of a CSV file
    if (!IsPlainName(s.metric_names[i])) throw invalid(where + " '" + s.metric_names[i] + "' " + kPlainNameRule);
    if (!seen.insert(s.metric_names[i]).second) throw invalid(where + " '" + s.metric_names[i] + "' is repeated");
  }
  const std::string label = CostLabel(s);
  if (!IsPlainName(label)) throw invalid("cost_label '" + label + "' " + kPlainNameRule);
  if (s.struct_size >= offsetof(srl_env_spec, obs_kind) + sizeof(s.obs_kind)) {
    const int32_t kind = s.obs_kind;
    if (kind != SRL_OBS_VECTOR && kind != SRL_OBS_ONE_HOT) {
      throw invalid("obs_kind " + std::to_string(kind) + " is neither SRL_OBS_VECTOR nor SRL_OBS_ONE_HOT");
    }
  }
}

bool OneHotObservations(const srl_env_spec& spec) {
  return spec.struct_size >= offsetof(srl_env_spec, obs_kind) + sizeof(spec.obs_kind) &&
         spec.obs_kind == SRL_OBS_ONE_HOT;
}

std::string CostLabel(const srl_env_spec& spec) {
  const bool present = spec.struct_size >= offsetof(srl_env_spec, cost_label) + sizeof(spec.cost_label);
  return present && spec.cost_label != nullptr ? spec.cost_label : "default";
}

std::vector<std::string> EnvInstance::metric_names() const {
  return std::vector<std::string>(spec_.metric_names, spec_.metric_names + spec_.num_metrics);
}

void EnvInstance::CheckFinite(const char* what, std::span<const double> values) const {
  if (const auto i = FirstNonFinite(values)) {
    throw Error(env_.Describe() + " returned a non-finite " + what + " (element " + std::to_string(*i) + " is " +
                std::to_string(values[*i]) + ")");
  }
}

void EnvInstance::CheckObservation(std::span<const double> obs) const {
  CheckFinite("observation", obs);
  if (!OneHotObservations(spec_)) return;
  size_t ones = 0;
  for (size_t i = 0; i < obs.size(); ++i) {
    if (obs[i] == 1.0) {
      ++ones;
    } else if (obs[i] != 0.0) {
      throw Error(env_.Describe() + " declares one-hot observations but returned " + std::to_string(obs[i]) +
                  " at element " + std::to_string(i));
    }
  }
  if (ones != 1) {
    throw Error(env_.Describe() + " declares one-hot observations but returned one with " + std::to_string(ones) +
                " ones");
  }
}

void EnvInstance::Reset(uint64_t seed, std::span<double> obs) {
  env_.Check("reset", env_.api().reset(env_.handle(), seed, obs.data(), env_.err()));
  CheckObservation(obs);
}

void EnvInstance::Step(std::span<const double> action, srl_step_result& result) {
  env_.Check("step",
             env_.api().step(env_.handle(), action.data(), static_cast<int32_t>(action.size()), &result, env_.err()));
  CheckObservation(std::span<const double>(result.obs, spec_.obs_dim));
  CheckFinite("reward", std::span<const double>(&result.reward, 1));
  CheckFinite("cost", std::span<const double>(&result.cost, 1));
  CheckFinite("metric", std::span<const double>(result.metrics, spec_.num_metrics));
}

void EnvInstance::Render(int width, int height, const std::string& camera, std::span<uint8_t> rgb) {
  const srl_env_api& api = env_.api();
  // an older plugin's table ends before the field
  const bool present = api.struct_size >= offsetof(srl_env_api, render) + sizeof(api.render) && api.render != nullptr;
  if (!present) throw Error(env_.Describe() + " cannot render: its plugin has no render entry point (ABI 1.4)");
  if (rgb.size() != static_cast<size_t>(width) * static_cast<size_t>(height) * 3) {
    throw Error("a frame buffer of " + std::to_string(rgb.size()) + " bytes for " + std::to_string(width) + " x " +
                std::to_string(height) + " pixels");
  }
  env_.Check("render", api.render(env_.handle(), width, height, camera.c_str(), rgb.data(), env_.err()));
}

}  // namespace srl::host
