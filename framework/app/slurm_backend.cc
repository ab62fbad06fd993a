#include "slurm_backend.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>

#include "framework/host/checkpoint.h"
#include "framework/host/error.h"
#include "framework/host/json_file.h"
#include "framework/host/run_directory.h"
#include "framework/host/run_files.h"
#include "shell.h"
#include "training_processes.h"

namespace srl::app {
namespace {

using experiment::GridRun;
using experiment::GridRunState;
using host::Error;
using nlohmann::ordered_json;
namespace fs = std::filesystem;

constexpr const char* kSubmissionFormat = "safe-rl-bench slurm submission 1";

fs::path SlurmFolder(const fs::path& out) { return out / "slurm"; }
fs::path SubmissionPath(const fs::path& out) { return SlurmFolder(out) / "submission.json"; }

// The training command of a task, this binary by its absolute path (the nodes run it from
// the shared filesystem), with the run's own arguments as TrainCommand gives them.
std::vector<std::string> TaskCommand(const GridRun& run, GridRunState state,
                                     const std::vector<std::string>& plugin_dirs) {
  std::vector<std::string> argv = TrainCommand(run, state, plugin_dirs);
  argv.erase(argv.begin());  // "/proc/self/exe": the script names the binary
  return argv;
}

// The batch script of one submission: task i trains run `tasks[i]`, `train` while its
// directory holds no run and `train --resume` once it does.
//
// Why a task must stop is told by the signal that reaches its batch shell. The time limit's
// warning is USR1, sent to the batch shell alone (--signal=B:USR1@S): the script passes one
// TERM to the training process, which finishes its iteration, checkpoints and exits, and
// requeues the task, which resumes the run. A cancel (scancel, grid cancel) and a
// preemption are TERM, which Slurm sends to every process of the task, the training process
// included: that one signal stops the run resumably, and the script only waits for it and
// ends without a requeue, so a cancel stays a cancel (a preempted task is requeued by Slurm
// itself, with --requeue). Passing the TERM on as well would be a second signal, which ends
// the training process at once. The training process gets its batch shell's pid in
// kDieWithParentVariable, so a batch shell killed outright (scancel --batch --signal=KILL)
// still stops it. The traps are set before the run starts, so an early signal is not lost.
std::string BatchScript(const std::string& spec_path, const std::vector<const GridRun*>& tasks, const SlurmOptions& o,
                        const std::vector<std::string>& plugin_dirs, const fs::path& out) {
  std::ostringstream s;
  s << "#!/bin/bash\n"
    << "# safe-rl-bench grid " << spec_path << ": " << tasks.size() << " runs as one job array\n"
    << "#SBATCH --job-name=srl-grid\n"
    << "#SBATCH --array=0-" << tasks.size() - 1 << (o.max_concurrent > 0 ? "%" + std::to_string(o.max_concurrent) : "")
    << "\n"
    << "#SBATCH --cpus-per-task=" << o.cpus_per_run << "\n"
    << "#SBATCH --output=" << (out / "logs" / "slurm-%A_%a.log").string() << "\n"
    << "#SBATCH --open-mode=append\n"
    << "#SBATCH --requeue\n"
    << "#SBATCH --signal=B:USR1@" << o.signal_seconds << "\n";
  if (!o.partition.empty()) s << "#SBATCH --partition=" << o.partition << "\n";
  if (!o.time.empty()) s << "#SBATCH --time=" << o.time << "\n";
  s << "set -u\n"
    << "bin=" << ShellQuoted(fs::read_symlink("/proc/self/exe").string()) << "\n"
    << "grid=" << ShellQuoted(out.string()) << "\n"
    << "case \"$SLURM_ARRAY_TASK_ID\" in\n";
  for (size_t i = 0; i < tasks.size(); ++i) {
    s << "  " << i << ") dir=" << ShellQuoted(tasks[i]->dir.string()) << "; new=("
      << ShellCommandLine(TaskCommand(*tasks[i], GridRunState::kNew, plugin_dirs)) << ") ;;\n";
  }
  std::vector<std::string> resume;
  for (const std::string& d : plugin_dirs) resume.insert(resume.end(), {"--plugin-dir", d});
  s << "  *) echo \"error: no run for array index $SLURM_ARRAY_TASK_ID\" >&2; exit 2 ;;\n"
    << "esac\n"
    << "probe=\"$grid/slurm/.writable-$SLURM_JOB_ID\"\n"
    << "if ! touch \"$probe\" 2> /dev/null; then\n"
    << "  echo \"error: the grid folder $grid is not writable from $(hostname)\" >&2\n"
    << "  exit 3\n"
    << "fi\n"
    << "rm -f \"$probe\"\n"
    << "child=\n"
    << "# the time limit's warning (USR1, to this shell alone): stop the run, then requeue the task\n"
    << "requeue() {\n"
    << "  if [ -n \"$child\" ]; then kill -TERM \"$child\" 2> /dev/null; wait \"$child\"; fi\n"
    << "  [ -f \"$dir/summary.json\" ] || scontrol requeue \"${SLURM_ARRAY_JOB_ID}_${SLURM_ARRAY_TASK_ID}\"\n"
    << "  exit 0\n"
    << "}\n"
    << "# a cancel or a preemption (TERM, which the training process got too): wait for it, no requeue\n"
    << "stopped() {\n"
    << "  if [ -n \"$child\" ]; then wait \"$child\"; fi\n"
    << "  exit 143\n"
    << "}\n"
    << "trap requeue USR1\n"
    << "trap stopped TERM\n"
    << "if [ -f \"$dir/config.json\" ]; then args=(" << ShellCommandLine(resume) << (resume.empty() ? "" : " ")
    << "train --resume \"$dir\"); else args=(\"${new[@]}\"); fi\n"
    << "echo \"task $SLURM_ARRAY_TASK_ID (restart ${SLURM_RESTART_COUNT:-0}) on $(hostname): $dir\"\n"
    << kDieWithParentVariable << "=$$ \"$bin\" \"${args[@]}\" &\n"
    << "child=$!\n"
    << "wait \"$child\"\n";
  return s.str();
}

// The next free submission-K folder.
fs::path NewSubmissionFolder(const fs::path& out) {
  for (int k = 1;; ++k) {
    const fs::path dir = SlurmFolder(out) / ("submission-" + std::to_string(k));
    std::error_code ec;
    if (!fs::exists(dir, ec)) {
      host::CreateFolder(dir, "submission folder");
      return dir;
    }
  }
}

// What a Slurm command that failed said: its error output, or its exit status.
std::string Complaint(const ShellResult& r) {
  return r.err.empty() ? "exit status " + std::to_string(r.status) : r.err.substr(0, r.err.find_last_not_of('\n') + 1);
}

void CheckWritable(const fs::path& out) {
  host::CreateFolder(out / "logs", "grid folder");
  host::CreateFolder(SlurmFolder(out), "grid folder");
  if (::access(SlurmFolder(out).c_str(), W_OK) != 0) {
    throw Error("grid folder '" + out.string() + "' cannot be written from this host");
  }
}

}  // namespace

std::optional<std::map<int, std::string>> QueuedTasks(const std::string& job_id) {
  if (FindOnPath("squeue").empty()) return std::nullopt;
  const ShellResult r = RunCapturing({"squeue", "-h", "-r", "-j", job_id, "-o", "%K %T"});
  std::map<int, std::string> tasks;
  // a job that left the queue is an error to squeue ("Invalid job id specified")
  if (r.status != 0) {
    if (r.err.find("Invalid job id") != std::string::npos) return tasks;
    return std::nullopt;
  }
  std::istringstream lines(r.out);
  int index;
  std::string state;
  while (lines >> index >> state) tasks[index] = state;
  return tasks;
}

std::optional<SlurmSubmission> ReadSlurmSubmission(const fs::path& out) {
  std::error_code ec;
  if (!fs::exists(SubmissionPath(out), ec)) return std::nullopt;
  const nlohmann::json doc = host::ReadJsonFileStrictly(SubmissionPath(out).string(), "Slurm submission record");
  if (!doc.is_object() || doc.value("format", "") != kSubmissionFormat || !doc.contains("job_id") ||
      !doc["job_id"].is_string() || !doc.contains("tasks") || !doc["tasks"].is_array()) {
    throw Error("'" + SubmissionPath(out).string() + "' is not a Slurm submission record of this build");
  }
  SlurmSubmission s;
  s.job_id = doc["job_id"].get<std::string>();
  s.script = doc.value("script", "");
  s.spec = doc.value("spec", "");
  s.seconds = doc.value("sbatch_seconds", 0.0);
  for (const auto& t : doc["tasks"]) s.task_runs.push_back(t.value("run", ""));
  return s;
}

void RefuseWhileQueued(const fs::path& out, const std::string& before) {
  const auto submission = ReadSlurmSubmission(out);
  if (!submission) return;
  const auto queued = QueuedTasks(submission->job_id);
  if (!queued || queued->empty()) return;
  const std::string grid = ShellQuoted(out.string());
  throw Error("Slurm job " + submission->job_id + " of this grid still has " + std::to_string(queued->size()) +
              " task(s) in the queue; wait for it (safe-rl-bench grid status " + grid +
              " --wait) or cancel it (safe-rl-bench grid cancel " + grid + ") before " + before);
}

int CancelSlurmGrid(const fs::path& out) {
  const auto submission = ReadSlurmSubmission(out);
  if (!submission) {
    throw Error("'" + out.string() + "' holds no Slurm submission (no slurm/submission.json); a local grid stops " +
                "with Ctrl-C or SIGTERM to its process");
  }
  const std::string& job = submission->job_id;
  if (FindOnPath("scancel").empty()) throw Error("grid cancel: no scancel on PATH (is this a Slurm submit host?)");
  const auto queued = QueuedTasks(job);
  if (!queued) throw Error("grid cancel: cannot ask squeue about Slurm job " + job);
  if (queued->empty()) {
    std::printf("grid cancel: Slurm job %s of %s has no task in the queue; nothing to cancel\n", job.c_str(),
                out.string().c_str());
    return 0;
  }
  const host::RunLock lock(host::RunPaths{out});  // no submission of this grid meanwhile
  size_t running = 0;
  for (const auto& [index, state] : *queued) running += state != "PENDING";
  // Slurm's own cancel: pending tasks leave the queue; every process of a running task gets
  // TERM (then KILL after the cluster's KillWait), which the batch script does not undo
  const ShellResult r = RunCapturing({"scancel", job});
  if (r.status != 0) throw Error("scancel " + job + " failed: " + Complaint(r));
  std::printf(
      "grid cancel: cancelled Slurm job %s: %zu running task(s) told to stop (SIGTERM: each run finishes its "
      "iteration and checkpoints), %zu pending task(s) removed\n",
      job.c_str(), running, queued->size() - running);
  std::fflush(stdout);

  // done once the tasks have left the queue and no training process holds its run's lock
  std::vector<host::RunStatus> statuses = host::ReadGridStatus(host::GridStatusPath(out));
  const std::set<std::string> cancelled(submission->task_runs.begin(), submission->task_runs.end());
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(5);
  const auto busy = [&] {
    const auto left = QueuedTasks(job);
    if (!left || !left->empty()) return true;
    return std::any_of(statuses.begin(), statuses.end(), [&](const host::RunStatus& st) {
      return cancelled.count(st.run) > 0 && HeldByAnotherProcess(st.dir);
    });
  };
  while (busy()) {
    if (std::chrono::steady_clock::now() > deadline) {
      throw Error("grid cancel: Slurm job " + job + " was cancelled, but a task or a training process is still " +
                  "stopping after 5 minutes; follow it with safe-rl-bench grid status " + ShellQuoted(out.string()));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
  }

  for (host::RunStatus& st : statuses) {
    const host::RunPaths paths{st.dir};
    std::error_code ec;
    if (!cancelled.count(st.run) || fs::exists(paths.summary(), ec)) continue;
    st.state = host::RunState::kStopped;
    st.pid.reset();
    st.message = "cancelled (grid cancel, Slurm job " + job + ")";
    std::printf("  %-12s %s\n", fs::exists(paths.config(), ec) ? "stopped" : "not started", st.run.c_str());
  }
  host::WriteFileAtomically(host::GridStatusPath(out),
                            host::GridStatusDocument(submission->spec, statuses).dump(2) + "\n");
  std::printf("grid cancel: every task has left the queue; submit the grid again (or run it here) to continue\n");
  return 0;
}

int SubmitGridToSlurm(const std::string& spec_path, const std::vector<GridRun>& runs,
                      const std::vector<GridRunState>& states, const SlurmOptions& o,
                      const std::vector<std::string>& plugin_dirs, const fs::path& out) {
  if (FindOnPath("sbatch").empty()) {
    throw Error("--backend slurm: no sbatch on PATH (is this a Slurm submit host? Debian: slurm-client)");
  }
  CheckWritable(out);
  const host::RunLock lock(host::RunPaths{out});  // one submission of this grid at a time
  RefuseWhileQueued(out, "submitting again");

  std::vector<const GridRun*> tasks;
  std::vector<host::RunStatus> statuses;
  for (size_t i = 0; i < runs.size(); ++i) {
    host::RunStatus s;
    s.run = runs[i].name;
    s.dir = runs[i].dir;
    if (states[i] == GridRunState::kFinished) {
      s.state = host::RunState::kFinished;
    } else if (states[i] == GridRunState::kBlocked) {
      s.state = host::RunState::kFailed;
      s.message = "the directory exists but holds no run (no config.json); left alone";
    } else {
      tasks.push_back(&runs[i]);
    }
    statuses.push_back(s);
  }
  if (tasks.empty()) {
    size_t finished = 0;
    for (const host::RunStatus& st : statuses) finished += st.state == host::RunState::kFinished;
    std::printf("grid: nothing to submit: %zu of %zu runs finished, the rest left alone\n", finished, runs.size());
    return 0;
  }

  const fs::path folder = NewSubmissionFolder(out);
  const fs::path script = folder / "job.sbatch";
  host::WriteFileAtomically(script, BatchScript(spec_path, tasks, o, plugin_dirs, out));
  std::vector<std::string> command{"sbatch", "--parsable"};
  command.insert(command.end(), o.sbatch_args.begin(), o.sbatch_args.end());
  command.push_back(script.string());
  const auto start = std::chrono::steady_clock::now();
  const ShellResult r = RunCapturing(command);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const std::string job_id = r.out.substr(0, r.out.find_first_of(";\n"));
  if (r.status != 0 || job_id.empty()) {
    throw Error("sbatch refused the grid (" + ShellCommandLine(command) + "): " + Complaint(r));
  }

  ordered_json task_list = ordered_json::array();
  for (size_t i = 0; i < tasks.size(); ++i) {
    task_list.push_back({{"index", i}, {"run", tasks[i]->name}, {"dir", tasks[i]->dir.string()}});
  }
  const ordered_json record = {{"format", kSubmissionFormat}, {"job_id", job_id},          {"spec", spec_path},
                               {"script", script.string()},   {"sbatch_command", command}, {"sbatch_seconds", seconds},
                               {"tasks", task_list}};
  host::WriteFileAtomically(folder / "submission.json", record.dump(2) + "\n");
  host::WriteFileAtomically(SubmissionPath(out), record.dump(2) + "\n");
  host::WriteFileAtomically(host::GridStatusPath(out), host::GridStatusDocument(spec_path, statuses).dump(2) + "\n");
  std::printf(
      "grid: submitted Slurm job %s: %zu of %zu runs as an array (sbatch took %.2f s); script %s\n"
      "follow it with: safe-rl-bench grid status %s; stop it with: safe-rl-bench grid cancel %s\n",
      job_id.c_str(), tasks.size(), runs.size(), seconds, script.string().c_str(), ShellQuoted(out.string()).c_str(),
      ShellQuoted(out.string()).c_str());
  return 0;
}

}  // namespace srl::app
