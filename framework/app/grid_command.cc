#include "grid_command.h"

#include <cstdio>
#include <nlohmann/json.hpp>

#include "framework/experiment/grid_spec.h"
#include "framework/host/checkpoint.h"
#include "framework/host/error.h"
#include "framework/host/json_file.h"
#include "framework/host/run_directory.h"
#include "framework/host/run_files.h"
#include "training_processes.h"

namespace srl::app {

using experiment::GridRun;
using experiment::GridRunState;
using host::Error;
using nlohmann::json;

int RunGrid(const std::string& spec_path, int jobs, bool dry_run, const std::vector<std::string>& plugin_dirs,
            const host::PluginRegistry& registry) {
  const json spec = host::ReadJsonFileStrictly(spec_path, "grid spec");
  const std::filesystem::path cwd = std::filesystem::current_path();
  const std::vector<GridRun> runs = experiment::ExpandGrid(spec, cwd);
  CheckRuns(runs, registry);  // unknown names, bad settings and changed runs fail before anything starts
  const std::filesystem::path out = experiment::GridOutput(spec, cwd);

  std::vector<GridRunState> states;
  for (const GridRun& run : runs) states.push_back(experiment::StateOf(run));
  if (dry_run) {
    for (size_t i = 0; i < runs.size(); ++i) {
      const char* what = states[i] == GridRunState::kFinished  ? "skip (finished)"
                         : states[i] == GridRunState::kResume  ? "resume"
                         : states[i] == GridRunState::kBlocked ? "blocked (directory without config.json)"
                                                               : "run";
      std::printf("%-40s %s\n", what,
                  states[i] == GridRunState::kFinished || states[i] == GridRunState::kBlocked
                      ? runs[i].dir.string().c_str()
                      : QuotedCommand(TrainCommand(runs[i], states[i], plugin_dirs)).c_str());
    }
    return 0;
  }

  host::CreateFolder(out, "grid folder");
  const host::RunLock lock(host::RunPaths{out});  // one grid at a time writes grid-status.json
  bool interrupted = false;
  const RunStatuses status = RunTrainingProcesses(
      runs, jobs, plugin_dirs, out / "logs",
      [&](const RunStatuses& s) {
        host::WriteFileAtomically(host::GridStatusPath(out), host::GridStatusDocument(spec_path, s).dump(2) + "\n");
      },
      interrupted);
  if (interrupted) return 130;
  size_t failed = 0;
  for (const host::RunStatus& s : status) failed += s.state != host::RunState::kFinished;
  if (failed > 0) {
    std::fprintf(stderr, "error: %zu of %zu runs did not finish; see %s\n", failed, runs.size(),
                 (host::GridStatusPath(out)).string().c_str());
    return 1;
  }
  std::printf("grid: all %zu runs finished\n", runs.size());
  return 0;
}

}  // namespace srl::app
