#include "training_processes.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>

#include "framework/host/checkpoint.h"
#include "framework/host/error.h"
#include "framework/host/run_directory.h"
#include "framework/host/run_files.h"
#include "framework/host/run_setup.h"
#include "shell.h"
#include "standard_output.h"
#include "stop_signals.h"

extern char** environ;

namespace srl::app {

using experiment::GridRun;
using experiment::GridRunState;
using host::Error;
using nlohmann::json;

// The command line of one run's training process.
std::vector<std::string> TrainCommand(const GridRun& run, GridRunState state,
                                      const std::vector<std::string>& plugin_dirs) {
  std::vector<std::string> argv{"/proc/self/exe"};
  for (const std::string& d : plugin_dirs) argv.insert(argv.end(), {"--plugin-dir", d});
  if (state == GridRunState::kResume) {
    argv.insert(argv.end(), {"train", "--resume", run.dir.string()});
    return argv;
  }
  argv.insert(argv.end(), {"train", "--algo", run.algo, "--env", run.env, "--seed", std::to_string(run.seed)});
  for (const auto& [key, value] : run.sets) argv.insert(argv.end(), {"--set", key + "=" + value.dump()});
  argv.insert(argv.end(), {"--out", run.dir.string()});
  return argv;
}

void CheckRuns(const std::vector<GridRun>& runs, const host::PluginRegistry& registry) {
  std::string mismatches;
  size_t count = 0;
  for (const GridRun& run : runs) {
    host::RunSetup setup;
    try {
      setup = host::ResolveRunSetup(registry, run.algo, run.env, experiment::GridRunUserConfig(run));
    } catch (const Error& e) {
      throw Error("run '" + host::Abbreviated(run.name) + "': " + e.what());
    }
    const GridRunState state = experiment::StateOf(run);
    if (state != GridRunState::kFinished && state != GridRunState::kResume) continue;
    std::string difference;
    try {
      difference = host::RecordedConfigMismatch(host::ReadRunConfig(host::RunPaths{run.dir}.config()), setup);
    } catch (const Error& e) {
      difference = e.what();
    }
    if (!difference.empty()) {
      ++count;
      mismatches += "\n  " + run.dir.string() + ": " + difference;
    }
  }
  if (count > 0) {
    throw Error(std::to_string(count) + " run director" + (count == 1 ? "y differs" : "ies differ") +
                " from the spec (move them away, or change the spec back):" + mismatches);
  }
}

std::string QuotedCommand(const std::vector<std::string>& argv) {
  return "safe-rl-bench " + ShellCommandLine(std::vector<std::string>(argv.begin() + 1, argv.end()));
}

bool HeldByAnotherProcess(const std::filesystem::path& dir) {
  const host::RunPaths paths{dir};
  std::error_code ec;
  if (!std::filesystem::exists(paths.lock(), ec)) return false;
  try {
    const host::RunLock probe(paths);
    return false;
  } catch (const Error&) {
    return true;
  }
}

namespace {

std::atomic<bool> g_grid_interrupted{false};
void OnGridSignal(int) { g_grid_interrupted = true; }

// Why a run failed: its error.json, else the last "error:" line of its log.
std::string FailureMessage(const GridRun& run, const std::filesystem::path& log, int code) {
  if (const auto error = host::ReadRunError(host::RunPaths{run.dir}.error())) return *error;
  std::ifstream in(log);
  std::string line, last;
  while (std::getline(in, line)) {
    if (line.rfind("error:", 0) == 0) last = line.substr(7);
  }
  return last.empty() ? "exited with code " + std::to_string(code) : last;
}

// '+' appears in no label, so distinct runs never share a log
std::filesystem::path LogPath(const std::filesystem::path& log_dir, const GridRun& run) {
  std::string name = run.name;
  std::replace(name.begin(), name.end(), '/', '+');
  return log_dir / (name + ".log");
}

struct Child {
  size_t index;
  std::chrono::steady_clock::time_point start;
};

pid_t Spawn(const std::vector<std::string>& argv, const std::filesystem::path& log) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  // the child stops (resumably) when this process dies, even by SIGKILL (kDieWithParentVariable)
  const std::string parent = std::string(kDieWithParentVariable) + "=" + std::to_string(::getpid());
  std::vector<char*> env;
  for (char** e = environ; *e != nullptr; ++e) {
    if (std::strncmp(*e, kDieWithParentVariable, std::strlen(kDieWithParentVariable)) != 0) env.push_back(*e);
  }
  env.push_back(const_cast<char*>(parent.c_str()));
  env.push_back(nullptr);
  // its own process group: a Ctrl-C at the terminal reaches only the grid, which forwards it
  // once (a child's second signal ends it at once, not resumably)
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attr, 0);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv[0].c_str(), &actions, &attr, args.data(), env.data());
  posix_spawnattr_destroy(&attr);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw Error("cannot start a training process: " + std::string(std::strerror(rc)));
  return pid;
}

}  // namespace

void StopWithParentGrid() {
  const char* value = std::getenv(kDieWithParentVariable);
  if (value == nullptr) return;
  const pid_t parent = static_cast<pid_t>(std::strtol(value, nullptr, 10));
  ::prctl(PR_SET_PDEATHSIG, SIGTERM);
  if (::getppid() != parent) std::raise(SIGTERM);  // the grid died before the request
}

namespace {

// One RunTrainingProcesses call: the runs' statuses, the queue of runs to start, and the
// children running now.
class TrainingBatch {
 public:
  TrainingBatch(const std::vector<GridRun>& runs, int jobs, const std::vector<std::string>& plugin_dirs,
                std::filesystem::path log_dir, const std::function<void(const RunStatuses&)>& changed)
      : runs_(runs), jobs_(jobs), plugin_dirs_(plugin_dirs), log_dir_(std::move(log_dir)), changed_(changed) {}

  RunStatuses Run(bool& interrupted) {
    host::CreateFolder(log_dir_, "log folder");
    g_grid_interrupted = false;
    Classify();
    changed_(status_);
    std::printf("%zu runs, %zu to run or resume, %zu finished\n", runs_.size(), queue_.size(),
                static_cast<size_t>(std::count(states_.begin(), states_.end(), GridRunState::kFinished)));
    FlushOutput(stdout);
    const ScopedStopSignals handlers(OnGridSignal);  // the caller's (tune's) are back afterwards
    bool forwarded = false;
    while (next_ < queue_.size() || !running_.empty()) {
      LaunchWhileRoom();
      changed_(status_);
      if (g_grid_interrupted && !forwarded) {
        for (const auto& [pid, child] : running_) ::kill(pid, SIGINT);  // each stops resumably
        forwarded = true;
      }
      if (running_.empty()) break;
      int wstatus = 0;
      const pid_t pid = ::waitpid(-1, &wstatus, 0);
      if (pid < 0) {
        if (errno == EINTR) continue;
        throw Error(std::string("waiting for training processes failed: ") + std::strerror(errno));
      }
      Reap(pid, wstatus);
    }
    changed_(status_);
    interrupted = g_grid_interrupted;
    return status_;
  }

 private:
  void Record(size_t i, host::RunState state) {
    status_[i] = host::RunStatus{runs_[i].name, runs_[i].dir, state, {}, {}, {}, {}};
  }

  // Each run's first status; the runs to start or resume join the queue.
  void Classify() {
    status_.resize(runs_.size());
    for (const GridRun& run : runs_) states_.push_back(experiment::StateOf(run));
    for (size_t i = 0; i < runs_.size(); ++i) {
      if (states_[i] == GridRunState::kFinished) {
        Record(i, host::RunState::kFinished);
      } else if (states_[i] == GridRunState::kBlocked) {
        Record(i, host::RunState::kFailed);
        status_[i].message = experiment::BlockedReason(runs_[i]);
      } else if (states_[i] == GridRunState::kResume && HeldByAnotherProcess(runs_[i].dir)) {
        Record(i, host::RunState::kRunningElsewhere);
        status_[i].message = "another safe-rl-bench process holds its lock";
      } else {
        Record(i, host::RunState::kPending);
        queue_.push_back(i);
      }
    }
  }

  void LaunchWhileRoom() {
    while (!g_grid_interrupted && next_ < queue_.size() && static_cast<int>(running_.size()) < jobs_) {
      const size_t i = queue_[next_++];
      const pid_t pid = Spawn(TrainCommand(runs_[i], states_[i], plugin_dirs_), LogPath(log_dir_, runs_[i]));
      running_[pid] = Child{i, std::chrono::steady_clock::now()};
      Record(i, host::RunState::kRunning);
      status_[i].pid = pid;
    }
  }

  // Records how the child `pid` ended (a process that is not one of ours is ignored).
  void Reap(pid_t pid, int wstatus) {
    const auto it = running_.find(pid);
    if (it == running_.end()) return;
    const size_t i = it->second.index;
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - it->second.start).count();
    running_.erase(it);
    const int code = WIFEXITED(wstatus) ? WEXITSTATUS(wstatus) : 128 + WTERMSIG(wstatus);
    ++done_;
    const char* name = runs_[i].name.c_str();
    if (code == 0 && experiment::StateOf(runs_[i]) == GridRunState::kFinished) {
      Record(i, host::RunState::kFinished);
      status_[i].seconds = seconds;
      std::printf("[%zu/%zu] finished %s (%.0f s)\n", done_, queue_.size(), name, seconds);
    } else if (g_grid_interrupted) {
      Record(i, host::RunState::kStopped);
      status_[i].exit_code = code;
      std::printf("[%zu/%zu] stopped %s (resumable)\n", done_, queue_.size(), name);
    } else {
      Record(i, host::RunState::kFailed);
      status_[i].exit_code = code;
      status_[i].message = FailureMessage(runs_[i], LogPath(log_dir_, runs_[i]), code);
      std::printf("[%zu/%zu] FAILED %s: %s\n", done_, queue_.size(), name, status_[i].message.c_str());
    }
    FlushOutput(stdout);
  }

  const std::vector<GridRun>& runs_;
  const int jobs_;
  const std::vector<std::string>& plugin_dirs_;
  const std::filesystem::path log_dir_;
  const std::function<void(const RunStatuses&)>& changed_;
  RunStatuses status_;
  std::vector<GridRunState> states_;
  std::vector<size_t> queue_;
  std::map<pid_t, Child> running_;
  size_t next_ = 0, done_ = 0;
};

}  // namespace

RunStatuses RunTrainingProcesses(const std::vector<GridRun>& runs, int jobs,
                                 const std::vector<std::string>& plugin_dirs, const std::filesystem::path& log_dir,
                                 const std::function<void(const RunStatuses&)>& changed, bool& interrupted) {
  return TrainingBatch(runs, jobs, plugin_dirs, log_dir, changed).Run(interrupted);
}

}  // namespace srl::app
