// The classic environments behind the SDK's C adapter (env_adapter_fixture.h): a factory
// for cartsafe and gridnav that remembers the last environment it built, its srl_env_api
// table, and the fixture over that table.
#ifndef SRL_TESTS_ENVS_ADAPTER_FIXTURE_H_
#define SRL_TESTS_ENVS_ADAPTER_FIXTURE_H_

#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "env_adapter_fixture.h"
#include "envs/classic/cartsafe.h"
#include "envs/classic/gridnav.h"
#include "srl/sdk/environment.h"

namespace srl::classic::testing {

using envs_testing::LastCreated;

inline std::unique_ptr<sdk::Environment> Make(std::string_view name, const nlohmann::json& config) {
  if (name == "cartsafe") return envs_testing::Remember(std::make_unique<CartSafe>(config));
  if (name == "gridnav") return envs_testing::Remember(std::make_unique<GridNav>(config));
  throw sdk::Error(SRL_ERR_INVALID_ARGUMENT, "no environment '" + std::string(name) + "'");
}

inline const srl_env_api& Api() { return sdk::EnvAdapter<&Make>::kApi; }

template <typename Env>
using AdapterFixture = envs_testing::AdapterFixture<&Api, Env>;

}  // namespace srl::classic::testing

#endif  // SRL_TESTS_ENVS_ADAPTER_FIXTURE_H_
