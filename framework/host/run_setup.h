// What a run is made of, resolved before anything is written: the two components found
// in the registry, every configuration validated against its schema, the environment's
// defaults folded into the host's typed settings, and the memory the run would need
// checked. A run whose setup resolves can be built; one that does not leaves nothing.
#ifndef SRL_HOST_RUN_SETUP_H_
#define SRL_HOST_RUN_SETUP_H_

#include <nlohmann/json.hpp>
#include <string>

#include "host_config.h"
#include "plugin_registry.h"
#include "run_files.h"

namespace srl::host {

struct RunSetup {
  ComponentRef algo;
  ComponentRef env;
  nlohmann::json host;         // resolved against HostSchema()
  nlohmann::json algo_config;  // resolved against the algorithm's schema
  nlohmann::json env_config;   // resolved against the environment's schema
  HostConfig config;           // `host` typed, null cost keys taken from the environment
};

// Resolves a user configuration: host keys at the top level, the plugins' settings in
// optional "algo" and "env" objects. Creates one instance of the environment to read its
// default cost limit and discount and to check its configuration and spec. Throws Error
// naming the first problem.
RunSetup ResolveRunSetup(const PluginRegistry& registry, const std::string& algo, const std::string& env,
                         nlohmann::json user);

// The setup of the run that config.json `recorded` describes, to resume it: its recorded
// components and configurations, with the plugins of the same versions. Settings the run
// predates take the value its build used (critic_schedule: "fixed"). Throws Error naming
// the problem.
RunSetup ResolveRecordedRunSetup(const PluginRegistry& registry, const RunConfigFile& recorded);

// Puts one --set setting into a user configuration: `key` is a host key, "algo.KEY" or
// "env.KEY". Throws Error for another dotted prefix.
void ApplySetting(nlohmann::json& user, const std::string& key, const nlohmann::json& value);

// How a run's config.json `recorded` differs from `setup`: "" when it agrees, else the
// differing keys with both values ("host.gamma: recorded 0.99, now 0.9; ..."). Keys the
// recorded run lacks (it predates them) are not compared.
std::string RecordedConfigMismatch(const RunConfigFile& recorded, const RunSetup& setup);

}  // namespace srl::host

#endif  // SRL_HOST_RUN_SETUP_H_
