// The host's own configuration: the pipeline settings every algorithm shares, as a schema
// validated like a plugin's, and their typed view.
#ifndef SRL_HOST_HOST_CONFIG_H_
#define SRL_HOST_HOST_CONFIG_H_

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace srl::host {

// JSON schema of the host keys (same format as srl_component::config_schema).
const nlohmann::json& HostSchema();

struct HostConfig {
  uint64_t seed;
  int64_t iterations;
  int64_t steps_per_iteration;
  int num_envs;
  int threads;
  std::vector<int> hidden_sizes;
  double init_log_std;
  double gamma;
  double gae_lambda;
  double cost_gamma;             // resolved: the environment's default unless set
  double cost_limit;             // resolved: the environment's default unless set
  bool cost_return_window;       // cost_return "window": J_C over the score window
  bool cost_advantage_centered;  // cost_advantage "centered": not divided by their std
  double cost_gae_gamma;         // resolved: cost_gamma unless set
  bool truncation_bootstrap;
  bool normalize_obs;
  bool normalizer_per_batch;  // normalizer_update "per_batch": instances sampled independently
  bool embedding_lookup;
  double obs_clip;
  double obs_std_floor;
  double policy_lr;
  double critic_lr;
  bool lr_decay;
  int critic_epochs;
  bool critic_follows_policy;  // critic_schedule "policy_epochs"
  int critic_minibatch_size;
  double critic_l2;
  int score_window;
  int checkpoint_every;
  std::vector<int64_t> trace_iterations;
  std::vector<int64_t> keep_checkpoints;
  int64_t eval_every;  // 0: no evaluation during training
  int eval_episodes;

  // Reads a resolved host configuration; null cost keys take the environment's values.
  static HostConfig FromJson(const nlohmann::json& resolved, double env_cost_limit, double env_cost_gamma);
};

}  // namespace srl::host

#endif  // SRL_HOST_HOST_CONFIG_H_
