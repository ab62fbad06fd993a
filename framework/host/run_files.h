// The documents a run directory holds and a grid writes beside its runs, as typed records:
// config.json ("safe-rl-bench run 1"), summary.json ("safe-rl-bench summary 1"), error.json,
// the rows of progress.jsonl, and grid-status.json ("safe-rl-bench grid status 1"). Their
// key names, formats and versions live here and nowhere else: every writer (the trainer, the
// CLI, the grid) and every reader (resume, grid, tune, leaderboard) goes through this file.
// docs/architecture.md ("The run directory") describes the formats.
#ifndef SRL_HOST_RUN_FILES_H_
#define SRL_HOST_RUN_FILES_H_

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "error.h"

namespace srl::host {

inline constexpr const char* kRunConfigFormat = "safe-rl-bench run 1";
inline constexpr const char* kRunSummaryFormat = "safe-rl-bench summary 1";
inline constexpr const char* kGridStatusFormat = "safe-rl-bench grid status 1";

// A run file that cannot be used: absent (`missing()`), unreadable, not JSON, of another
// format, or lacking a field. The message names the file ("corrupt summary.json: iterations
// is not a number") and quotes no byte outside printable ASCII.
class RunFileError : public Error {
 public:
  RunFileError(const std::string& message, bool missing) : Error(message), missing_(missing) {}
  bool missing() const { return missing_; }

 private:
  bool missing_;
};

// One plugin component of a run, as config.json records it.
struct RunComponent {
  std::string name;    // the component ("focops", "hopper_speed")
  std::string plugin;  // the plugin that provides it ("mujoco")
  std::string plugin_version = "unknown";
  std::string library;    // the shared library's file name
  nlohmann::json config;  // its resolved configuration (an object)
};

// config.json: what a run is, written once when it starts.
struct RunConfigFile {
  std::string host_commit = "unknown";  // the host build that started the run
  nlohmann::json machine;               // MachineDescription(); null in runs that predate it
  nlohmann::json build;                 // BuildDescription(); null in runs that predate it
  std::string abi;                      // "MAJOR.MINOR" of the host's ABI
  RunComponent algo, env;
  nlohmann::json host;  // the resolved host settings (an object with "seed")
  // what the host derived from the plugins' defaults and the environment's spec
  double cost_limit = 0, cost_gamma = 0;
  // what the cost measures, as the environment's spec labels it (ABI 1.2). For runs recorded
  // before the label: the environment configuration's "cost" where it is a string (the one
  // family with several conventions then, MuJoCo), else "default".
  std::string cost_label;
  int64_t obs_dim = 0;
  std::string action_space;  // "box" or "discrete"
  int64_t action_size = 0, time_limit = 0, policy_params = 0;
};

nlohmann::ordered_json RunConfigDocument(const RunConfigFile& config);
// Throws RunFileError naming the first missing or mistyped field.
RunConfigFile ParseRunConfig(const nlohmann::json& doc);
// Reads and parses `path` (a config.json); duplicate keys are refused. Throws RunFileError.
RunConfigFile ReadRunConfig(const std::filesystem::path& path);

// The columns of the last progress row that summary.json repeats under "final".
inline constexpr const char* kSummaryFinalColumns[] = {"Metrics/EpRet", "Metrics/EpCost",   "Metrics/EpCostSum",
                                                       "Metrics/EpLen", "Train/CostReturn", "Train/KL"};

// summary.json: a finished run's totals, written last; its presence marks the run finished.
struct RunSummaryFile {
  std::string algo, env;
  uint64_t seed = 0;
  int64_t iterations = 0, total_env_steps = 0;
  nlohmann::json env_config;
  double cost_limit = 0, cost_gamma = 0;
  nlohmann::ordered_json final;  // kSummaryFinalColumns of the last row (null where it had none)
  double cumulative_violation = 0, violation_rate = 0, cumulative_cost = 0, cost_rate = 0;
  double wall_time_s = 0, env_steps_per_s = 0, rollout_time_s = 0, update_time_s = 0;
  std::string host_commit = "unknown";
};

nlohmann::ordered_json RunSummaryDocument(const RunSummaryFile& summary);
// Throws RunFileError naming the first missing or mistyped field.
RunSummaryFile ParseRunSummary(const nlohmann::json& doc);
// Reads and parses `path` (a summary.json). Throws RunFileError.
RunSummaryFile ReadRunSummary(const std::filesystem::path& path);

// error.json: why the last session of a run stopped with an error (it stays resumable).
void WriteRunError(const std::filesystem::path& path, const std::string& message);
// The message of the error.json at `path`; nullopt when there is none or it is unreadable.
std::optional<std::string> ReadRunError(const std::filesystem::path& path);

// The longest row of progress.jsonl read (a row is a few KiB).
inline constexpr size_t kMaxProgressRowBytes = size_t{1} << 20;

// The rows of progress.jsonl at `path`, one JSON object per iteration, line N that of
// iteration N. Throws RunFileError ("no progress.jsonl", "corrupt progress.jsonl (line 3 is
// not JSON)", "... (line 3 is iteration 5)").
std::vector<nlohmann::json> ReadProgressRows(const std::filesystem::path& path);

// What a grid knows of one of its runs.
enum class RunState { kPending, kRunning, kRunningElsewhere, kFinished, kStopped, kFailed };
// "pending", "running", "running elsewhere", "finished", "stopped", "failed".
const char* RunStateName(RunState state);

// One run's entry in grid-status.json.
struct RunStatus {
  std::string run;  // its name in the grid ("cartsafe/ppo/seed-0")
  std::filesystem::path dir;
  RunState state = RunState::kPending;
  std::optional<int64_t> pid;     // while running
  std::optional<double> seconds;  // how long its process ran, once finished
  std::optional<int> exit_code;   // of a stopped or failed process
  std::string message;            // why it failed or was left alone; "" otherwise
};

// A grid's status file in its output folder `out`: OUT/grid-status.json.
std::filesystem::path GridStatusPath(const std::filesystem::path& out);
// grid-status.json: every run of the grid made from the spec file `spec`.
nlohmann::ordered_json GridStatusDocument(const std::string& spec, const std::vector<RunStatus>& runs);
// The runs of the grid-status.json at `path` (run, dir, state, pid and message as recorded).
// Throws RunFileError naming the first missing or mistyped field.
std::vector<RunStatus> ReadGridStatus(const std::filesystem::path& path);

}  // namespace srl::host

#endif  // SRL_HOST_RUN_FILES_H_
