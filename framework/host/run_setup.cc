#include "run_setup.h"

#include "config_schema.h"
#include "error.h"
#include "host_config.h"

namespace srl::host {
namespace {

nlohmann::json Section(const nlohmann::json& user, const char* scope) {
  if (!user.contains(scope)) return nlohmann::json::object();
  if (!user[scope].is_object()) throw Error(std::string("'") + scope + "' must be a JSON object of settings");
  return user[scope];
}

nlohmann::json ResolveComponent(const ComponentRef& ref, const nlohmann::json& user, const std::string& owner) {
  return ResolveConfig(ParseSchema(ref.component->config_schema, owner), user, owner);
}

}  // namespace

RunSetup ResolveRunSetup(const PluginRegistry& registry, const std::string& algo, const std::string& env,
                         nlohmann::json user) {
  if (!user.is_object()) throw Error("the configuration must be a JSON object");
  RunSetup setup;
  setup.algo = registry.Find(SRL_KIND_ALGORITHM, algo);
  setup.env = registry.Find(SRL_KIND_ENVIRONMENT, env);
  const nlohmann::json algo_user = Section(user, "algo"), env_user = Section(user, "env");
  user.erase("algo");
  user.erase("env");
  setup.host = ResolveConfig(HostSchema(), user, "host");
  setup.algo_config = ResolveComponent(setup.algo, algo_user, "algorithm '" + algo + "'");
  setup.env_config = ResolveComponent(setup.env, env_user, "environment '" + env + "'");
  return setup;
}

}  // namespace srl::host
