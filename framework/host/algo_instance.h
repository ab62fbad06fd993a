// The host's side of one algorithm instance: owns the plugin's handle and turns every
// call's status into an Error naming the algorithm.
#ifndef SRL_HOST_ALGO_INSTANCE_H_
#define SRL_HOST_ALGO_INSTANCE_H_

#include <nlohmann/json.hpp>
#include <string>

#include "plugin_registry.h"

namespace srl::host {

class AlgoInstance {
 public:
  AlgoInstance(const ComponentRef& ref, const nlohmann::json& config);
  ~AlgoInstance();
  AlgoInstance(const AlgoInstance&) = delete;
  AlgoInstance& operator=(const AlgoInstance&) = delete;

  // Runs the update; returns the plugin's statistics (a JSON object of numbers).
  nlohmann::json Update(const srl_batch& batch, const srl_policy_service& policy);
  std::string SaveState() const;
  void LoadState(const std::string& bytes);

 private:
  [[noreturn]] void Fail(const char* call, srl_status status) const;
  // Calls `fill(buffer)` with a growing buffer until it fits.
  template <typename Fill>
  std::string ReadBuffer(const char* call, Fill&& fill) const;

  const srl_algo_api* api_;
  std::string name_;
  srl_algo* handle_ = nullptr;
  mutable char message_[1024] = {0};
  mutable srl_error err_{message_, sizeof(message_)};
};

}  // namespace srl::host

#endif  // SRL_HOST_ALGO_INSTANCE_H_
