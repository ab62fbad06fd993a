// The host's side of one environment instance: owns the plugin's object, checks every
// status, lends the plugin fenced buffers (fenced_array.h) so that it cannot write more or
// fewer values than its spec declares unnoticed, and refuses non-finite observations,
// rewards, costs and metrics, and observations that are not one-hot where the spec
// declares them so.
#ifndef SRL_HOST_ENV_INSTANCE_H_
#define SRL_HOST_ENV_INSTANCE_H_

#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <vector>

#include "fenced_array.h"
#include "plugin_object.h"
#include "plugin_registry.h"

namespace srl::host {

class EnvInstance {
 public:
  // Creates component `ref` with a resolved configuration; throws Error on failure.
  EnvInstance(const ComponentRef& ref, const nlohmann::json& config);

  const srl_env_spec& spec() const { return spec_; }
  std::vector<std::string> metric_names() const;

  void Reset(uint64_t seed, std::span<double> obs);
  // Fills result.obs and result.metrics (caller-owned, sized by the spec).
  void Step(std::span<const double> action, srl_step_result& result);
  // Draws the current state as width x height RGB pixels (rows top to bottom) into `rgb`,
  // from `camera` ("" for the default view). Throws Error when the plugin has no render
  // entry point (ABI 1.4) or refuses.
  void Render(int width, int height, const std::string& camera, std::span<uint8_t> rgb);

 private:
  void CheckFinite(const char* what, std::span<const double> values) const;
  void CheckObservation(std::span<const double> obs) const;
  // Throws Error when `call` wrote outside `buffer` (`what`: "observation") or left an
  // element of it unwritten.
  void CheckWrites(const char* call, const FencedArray& buffer, const char* what) const;

  PluginObject<srl_env_api, srl_env> env_;
  srl_env_spec spec_{};
  // what the plugin fills and reads; copied to and from the caller's arrays
  FencedArray obs_, metrics_, action_;
};

// Throws Error naming the first field of environment `name`'s spec that is out of its
// range (sizes, action bounds, default limit and discount, metric names, cost label,
// observation kind).
void CheckEnvSpec(const srl_env_spec& spec, const std::string& name);

// The spec's cost label: "default" when the plugin gave none (NULL, or ABI 1.0 or 1.1).
std::string CostLabel(const srl_env_spec& spec);

// True when the spec declares one-hot observations (SRL_OBS_ONE_HOT, ABI 1.5).
bool OneHotObservations(const srl_env_spec& spec);

}  // namespace srl::host

#endif  // SRL_HOST_ENV_INSTANCE_H_
