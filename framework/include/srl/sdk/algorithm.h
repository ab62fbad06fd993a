// Base class and C adapter for algorithm plugins: an algorithm implements Update on the
// batch through the policy service, and saves and restores its own state as JSON.
#ifndef SRL_SDK_ALGORITHM_H_
#define SRL_SDK_ALGORITHM_H_

#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "srl/abi/srl_algo.h"
#include "srl/sdk/plugin.h"
#include "srl/sdk/policy_service.h"
#include "srl/sdk/status.h"

namespace srl::sdk {

class Algorithm {
 public:
  virtual ~Algorithm() = default;
  // Updates the policy for one iteration; returns named numeric statistics.
  virtual nlohmann::json Update(const srl_batch& batch, const PolicyService& policy) = 0;
  // State beyond the configuration (multipliers, counters); doubles round-trip exactly.
  virtual nlohmann::json SaveState() const { return nlohmann::json::object(); }
  virtual void LoadState(const nlohmann::json& state) { (void)state; }
};

// Makes the C function table for algorithms built by `Make(name, config)`.
template <std::unique_ptr<Algorithm> (*Make)(std::string_view, const nlohmann::json&)>
struct AlgoAdapter {
  static srl_status Create(const char* name, const char* config_json, srl_algo** out, srl_error* err) {
    return Guard(err, [&] {
      *out = nullptr;
      auto algo = Make(name, nlohmann::json::parse(config_json));
      *out = reinterpret_cast<srl_algo*>(algo.release());
    });
  }
  static void Destroy(srl_algo* algo) { delete reinterpret_cast<Algorithm*>(algo); }
  static srl_status Update(srl_algo* algo, const srl_batch* batch, const srl_policy_service* policy, srl_buffer* stats,
                           srl_error* err) {
    return Guard(err, [&] {
      const nlohmann::json result = reinterpret_cast<Algorithm*>(algo)->Update(*batch, PolicyService(*policy));
      return WriteBuffer(stats, result.dump(), err);
    });
  }
  static srl_status SaveState(const srl_algo* algo, srl_buffer* out, srl_error* err) {
    return Guard(err,
                 [&] { return WriteBuffer(out, reinterpret_cast<const Algorithm*>(algo)->SaveState().dump(), err); });
  }
  static srl_status LoadState(srl_algo* algo, const char* data, size_t size, srl_error* err) {
    return Guard(err, [&] {
      reinterpret_cast<Algorithm*>(algo)->LoadState(nlohmann::json::parse(std::string_view(data, size)));
    });
  }

  static constexpr srl_algo_api kApi = {sizeof(srl_algo_api), &Create, &Destroy, &Update, &SaveState, &LoadState};
};

// The `Make` of a library with one algorithm: builds an `A` from its resolved
// configuration, whatever the component's name.
template <typename A>
std::unique_ptr<Algorithm> MakeFromConfig(std::string_view, const nlohmann::json& config) {
  return std::make_unique<A>(config);
}

// A schema held as a std::string or a C string, as the component table stores it.
inline const char* SchemaText(const std::string& schema) { return schema.c_str(); }
inline const char* SchemaText(const char* schema) { return schema; }

}  // namespace srl::sdk

// Defines the entry point of a library with one algorithm, at global scope:
//   SRL_ALGORITHM_PLUGIN(srl::ppo::Ppo, "ppo", "1.0.0", "library line", "component line",
//                        kSchema)
// `Class` derives from sdk::Algorithm and is constructed from the resolved configuration;
// the component has the library's name; `schema` is a std::string or a C string.
#define SRL_ALGORITHM_PLUGIN(Class, name, version, description, component_description, schema)         \
  namespace srl_algorithm_plugin {                                                                     \
  const srl_component kComponents[] = {{name, component_description, ::srl::sdk::SchemaText(schema)}}; \
  }                                                                                                    \
  SRL_PLUGIN(SRL_KIND_ALGORITHM, name, version, description, srl_algorithm_plugin::kComponents,        \
             &::srl::sdk::AlgoAdapter<&::srl::sdk::MakeFromConfig<Class>>::kApi)

#endif  // SRL_SDK_ALGORITHM_H_
