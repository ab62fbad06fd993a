// `safe-rl-bench grid SPEC.json [--jobs N] [--dry-run]`: runs an experiment grid as separate
// training processes, at most N at a time. Finished runs are skipped, started ones resumed;
// a failing run is recorded with its message and never stops the others. The state of every
// run is kept in <out>/grid-status.json and each run's console output in <out>/logs/.
#ifndef SRL_APP_GRID_COMMAND_H_
#define SRL_APP_GRID_COMMAND_H_

#include <string>
#include <vector>

#include "framework/host/plugin_registry.h"

namespace srl::app {

// Returns the exit code: 0 when every run has finished, 1 when one failed or on a bad spec,
// 130 when interrupted (running children are stopped resumably).
int RunGrid(const std::string& spec_path, int jobs, bool dry_run, const std::vector<std::string>& plugin_dirs,
            const host::PluginRegistry& registry);

}  // namespace srl::app

#endif  // SRL_APP_GRID_COMMAND_H_
