#include "algo_instance.h"

#include <cmath>
#include <vector>

#include "error.h"

namespace srl::host {

AlgoInstance::AlgoInstance(const ComponentRef& ref, const nlohmann::json& config)
    : algo_(ref.algo_api(), "algorithm", ref.component->name, config) {}

template <typename Fill>
std::string AlgoInstance::ReadBuffer(const char* call, Fill&& fill) const {
  std::vector<char> storage(4096);
  for (int attempt = 0; attempt < 2; ++attempt) {
    srl_buffer buffer{storage.data(), storage.size(), 0};
    const srl_status status = fill(buffer);
    if (status == SRL_OK) return std::string(storage.data(), buffer.size);
    if (status != SRL_ERR_BUFFER_TOO_SMALL || attempt == 1) algo_.Fail(call, status);
    storage.resize(buffer.size + 1);
  }
  algo_.Fail(call, SRL_ERR_INTERNAL);
}

nlohmann::json AlgoInstance::Update(const srl_batch& batch, const srl_policy_service& policy) {
  // an update must run once: a retry with a larger buffer would repeat it, so the buffer
  // is sized generously and a plugin needing more is an error
  std::vector<char> storage(1 << 20);
  srl_buffer buffer{storage.data(), storage.size(), 0};
  algo_.Call("update", [&] { return algo_.api().update(algo_.handle(), &batch, &policy, &buffer, algo_.err()); });
  nlohmann::json stats = nlohmann::json::parse(std::string(storage.data(), buffer.size), nullptr, false);
  if (stats.is_discarded() || !stats.is_object()) {
    throw Error(algo_.Describe() + " update() returned statistics that are not a JSON object");
  }
  for (const auto& [key, value] : stats.items()) {
    if (!value.is_number() && !value.is_null()) {
      throw Error(algo_.Describe() + " statistic '" + key + "' is not a number: " + value.dump());
    }
  }
  return stats;
}

std::string AlgoInstance::SaveState() const {
  return ReadBuffer("save_state", [&](srl_buffer& b) {
    return algo_.Invoke("save_state", [&] { return algo_.api().save_state(algo_.handle(), &b, algo_.err()); });
  });
}

void AlgoInstance::LoadState(const std::string& bytes) {
  algo_.Call("load_state",
             [&] { return algo_.api().load_state(algo_.handle(), bytes.data(), bytes.size(), algo_.err()); });
}

}  // namespace srl::host
