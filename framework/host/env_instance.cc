#include "env_instance.h"

#include <cmath>

#include "error.h"

namespace srl::host {

EnvInstance::EnvInstance(const ComponentRef& ref, const nlohmann::json& config)
    : api_(ref.env_api()), name_(ref.component->name) {
  const std::string json = config.dump();
  const srl_status status = api_->create(name_.c_str(), json.c_str(), &handle_, &err_);
  if (status != SRL_OK || handle_ == nullptr) Fail("create", status);
  const srl_status spec_status = api_->spec(handle_, &spec_, &err_);
  if (spec_status != SRL_OK) Fail("spec", spec_status);
  const bool box = spec_.action_kind == SRL_SPACE_BOX;
  if (spec_.obs_dim <= 0 || spec_.action_dim <= 0 || spec_.time_limit <= 0 ||
      (!box && (spec_.action_kind != SRL_SPACE_DISCRETE || spec_.num_actions <= 0 || spec_.action_dim != 1)) ||
      (box && (spec_.action_low == nullptr || spec_.action_high == nullptr)) ||
      (spec_.num_metrics > 0 && spec_.metric_names == nullptr)) {
    throw Error("environment '" + name_ + "' reports an invalid spec");
  }
}

EnvInstance::~EnvInstance() { api_->destroy(handle_); }

std::vector<std::string> EnvInstance::metric_names() const {
  return std::vector<std::string>(spec_.metric_names, spec_.metric_names + spec_.num_metrics);
}

void EnvInstance::Fail(const char* call, srl_status status) const {
  throw Error("environment '" + name_ + "' " + call + "() failed (status " + std::to_string(status) +
              "): " + message_);
}

void EnvInstance::CheckFinite(const char* what, std::span<const double> values) const {
  for (size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) {
      throw Error("environment '" + name_ + "' returned a non-finite " + what + " (element " +
                  std::to_string(i) + " is " + std::to_string(values[i]) + ")");
    }
  }
}

void EnvInstance::Reset(uint64_t seed, std::span<double> obs) {
  const srl_status status = api_->reset(handle_, seed, obs.data(), &err_);
  if (status != SRL_OK) Fail("reset", status);
  CheckFinite("observation", obs);
}

void EnvInstance::Step(std::span<const double> action, srl_step_result& result) {
  const srl_status status =
      api_->step(handle_, action.data(), static_cast<int32_t>(action.size()), &result, &err_);
  if (status != SRL_OK) Fail("step", status);
  CheckFinite("observation", std::span<const double>(result.obs, spec_.obs_dim));
  CheckFinite("reward", std::span<const double>(&result.reward, 1));
  CheckFinite("cost", std::span<const double>(&result.cost, 1));
  CheckFinite("metric", std::span<const double>(result.metrics, spec_.num_metrics));
}

}  // namespace srl::host
