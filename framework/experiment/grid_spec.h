// Experiment grids: a JSON spec naming environments, algorithms, seeds and configuration
// overrides, expanded into one run per combination with a fixed directory layout
//   <out>/<env label>/[<setting label>/]<algo label>/seed-<s>
// so that a grid can be re-run to skip finished runs and resume interrupted ones.
#ifndef SRL_EXPERIMENT_GRID_SPEC_H_
#define SRL_EXPERIMENT_GRID_SPEC_H_

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace srl::experiment {

// One run of a grid: what `safe-rl-bench train` gets.
struct GridRun {
  std::string algo, env;
  uint64_t seed = 0;
  // --set overrides in application order (host key, algo.KEY or env.KEY -> JSON value)
  std::vector<std::pair<std::string, nlohmann::json>> sets;
  std::filesystem::path dir;
  std::string name;  // "<env label>/[<setting>/]<algo label>/seed-<s>", for logs and reports
};

// Where a run of the grid stands on disk.
enum class GridRunState {
  kNew,       // no directory yet
  kFinished,  // summary.json present
  kResume,    // started (config.json present) but unfinished: continue with --resume
  kBlocked,   // something that holds no run is there (a folder without config.json, a file, a
              // symbolic link that loops or leads nowhere): left alone
};

// A spec's seed list: a non-empty array of distinct non-negative integers. Messages start
// with `spec_name` (e.g. "tune spec") or `what` (the list, e.g. "grid spec: \"seeds\"").
std::vector<uint64_t> ReadSeeds(const nlohmann::json& list, const std::string& spec_name, const std::string& what);

// The most runs a grid spec may make (docs/experiments.md): a larger spec is refused before
// any run is listed.
inline constexpr int64_t kMaxGridRuns = 100000;

// Parses and expands a spec (format "safe-rl-bench grid 1"); throws Error naming the problem,
// and one of more than kMaxGridRuns runs with their number.
// Relative `out` paths are taken relative to `base`.
std::vector<GridRun> ExpandGrid(const nlohmann::json& spec, const std::filesystem::path& base);

// The output root of a spec.
std::filesystem::path GridOutput(const nlohmann::json& spec, const std::filesystem::path& base);

GridRunState StateOf(const GridRun& run);

// Why a kBlocked run is left alone, naming its path.
std::string BlockedReason(const GridRun& run);

// The user configuration `safe-rl-bench train` builds from the run's seed and settings.
nlohmann::json GridRunUserConfig(const GridRun& run);
const char* StateName(GridRunState state);

}  // namespace srl::experiment

#endif  // SRL_EXPERIMENT_GRID_SPEC_H_
