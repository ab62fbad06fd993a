#include "env_instance.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <set>
#include <string_view>

#include "abi_enum.h"
#include "error.h"
#include "framework/core/finite.h"
#include "plain_name.h"

namespace srl::host {

namespace {

// The spec of a new instance, checked, before the buffers it sizes are made.
srl_env_spec CheckedSpec(const PluginObject<srl_env_api, srl_env>& env, const std::string& name) {
  srl_env_spec spec{};
  env.Call("spec", [&] { return env.api().spec(env.handle(), &spec, env.err()); });
  CheckEnvSpec(spec, name);
  return spec;
}

}  // namespace

EnvInstance::EnvInstance(const ComponentRef& ref, const nlohmann::json& config)
    : env_(ref.env_api(), "environment", ref.component->name, config),
      spec_(CheckedSpec(env_, ref.component->name)),
      obs_(static_cast<size_t>(spec_.obs_dim), FencedArray::Fence::kWrites),
      metrics_(static_cast<size_t>(spec_.num_metrics), FencedArray::Fence::kWrites),
      action_(static_cast<size_t>(spec_.action_dim), FencedArray::Fence::kReads) {}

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

void EnvInstance::CheckWrites(const char* call, const FencedArray& buffer, const char* what) const {
  const std::string declared = std::to_string(buffer.size());
  if (const auto at = buffer.FirstOverwrittenGuard()) {
    throw Error(env_.Describe() + " " + call + "() wrote outside its " + what + " buffer of " + declared +
                " values (at element " + std::to_string(*at) + "); its spec declares " + declared);
  }
  for (size_t i = 0; i < buffer.size(); ++i) {
    if (buffer.Unwritten(i)) {
      throw Error(env_.Describe() + " " + call + "() wrote only " + std::to_string(i) + " of the " + declared +
                  " values of its " + what + " (element " + std::to_string(i) + " was left unwritten)");
    }
  }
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
  obs_.Arm();
  env_.Call("reset", [&] { return env_.api().reset(env_.handle(), seed, obs_.data(), env_.err()); });
  CheckWrites("reset", obs_, "observation");
  CheckObservation(obs_.values());
  std::copy(obs_.values().begin(), obs_.values().end(), obs.begin());
}

void EnvInstance::Step(std::span<const double> action, srl_step_result& result) {
  // a wrong length goes to the plugin as it is, for the plugin to refuse
  const double* lent_action = action.data();
  if (action.size() == action_.size()) {
    std::copy(action.begin(), action.end(), action_.data());
    lent_action = action_.data();
  }
  obs_.Arm();
  metrics_.Arm();
  srl_step_result lent{obs_.data(), metrics_.data(), 0.0, 0.0, 0, 0};
  env_.Call("step", [&] {
    return env_.api().step(env_.handle(), lent_action, static_cast<int32_t>(action.size()), &lent, env_.err());
  });
  CheckWrites("step", obs_, "observation");
  CheckWrites("step", metrics_, "metrics");
  CheckObservation(obs_.values());
  CheckFinite("reward", std::span<const double>(&lent.reward, 1));
  CheckFinite("cost", std::span<const double>(&lent.cost, 1));
  CheckFinite("metric", metrics_.values());
  std::copy(obs_.values().begin(), obs_.values().end(), result.obs);
  std::copy(metrics_.values().begin(), metrics_.values().end(), result.metrics);
  result.reward = lent.reward;
  result.cost = lent.cost;
  result.terminated = lent.terminated;
  result.truncated = lent.truncated;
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
  env_.Call("render", [&] { return api.render(env_.handle(), width, height, camera.c_str(), rgb.data(), env_.err()); });
}

}  // namespace srl::host
