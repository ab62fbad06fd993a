#include "algo_instance.h"

#include <cmath>
#include <vector>

#include "error.h"

namespace srl::host {

AlgoInstance::AlgoInstance(const ComponentRef& ref, const nlohmann::json& config)
    : api_(ref.algo_api()), name_(ref.component->name) {
  const std::string json = config.dump();
  const srl_status status = api_->create(name_.c_str(), json.c_str(), &handle_, &err_);
  if (status != SRL_OK || handle_ == nullptr) Fail("create", status);
}

AlgoInstance::~AlgoInstance() { api_->destroy(handle_); }

void AlgoInstance::Fail(const char* call, srl_status status) const {
  throw Error("algorithm '" + name_ + "' " + call + "() failed (status " + std::to_string(status) + "): " + message_);
}

template <typename Fill>
std::string AlgoInstance::ReadBuffer(const char* call, Fill&& fill) const {
  std::vector<char> storage(4096);
  for (int attempt = 0; attempt < 2; ++attempt) {
    srl_buffer buffer{storage.data(), storage.size(), 0};
    const srl_status status = fill(buffer);
    if (status == SRL_OK) return std::string(storage.data(), buffer.size);
    if (status != SRL_ERR_BUFFER_TOO_SMALL || attempt == 1) Fail(call, status);
    storage.resize(buffer.size + 1);
  }
  Fail(call, SRL_ERR_INTERNAL);
}

nlohmann::json AlgoInstance::Update(const srl_batch& batch, const srl_policy_service& policy) {
  // an update must run once: a retry with a larger buffer would repeat it, so the buffer
  // is sized generously and a plugin needing more is an error
  std::vector<char> storage(1 << 20);
  srl_buffer buffer{storage.data(), storage.size(), 0};
  const srl_status status = api_->update(handle_, &batch, &policy, &buffer, &err_);
  if (status != SRL_OK) Fail("update", status);
  nlohmann::json stats = nlohmann::json::parse(std::string(storage.data(), buffer.size), nullptr, false);
  if (stats.is_discarded() || !stats.is_object()) {
    throw Error("algorithm '" + name_ + "' update() returned statistics that are not a JSON object");
  }
  for (const auto& [key, value] : stats.items()) {
    if (!value.is_number() && !value.is_null()) {
      throw Error("algorithm '" + name_ + "' statistic '" + key + "' is not a number: " + value.dump());
    }
  }
  return stats;
}

std::string AlgoInstance::SaveState() const {
  return ReadBuffer("save_state", [&](srl_buffer& b) { return api_->save_state(handle_, &b, &err_); });
}

void AlgoInstance::LoadState(const std::string& bytes) {
  const srl_status status = api_->load_state(handle_, bytes.data(), bytes.size(), &err_);
  if (status != SRL_OK) Fail("load_state", status);
}

}  // namespace srl::host
