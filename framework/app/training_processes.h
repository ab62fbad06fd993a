// Training runs as child processes: each GridRun becomes a `safe-rl-bench train` process of
// this binary (`train --resume` for a started run), at most `jobs` at a time, with its console
// output appended to <log_dir>/<run name>.log. Shared by the grid and tune commands.
#ifndef SRL_APP_TRAINING_PROCESSES_H_
#define SRL_APP_TRAINING_PROCESSES_H_

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "framework/experiment/grid_spec.h"
#include "framework/host/plugin_registry.h"
#include "framework/host/run_files.h"

namespace srl::app {

// The command line that trains `run` from `state` (kNew or kResume).
std::vector<std::string> TrainCommand(const experiment::GridRun& run, experiment::GridRunState state,
                                      const std::vector<std::string>& plugin_dirs);
// Resolves every run's configuration as `train` would (so a bad setting of a spec is
// refused before anything starts) and compares each run already on disk with it. Throws
// Error naming the first bad setting, or every run whose config.json differs.
void CheckRuns(const std::vector<experiment::GridRun>& runs, const host::PluginRegistry& registry);

// `argv` as a shell-quoted `safe-rl-bench ...` line, for dry runs.
std::string QuotedCommand(const std::vector<std::string>& argv);

// Whether another process holds the lock (flock) of run or grid folder `dir`: it is being
// written. False when `dir` has no lock file (nothing is created to find out).
bool HeldByAnotherProcess(const std::filesystem::path& dir);

// The environment variable a training process gets with its grid's pid (or its Slurm batch
// shell's): `train` then asks the kernel for SIGTERM when that process dies
// (PR_SET_PDEATHSIG), so a grid or batch shell killed even by SIGKILL leaves no training
// process behind; each stops resumably.
inline constexpr const char* kDieWithParentVariable = "SRL_DIE_WITH_PARENT";

// Arranges SIGTERM for this process when the process named by kDieWithParentVariable dies
// (at once if it is already gone); does nothing without the variable.
void StopWithParentGrid();

// One status per run, in the order of the runs.
using RunStatuses = std::vector<host::RunStatus>;

// Runs every run that is not finished and reports after each change through `changed`.
// A stop signal (SIGINT, SIGTERM, SIGHUP) stops launching, forwards one SIGINT to each child
// (which stops resumably) and sets `interrupted`. Finished runs are not touched; a path that
// holds no run (a folder without config.json, a file, a broken link) is recorded as failed
// and left alone; a started run whose lock another process holds is recorded as running
// elsewhere and left alone.
RunStatuses RunTrainingProcesses(const std::vector<experiment::GridRun>& runs, int jobs,
                                 const std::vector<std::string>& plugin_dirs, const std::filesystem::path& log_dir,
                                 const std::function<void(const RunStatuses&)>& changed, bool& interrupted);

}  // namespace srl::app

#endif  // SRL_APP_TRAINING_PROCESSES_H_
