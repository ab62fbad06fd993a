// The Slurm backend of `grid`: a grid's unfinished runs submitted as one job array, each
// task running `safe-rl-bench train` (or `train --resume`) for its run directory on a
// filesystem the nodes share, and `grid cancel`, which stops such a submission. A task
// warned of its time limit stops its run resumably and puts itself back in the queue; a
// cancelled or preempted task stops its run resumably and is not requeued by the script.
#ifndef SRL_APP_SLURM_BACKEND_H_
#define SRL_APP_SLURM_BACKEND_H_

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "framework/experiment/grid_spec.h"

namespace srl::app {

struct SlurmOptions {
  std::string partition;  // "" : the cluster's default
  std::string time;       // sbatch --time; "" : the partition's default
  int cpus_per_run = 1;
  int max_concurrent = 0;                // tasks at a time (--array=...%M); 0: as many as Slurm runs
  int signal_seconds = 120;              // --signal=B:USR1@N: the warning before the time limit
  std::vector<std::string> sbatch_args;  // passed to sbatch as they are
};

// One submission of a grid, as OUT/slurm/submission.json records it.
struct SlurmSubmission {
  std::string job_id;
  std::string spec;                    // the spec file it was submitted from
  std::filesystem::path script;        // the sbatch script, kept to inspect or resubmit by hand
  std::vector<std::string> task_runs;  // array index -> run name
  double seconds = 0;                  // how long sbatch took
};

// Submits the runs whose state is kNew or kResume and records the submission; prints the job
// id and how to follow it. Returns 0 (also when there is nothing to submit). Throws Error:
// no sbatch on PATH, a grid folder that cannot be written, a submission of this grid still
// in the queue, sbatch's refusal (its message passed on).
int SubmitGridToSlurm(const std::string& spec_path, const std::vector<experiment::GridRun>& runs,
                      const std::vector<experiment::GridRunState>& states, const SlurmOptions& options,
                      const std::vector<std::string>& plugin_dirs, const std::filesystem::path& out);

// The latest submission recorded in grid folder `out`; nullopt when it was never submitted.
std::optional<SlurmSubmission> ReadSlurmSubmission(const std::filesystem::path& out);

// Throws Error when the latest submission recorded in grid folder `out` still has tasks in
// Slurm's queue, naming the job and how to wait for it or cancel it; `before` ends the
// message ("submitting again"). Does nothing when squeue cannot be asked.
void RefuseWhileQueued(const std::filesystem::path& out, const std::string& before);

// `safe-rl-bench grid cancel OUT`: cancels the job array of the latest submission in grid
// folder `out` (scancel: pending tasks leave the queue; each running task's training process
// gets SIGTERM, finishes its iteration, checkpoints and exits resumably), waits until the
// tasks have left the queue and no process holds their runs' locks, records the runs as
// stopped in grid-status.json and prints what it did. Returns 0 (also when nothing was
// queued). Throws Error: no submission in `out`, no squeue or scancel, scancel's refusal, a
// task still in the queue after the wait.
int CancelSlurmGrid(const std::filesystem::path& out);

// The scheduler's state of each task of job `job_id` still in its queue (index -> "PENDING",
// "RUNNING", ...), from squeue; nullopt when squeue cannot be asked.
std::optional<std::map<int, std::string>> QueuedTasks(const std::string& job_id);

}  // namespace srl::app

#endif  // SRL_APP_SLURM_BACKEND_H_
