// `safe-rl-bench eval RUN`: full episodes of a run's trained policy, deterministic (the
// Gaussian's mean, the likeliest choice) or sampled, with the run's frozen observation
// statistics, written to RUN/eval/<name>.json and shown as a short table.
#ifndef SRL_APP_EVAL_COMMAND_H_
#define SRL_APP_EVAL_COMMAND_H_

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "framework/host/plugin_registry.h"

namespace srl::app {

struct EvalRequest {
  std::string run;
  std::string checkpoint = "latest";  // or a kept iteration K
  std::string mode = "mean";          // or "sample"
  int episodes = 10;
  std::optional<uint64_t> seed;  // of the episode seeds and the sampled actions; the run's seed if absent
  nlohmann::json env_overrides = nlohmann::json::object();  // env settings instead of the run's
  std::string name;                                         // of eval/<name>.json; "<checkpoint>-<mode>" if empty
  std::string command_line;                                 // recorded in the file
};

// Returns 0; throws Error naming the problem (no run, no checkpoint, a refused setting, an
// unwritable eval folder).
int RunEval(const EvalRequest& request, const host::PluginRegistry& registry);

}  // namespace srl::app

#endif  // SRL_APP_EVAL_COMMAND_H_
