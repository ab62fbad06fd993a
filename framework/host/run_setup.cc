#include "run_setup.h"

#include "config_schema.h"
#include "env_instance.h"
#include "error.h"
#include "json_file.h"
#include "memory_estimate.h"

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
  const EnvInstance probe(setup.env, setup.env_config);  // checks its configuration and spec
  setup.config = HostConfig::FromJson(setup.host, probe.spec().default_cost_limit, probe.spec().default_cost_gamma);
  CheckMemoryNeeds(setup.config, probe.spec());
  return setup;
}

RunSetup ResolveRecordedRunSetup(const PluginRegistry& registry, const RunConfigFile& recorded) {
  nlohmann::json user = recorded.host;
  // runs started before critic_schedule existed fitted their critics on a fixed schedule
  if (!user.contains("critic_schedule")) user["critic_schedule"] = "fixed";
  user["algo"] = recorded.algo.config;
  user["env"] = recorded.env.config;
  // by the recorded plugins' names, so that another plugin providing a component of the same
  // name cannot take the run over
  const auto qualified = [](const RunComponent& c) { return c.plugin.empty() ? c.name : c.plugin + ":" + c.name; };
  RunSetup setup = ResolveRunSetup(registry, qualified(recorded.algo), qualified(recorded.env), user);
  const auto check_version = [](const ComponentRef& ref, const RunComponent& component, const char* what) {
    if (component.plugin_version != ref.plugin->info->version) {
      throw Error(std::string(what) + " '" + ref.component->name + "' is version " + ref.plugin->info->version +
                  " but the run was started with " + component.plugin_version +
                  "; the run's checkpoint is read only by the plugin version that wrote it");
    }
  };
  check_version(setup.algo, recorded.algo, "algorithm");
  check_version(setup.env, recorded.env, "environment");
  return setup;
}

void ApplySetting(nlohmann::json& user, const std::string& key, const nlohmann::json& value) {
  const size_t dot = key.find('.');
  if (dot == std::string::npos) {
    user[key] = value;
    return;
  }
  const std::string scope = key.substr(0, dot);
  if (scope != "algo" && scope != "env")
    throw Error("setting '" + Abbreviated(key) + "': a dotted key must start with 'algo.' or 'env.'");
  user[scope][key.substr(dot + 1)] = value;
}

std::string RecordedConfigMismatch(const RunConfigFile& recorded, const RunSetup& setup) {
  std::string differences;
  const auto note = [&](const std::string& key, const nlohmann::json& then, const nlohmann::json& now) {
    differences += (differences.empty() ? "" : "; ") + key + ": recorded " + AbbreviatedJson(then) + ", now " +
                   AbbreviatedJson(now);
  };
  const auto compare = [&](const std::string& scope, const nlohmann::json& then, const nlohmann::json& now) {
    for (const auto& [key, value] : now.items()) {
      if (key == "threads") continue;  // changes nothing a run computes
      if (then.contains(key) && then[key] != value) note(scope + "." + key, then[key], value);
    }
  };
  if (recorded.algo.name != setup.algo.component->name) note("algo", recorded.algo.name, setup.algo.component->name);
  if (recorded.env.name != setup.env.component->name) note("env", recorded.env.name, setup.env.component->name);
  compare("host", recorded.host, setup.host);
  compare("algo", recorded.algo.config, setup.algo_config);
  compare("env", recorded.env.config, setup.env_config);
  return differences;
}

}  // namespace srl::host
