// `safe-rl-bench grid SPEC.json [--jobs N] [--dry-run [--format json]] [--backend local|slurm]`:
// runs an experiment grid as separate training processes, at most N at a time, or submits
// its unfinished runs to Slurm as one job array (slurm_backend.h). Finished runs are
// skipped, started ones resumed; a failing run is recorded with its message and never stops
// the others. The state of every run is kept in <out>/grid-status.json and each run's console
// output in <out>/logs/.
#ifndef SRL_APP_GRID_COMMAND_H_
#define SRL_APP_GRID_COMMAND_H_

#include <string>
#include <vector>

#include "framework/host/plugin_registry.h"
#include "slurm_backend.h"

namespace srl::app {

struct GridRequest {
  std::string spec;
  int jobs = 1;                   // local backend: training processes at a time
  bool dry_run = false;           // list the runs and what would happen to each
  std::string format = "text";    // of the dry run: "text" or "json"
  std::string backend = "local";  // or "slurm"
  SlurmOptions slurm;
};

// Returns the exit code: 0 when every run has finished (local) or the submission was made
// (slurm), 1 when one failed or on a bad spec, 130 when interrupted (running children are
// stopped resumably). Throws Error, before anything is written, for either backend while a
// Slurm submission of the same grid folder still has tasks in the queue.
int RunGrid(const GridRequest& request, const std::vector<std::string>& plugin_dirs,
            const host::PluginRegistry& registry);

}  // namespace srl::app

#endif  // SRL_APP_GRID_COMMAND_H_
