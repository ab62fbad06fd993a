// `safe-rl-bench tune SPEC.json [--jobs N]`: a bounded derivative-free search (NLopt COBYLA,
// or BOBYQA with a penalty) over named hyperparameters of one algorithm. The objective is the
// mean final return over the spec's seeds, subject to the mean final cost staying within the
// limit. Every evaluated point is a set of ordinary run directories, and <out>/tune.json
// records each evaluation as it completes, so the search can be audited and, run again,
// replays its finished points from disk.
#ifndef SRL_APP_TUNE_COMMAND_H_
#define SRL_APP_TUNE_COMMAND_H_

#include <string>
#include <vector>

#include "framework/host/plugin_registry.h"

namespace srl::app {

// Returns 0 when the search ends, 1 on a bad spec or a failed run, 130 when interrupted.
int RunTune(const std::string& spec_path, int jobs, const std::vector<std::string>& plugin_dirs,
            const host::PluginRegistry& registry);

}  // namespace srl::app

#endif  // SRL_APP_TUNE_COMMAND_H_
