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

namespace {

const char* DryRunWhat(GridRunState state) {
  return state == GridRunState::kFinished  ? "skip (finished)"
         : state == GridRunState::kResume  ? "resume"
         : state == GridRunState::kBlocked ? "blocked"
                                           : "run";
}

// The dry run: one line per run, or for other schedulers a JSON list of the runs with the
// command of each.
void PrintDryRun(const std::vector<GridRun>& runs, const std::vector<GridRunState>& states, bool as_json,
                 const std::vector<std::string>& plugin_dirs) {
  json list = json::array();
  for (size_t i = 0; i < runs.size(); ++i) {
    const bool skipped = states[i] == GridRunState::kFinished || states[i] == GridRunState::kBlocked;
    std::vector<std::string> command;
    if (!skipped) {
      command = TrainCommand(runs[i], states[i], plugin_dirs);
      command[0] = "safe-rl-bench";
    }
    if (as_json) {
      list.push_back({{"run", runs[i].name},
                      {"dir", runs[i].dir.string()},
                      {"state", experiment::StateName(states[i])},
                      {"command", skipped ? json(nullptr) : json(command)}});
    } else {
      const std::string what = states[i] == GridRunState::kBlocked ? experiment::BlockedReason(runs[i])
                               : skipped                           ? runs[i].dir.string()
                                                                   : QuotedCommand(command);
      std::printf("%-40s %s\n", DryRunWhat(states[i]), what.c_str());
    }
  }
  if (as_json) std::printf("%s\n", json({{"format", "safe-rl-bench grid runs 1"}, {"runs", list}}).dump(2).c_str());
}

}  // namespace

int RunGrid(const GridRequest& request, const std::vector<std::string>& plugin_dirs,
            const host::PluginRegistry& registry) {
  const std::string& spec_path = request.spec;
  const json spec = host::ReadJsonFileStrictly(spec_path, "grid spec");
  const std::filesystem::path cwd = std::filesystem::current_path();
  const std::vector<GridRun> runs = experiment::ExpandGrid(spec, cwd);
  CheckRuns(runs, registry);  // unknown names, bad settings and changed runs fail before anything starts
  const std::filesystem::path out = experiment::GridOutput(spec, cwd);

  std::vector<GridRunState> states;
  for (const GridRun& run : runs) states.push_back(experiment::StateOf(run));
  if (request.dry_run) {
    PrintDryRun(runs, states, request.format == "json", plugin_dirs);
    return 0;
  }
  if (request.backend == "slurm") return SubmitGridToSlurm(spec_path, runs, states, request.slurm, plugin_dirs, out);

  host::CreateFolder(out, "grid folder");
  const host::RunLock lock(host::RunPaths{out});  // one grid at a time writes grid-status.json
  // a submission's tasks would train the same runs; its folder and lock file exist, so a
  // refusal writes nothing
  RefuseWhileQueued(out, "running it with the local backend");
  bool interrupted = false;
  const RunStatuses status = RunTrainingProcesses(
      runs, request.jobs, plugin_dirs, out / "logs",
      [&](const RunStatuses& s) {
        host::WriteFileAtomically(host::GridStatusPath(out), host::GridStatusDocument(spec_path, s).dump(2) + "\n");
      },
      interrupted);
  if (interrupted) return 130;
  size_t failed = 0;
  std::string first;  // the first failure's message, so that a one-run grid says why at once
  for (const host::RunStatus& s : status) {
    if (s.state == host::RunState::kFinished) continue;
    if (++failed == 1 && !s.message.empty()) first = " (" + s.run + ": " + s.message + ")";
  }
  if (failed > 0) {
    std::fprintf(stderr, "error: %zu of %zu runs did not finish%s; see %s\n", failed, runs.size(), first.c_str(),
                 (host::GridStatusPath(out)).string().c_str());
    return 1;
  }
  std::printf("grid: all %zu runs finished\n", runs.size());
  return 0;
}

}  // namespace srl::app
