// `safe-rl-bench export RUN --out policy.json`: a run's trained policy as a self-contained
// document (architecture, weights, observation statistics, action space) that srl/policy.h
// runs without the framework.
#ifndef SRL_APP_EXPORT_COMMAND_H_
#define SRL_APP_EXPORT_COMMAND_H_

#include <string>

#include "framework/host/plugin_registry.h"

namespace srl::app {

// Writes checkpoint `checkpoint` ("latest" or a kept iteration) of run `run` to `out`
// atomically; returns 0, throws Error naming the problem.
int RunExport(const std::string& run, const std::string& checkpoint, const std::string& out,
              const host::PluginRegistry& registry);

}  // namespace srl::app

#endif  // SRL_APP_EXPORT_COMMAND_H_
