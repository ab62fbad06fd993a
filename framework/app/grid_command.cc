#include "grid_command.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "framework/host/checkpoint.h"
#include "framework/host/error.h"
#include "framework/host/grid_spec.h"

extern char** environ;

namespace srl::app {
namespace {

using host::Error;
using host::GridRun;
using host::GridRunState;
using nlohmann::json;

std::atomic<bool> g_grid_interrupted{false};
void OnGridSignal(int) { g_grid_interrupted = true; }

// The command line of one run's training process.
std::vector<std::string> TrainCommand(const GridRun& run, GridRunState state, const std::vector<std::string>& plugin_dirs) {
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

std::string Quoted(const std::vector<std::string>& argv) {
  std::string text = "safe-rl-bench";
  for (size_t i = 1; i < argv.size(); ++i) {
    const bool plain = argv[i].find_first_of(" \"'{}[]$\\*") == std::string::npos;
    text += " " + (plain ? argv[i] : "'" + argv[i] + "'");
  }
  return text;
}

// Why a run failed: its error.json, else the last "error:" line of its log.
std::string FailureMessage(const GridRun& run, const std::filesystem::path& log, int code) {
  try {
    const json e = json::parse(host::ReadFile(run.dir / "error.json"));
    return e.at("error").get<std::string>();
  } catch (const std::exception&) {
  }
  std::ifstream in(log);
  std::string line, last;
  while (std::getline(in, line)) {
    if (line.rfind("error:", 0) == 0) last = line.substr(7);
  }
  return last.empty() ? "exited with code " + std::to_string(code) : last;
}

std::filesystem::path LogPath(const std::filesystem::path& out, const GridRun& run) {
  std::string name = run.name;
  std::replace(name.begin(), name.end(), '/', '_');
  return out / "logs" / (name + ".log");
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
  // its own process group: a Ctrl-C at the terminal reaches only the grid, which forwards it
  // once (a child's second signal ends it at once, not resumably)
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attr, 0);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv[0].c_str(), &actions, &attr, args.data(), environ);
  posix_spawnattr_destroy(&attr);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw Error("cannot start a training process: " + std::string(std::strerror(rc)));
  return pid;
}

}  // namespace

int RunGrid(const std::string& spec_path, int jobs, bool dry_run, const std::vector<std::string>& plugin_dirs,
            const host::PluginRegistry& registry) {
  json spec;
  try {
    spec = json::parse(host::ReadFile(spec_path));
  } catch (const json::parse_error& e) {
    throw Error("malformed JSON in grid spec '" + spec_path + "': " + e.what());
  }
  const std::filesystem::path cwd = std::filesystem::current_path();
  const std::vector<GridRun> runs = host::ExpandGrid(spec, cwd);
  for (const GridRun& run : runs) {  // unknown names fail here, before anything starts
    registry.Find(SRL_KIND_ALGORITHM, run.algo);
    registry.Find(SRL_KIND_ENVIRONMENT, run.env);
  }
  const std::filesystem::path out = host::GridOutput(spec, cwd);

  std::vector<GridRunState> states;
  for (const GridRun& run : runs) states.push_back(host::StateOf(run));
  if (dry_run) {
    for (size_t i = 0; i < runs.size(); ++i) {
      const char* what = states[i] == GridRunState::kFinished ? "skip (finished)"
                         : states[i] == GridRunState::kResume ? "resume"
                         : states[i] == GridRunState::kBlocked ? "blocked (directory without config.json)"
                                                               : "run";
      std::printf("%-40s %s\n", what, states[i] == GridRunState::kFinished || states[i] == GridRunState::kBlocked
                                          ? runs[i].dir.string().c_str()
                                          : Quoted(TrainCommand(runs[i], states[i], plugin_dirs)).c_str());
    }
    return 0;
  }

  std::filesystem::create_directories(out / "logs");
  std::vector<json> status(runs.size());
  const auto record = [&](size_t i, const char* state, const json& extra) {
    status[i] = {{"run", runs[i].name}, {"dir", runs[i].dir.string()}, {"state", state}};
    if (!extra.is_null()) status[i].update(extra);  // `{}` is null, and update() refuses null
  };
  const auto write_status = [&] {
    host::WriteFileAtomically(out / "grid-status.json",
                              json{{"format", "safe-rl-bench grid status 1"}, {"spec", spec_path}, {"runs", status}}.dump(2) + "\n");
  };
  std::vector<size_t> queue;
  for (size_t i = 0; i < runs.size(); ++i) {
    if (states[i] == GridRunState::kFinished) {
      record(i, "finished", {});
    } else if (states[i] == GridRunState::kBlocked) {
      record(i, "failed", {{"message", "'" + runs[i].dir.string() + "' exists but holds no run (no config.json)"}});
    } else {
      record(i, "pending", {});
      queue.push_back(i);
    }
  }
  write_status();
  std::printf("grid: %zu runs, %zu to run or resume, %zu finished\n", runs.size(), queue.size(),
              static_cast<size_t>(std::count(states.begin(), states.end(), GridRunState::kFinished)));
  std::fflush(stdout);

  // without SA_RESTART (which std::signal sets), so that waitpid returns EINTR and the signal
  // is forwarded at once rather than when some run ends
  struct sigaction action = {};
  action.sa_handler = OnGridSignal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  std::map<pid_t, Child> running;
  size_t next = 0, done = 0;
  bool forwarded = false;
  while (next < queue.size() || !running.empty()) {
    while (!g_grid_interrupted && next < queue.size() && static_cast<int>(running.size()) < jobs) {
      const size_t i = queue[next++];
      const pid_t pid = Spawn(TrainCommand(runs[i], states[i], plugin_dirs), LogPath(out, runs[i]));
      running[pid] = Child{i, std::chrono::steady_clock::now()};
      record(i, "running", {{"pid", pid}});
    }
    write_status();
    if (g_grid_interrupted && !forwarded) {
      for (const auto& [pid, child] : running) ::kill(pid, SIGINT);  // each stops resumably
      forwarded = true;
    }
    if (running.empty()) break;
    int wstatus = 0;
    const pid_t pid = ::waitpid(-1, &wstatus, 0);
    if (pid < 0) {
      if (errno == EINTR) continue;
      throw Error(std::string("waiting for training processes failed: ") + std::strerror(errno));
    }
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const size_t i = it->second.index;
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - it->second.start).count();
    running.erase(it);
    const int code = WIFEXITED(wstatus) ? WEXITSTATUS(wstatus) : 128 + WTERMSIG(wstatus);
    ++done;
    if (code == 0 && host::StateOf(runs[i]) == GridRunState::kFinished) {
      record(i, "finished", {{"seconds", seconds}});
      std::printf("[%zu/%zu] finished %s (%.0f s)\n", done, queue.size(), runs[i].name.c_str(), seconds);
    } else if (g_grid_interrupted) {
      record(i, "stopped", {{"exit_code", code}});
      std::printf("[%zu/%zu] stopped %s (resumable)\n", done, queue.size(), runs[i].name.c_str());
    } else {
      const std::string message = FailureMessage(runs[i], LogPath(out, runs[i]), code);
      record(i, "failed", {{"exit_code", code}, {"message", message}});
      std::printf("[%zu/%zu] FAILED %s: %s\n", done, queue.size(), runs[i].name.c_str(), message.c_str());
    }
    std::fflush(stdout);
  }
  write_status();
  if (g_grid_interrupted) return 130;
  size_t failed = 0;
  for (const json& s : status) failed += s["state"] != "finished";
  if (failed > 0) {
    std::fprintf(stderr, "error: %zu of %zu runs did not finish; see %s\n", failed, runs.size(),
                 (out / "grid-status.json").string().c_str());
    return 1;
  }
  std::printf("grid: all %zu runs finished\n", runs.size());
  return 0;
}

}  // namespace srl::app
