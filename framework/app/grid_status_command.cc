#include "grid_status_command.h"

#include <signal.h>

#include <chrono>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <thread>
#include <vector>

#include "framework/host/error.h"
#include "framework/host/run_directory.h"
#include "framework/host/run_files.h"
#include "slurm_backend.h"
#include "training_processes.h"

namespace srl::app {
namespace {

using host::Error;
using nlohmann::ordered_json;
namespace fs = std::filesystem;

// One run as the report shows it.
struct RunReport {
  std::string run, dir, state, message, scheduler;  // scheduler: the Slurm task's state, if queued
};

// Where run `r` stands now: its files first, then who is meant to run it.
RunReport Look(const host::RunStatus& r, const std::optional<std::string>& queued, bool grid_alive) {
  RunReport report{r.run, r.dir.string(), "", "", queued.value_or("")};
  const host::RunPaths paths{r.dir};
  std::error_code ec;
  if (fs::exists(paths.summary(), ec)) {
    report.state = "finished";
  } else if (queued) {
    report.state = *queued == "RUNNING" || *queued == "COMPLETING" ? "running" : "pending";
  } else if (r.state == host::RunState::kRunning && r.pid && grid_alive && ::kill(static_cast<pid_t>(*r.pid), 0) == 0) {
    report.state = "running";
  } else if (HeldByAnotherProcess(r.dir)) {  // neither the grid nor Slurm runs it, yet a process writes it
    report.state = "running elsewhere";
    report.message = "another safe-rl-bench process holds its lock";
  } else if (const auto error = host::ReadRunError(paths.error())) {
    report.state = "failed";
    report.message = *error;
  } else if (r.state == host::RunState::kFailed) {
    report.state = "failed";
    report.message = r.message;
  } else if (fs::exists(paths.config(), ec)) {
    report.state = grid_alive ? "pending" : "stopped";
    if (!grid_alive) {  // with why it stopped, where that was recorded (grid cancel)
      const std::string why = r.state == host::RunState::kStopped && !r.message.empty() ? r.message + "; " : "";
      report.message = why + "resumable: run the grid again or safe-rl-bench train --resume " + r.dir.string();
    }
  } else {
    report.state = grid_alive ? "pending" : "not started";
  }
  return report;
}

struct Report {
  std::string backend, job_id;
  std::vector<RunReport> runs;
  std::map<std::string, int> counts;
  bool active = false;  // a run is running or pending
};

Report Build(const fs::path& out) {
  Report report;
  const std::vector<host::RunStatus> recorded = host::ReadGridStatus(host::GridStatusPath(out));
  const std::optional<SlurmSubmission> submission = ReadSlurmSubmission(out);
  std::map<std::string, std::string> queued;  // run name -> task state
  if (submission) {
    report.backend = "slurm";
    report.job_id = submission->job_id;
    if (const auto tasks = QueuedTasks(submission->job_id)) {
      for (const auto& [index, state] : *tasks) {
        if (index >= 0 && static_cast<size_t>(index) < submission->task_runs.size()) {
          queued[submission->task_runs[index]] = state;
        }
      }
    }
  } else {
    report.backend = "local";
  }
  // the local grid process holds the grid folder's lock for its life
  const bool grid_alive = !submission && HeldByAnotherProcess(out);
  for (const host::RunStatus& r : recorded) {
    const auto it = queued.find(r.run);
    RunReport run = Look(r, it == queued.end() ? std::nullopt : std::optional<std::string>(it->second), grid_alive);
    ++report.counts[run.state];
    report.active = report.active || run.state == "running" || run.state == "pending";
    report.runs.push_back(std::move(run));
  }
  return report;
}

void Print(const fs::path& out, const Report& r, bool json) {
  if (json) {
    ordered_json runs = ordered_json::array();
    for (const RunReport& run : r.runs) {
      ordered_json entry{{"run", run.run}, {"dir", run.dir}, {"state", run.state}};
      if (!run.message.empty()) entry["message"] = run.message;
      if (!run.scheduler.empty()) entry["scheduler_state"] = run.scheduler;
      runs.push_back(std::move(entry));
    }
    ordered_json doc{{"format", "safe-rl-bench grid report 1"}, {"out", out.string()}, {"backend", r.backend}};
    if (!r.job_id.empty()) doc["job_id"] = r.job_id;
    doc["counts"] = r.counts;
    doc["runs"] = runs;
    std::printf("%s\n", doc.dump(2).c_str());
    return;
  }
  std::string counts;
  for (const auto& [state, n] : r.counts) counts += (counts.empty() ? "" : ", ") + std::to_string(n) + " " + state;
  std::printf("grid %s (%s%s): %zu runs: %s\n", out.string().c_str(), r.backend.c_str(),
              r.job_id.empty() ? "" : (" job " + r.job_id).c_str(), r.runs.size(), counts.c_str());
  for (const RunReport& run : r.runs) {
    std::string note = run.scheduler.empty() ? "" : " [Slurm: " + run.scheduler + "]";
    if (!run.message.empty()) note += ": " + run.message;
    std::printf("  %-12s %s%s\n", run.state.c_str(), run.run.c_str(), note.c_str());
  }
}

}  // namespace

int RunGridStatus(const GridStatusRequest& request) {
  std::error_code ec;
  if (!fs::exists(host::GridStatusPath(request.out), ec)) {
    throw Error("'" + request.out.string() + "' holds no grid (no grid-status.json; run or submit the grid first)");
  }
  Report report = Build(request.out);
  while (request.wait && report.active) {
    std::this_thread::sleep_for(std::chrono::duration<double>(request.interval_seconds));
    report = Build(request.out);
  }
  Print(request.out, report, request.json);
  if (!request.wait) return 0;
  return report.counts["finished"] == static_cast<int>(report.runs.size()) ? 0 : 1;
}

}  // namespace srl::app
