// The host's side of one algorithm instance: owns the plugin's object and turns every
// call's status into an Error naming the algorithm.
#ifndef SRL_HOST_ALGO_INSTANCE_H_
#define SRL_HOST_ALGO_INSTANCE_H_

#include <nlohmann/json.hpp>
#include <string>

#include "plugin_object.h"
#include "plugin_registry.h"

namespace srl::host {

class AlgoInstance {
 public:
  // Creates component `ref` with a resolved configuration; throws Error on failure.
  AlgoInstance(const ComponentRef& ref, const nlohmann::json& config);

  // Runs the update; returns the plugin's statistics (a JSON object of numbers).
  nlohmann::json Update(const srl_batch& batch, const srl_policy_service& policy);
  std::string SaveState() const;
  void LoadState(const std::string& bytes);

 private:
  // Calls `fill(buffer)` with a growing buffer until it fits.
  template <typename Fill>
  std::string ReadBuffer(const char* call, Fill&& fill) const;

  PluginObject<srl_algo_api, srl_algo> algo_;
};

}  // namespace srl::host

#endif  // SRL_HOST_ALGO_INSTANCE_H_
