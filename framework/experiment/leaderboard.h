// Aggregation of finished runs into the leaderboard document ("safe-rl-bench leaderboard 4",
// docs/leaderboard.md): runs grouped by environment, cost convention, algorithm and setting,
// with per-seed final figures, their mean, std and bootstrap interval over seeds, constraint
// statistics and provenance, and optionally a reference algorithm compared with every other
// one on the same task (gain in final return, probability of improvement). Incomplete or corrupt run directories are
// listed as excluded, never averaged in.
#ifndef SRL_EXPERIMENT_LEADERBOARD_H_
#define SRL_EXPERIMENT_LEADERBOARD_H_

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace srl::experiment {

struct LeaderboardOptions {
  int window = 10;       // final figures: mean over each seed's last `window` iterations
  int resamples = 1000;  // bootstrap resamples of the seed means
  uint64_t bootstrap_seed = 0;
  std::string reference;  // algorithm compared with the others ("": no comparisons)
};

// Every run directory (one holding config.json) under each of `roots`, sorted; with those
// that may be one but cannot be read (an unreadable config.json or folder), which
// BuildLeaderboard leaves out with the reason.
std::vector<std::filesystem::path> FindRunDirectories(const std::vector<std::filesystem::path>& roots);

// The leaderboard of the runs in `dirs`.
nlohmann::ordered_json BuildLeaderboard(const std::vector<std::filesystem::path>& dirs,
                                        const LeaderboardOptions& options);

// The leaderboard as a markdown table (one row per group), followed by the excluded runs.
std::string LeaderboardMarkdown(const nlohmann::ordered_json& leaderboard);

}  // namespace srl::experiment

#endif  // SRL_EXPERIMENT_LEADERBOARD_H_
