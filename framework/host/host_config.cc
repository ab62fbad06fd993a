#include "host_config.h"

#include "error.h"

namespace srl::host {

const nlohmann::json& HostSchema() {
  static const nlohmann::json schema = nlohmann::json::parse(R"json({
    "seed": {"type": "integer", "default": 0, "min": 0, "max": 9223372036854775807, "doc": "run seed; every random stream derives from it"},
    "iterations": {"type": "integer", "default": 500, "min": 1, "max": 100000000, "doc": "policy updates K"},
    "steps_per_iteration": {"type": "integer", "default": 2048, "min": 1, "max": 10000000, "doc": "environment steps N per batch"},
    "num_envs": {"type": "integer", "default": 1, "min": 1, "max": 4096, "doc": "environment instances V; each runs N/V steps per iteration from a reset"},
    "threads": {"type": "integer", "default": 1, "min": 1, "max": 256, "doc": "worker threads: they step the environments (with normalizer_update per_batch each runs its instances for the whole batch), and a second one fits the critics beside the policy update (critic_schedule fixed) or one critic beside the other after it (policy_epochs)"},
    "hidden_sizes": {"type": "integer_array", "default": [64, 64], "min": 1, "max": 4096, "doc": "hidden layer widths of the policy and both critics"},
    "init_log_std": {"type": "number", "default": -0.5, "min": -20, "max": 5, "doc": "initial log-std of a Gaussian policy"},
    "gamma": {"type": "number", "default": 0.99, "min": 0, "max": 1, "doc": "reward discount"},
    "gae_lambda": {"type": "number", "default": 0.95, "min": 0, "max": 1, "doc": "GAE lambda for reward and cost"},
    "cost_gamma": {"type": "number", "default": null, "nullable": true, "min": 0, "max": 1, "doc": "cost discount of J_C and the cost critic (null: the environment's)"},
    "cost_limit": {"type": "number", "default": null, "nullable": true, "doc": "constraint limit b (null: the environment's)"},
    "cost_return": {"type": "string", "default": "batch", "choices": ["batch", "window"], "doc": "J_C the algorithm is given: batch, the mean cost return of the episodes that ended in the batch (else of the window, else of the episodes the batch cut); window, the mean over the score window after this batch's episodes joined it (OmniSafe's multipliers read it so)"},
    "cost_advantage": {"type": "string", "default": "standardized", "choices": ["standardized", "centered"], "doc": "cost advantages as the update takes them: standardized like the reward's, or only centred (OmniSafe's)"},
    "cost_gae_gamma": {"type": "number", "default": null, "nullable": true, "min": 0, "max": 1, "doc": "discount of the cost critic's targets and the cost advantages (null: cost_gamma; OmniSafe uses the reward's gamma while J_C is undiscounted)"},
    "truncation": {"type": "string", "default": "bootstrap", "choices": ["bootstrap", "terminal"], "doc": "time-limit truncation bootstraps V(s_T) or is treated as terminal (FOCOPS reference code)"},
    "normalize_obs": {"type": "boolean", "default": true, "doc": "running mean/std observation normalization"},
    "normalizer_update": {"type": "string", "default": "per_step", "choices": ["per_step", "per_batch"], "doc": "per_step: one set of statistics, updated after every step of every instance (the reference's); per_batch: each instance adds its own observations to a copy, merged in instance order after the batch, so that each worker thread runs its instances for the whole batch"},
    "embedding_lookup": {"type": "boolean", "default": true, "doc": "with one-hot observations (an environment's obs_kind, ABI 1.5) that reach the networks as they are (normalize_obs false), the networks' first layer is an embedding lookup; false: the dense product (the same mathematics, to float rounding)"},
    "obs_clip": {"type": "number", "default": 5, "min": 0, "doc": "clip of normalized observations"},
    "obs_std_floor": {"type": "number", "default": 0.01, "min": 0, "doc": "floor of the normalizer's std (0: none; a dimension without spread is then only centred)"},
    "policy_lr": {"type": "number", "default": 0.0003, "min": 0, "doc": "Adam learning rate of the policy service's optimizer"},
    "critic_lr": {"type": "number", "default": 0.0003, "min": 0, "doc": "Adam learning rate of both critics"},
    "lr_decay": {"type": "boolean", "default": true, "doc": "decay learning rates linearly to 0 over the run"},
    "critic_epochs": {"type": "integer", "default": 10, "min": 0, "max": 1000, "doc": "passes over the batch per critic fit (with critic_schedule policy_epochs: for algorithms that report no epoch count)"},
    "critic_schedule": {"type": "string", "default": "policy_epochs", "choices": ["policy_epochs", "fixed"], "doc": "policy_epochs: after the update, as many passes as the algorithm's epochs stat (stops with its KL early stop, as the FOCOPS reference does); fixed: critic_epochs passes, beside the update when threads >= 2"},
    "critic_minibatch_size": {"type": "integer", "default": 64, "min": 1, "max": 10000000, "doc": "samples per critic step"},
    "critic_l2": {"type": "number", "default": 0.001, "min": 0, "doc": "L2 penalty on critic parameters"},
    "score_window": {"type": "integer", "default": 100, "min": 1, "max": 1000000, "doc": "finished episodes in the logged return/cost window"},
    "checkpoint_every": {"type": "integer", "default": 1, "min": 1, "max": 100000000, "doc": "iterations between checkpoints"},
    "trace_iterations": {"type": "integer_array", "default": [], "allow_empty": true, "min": 1, "max": 100000000, "doc": "iterations whose batch is written to traces/ as per-timestep metrics, masked by the episodes alive"},
    "keep_checkpoints": {"type": "integer_array", "default": [], "allow_empty": true, "min": 1, "max": 100000000, "doc": "iterations whose checkpoint is kept as checkpoint/iteration-K.bin besides the latest (eval --checkpoint K)"},
    "eval_every": {"type": "integer", "default": 0, "min": 0, "max": 100000000, "doc": "iterations between deterministic evaluations logged as Eval/* (and after the last); 0: none"},
    "eval_episodes": {"type": "integer", "default": 10, "min": 1, "max": 100000, "doc": "full episodes of each evaluation (eval_every)"}
  })json");
  return schema;
}

HostConfig HostConfig::FromJson(const nlohmann::json& c, double env_cost_limit, double env_cost_gamma) {
  HostConfig h;
  h.seed = c.at("seed").get<uint64_t>();
  h.iterations = c.at("iterations");
  h.steps_per_iteration = c.at("steps_per_iteration");
  h.num_envs = c.at("num_envs");
  h.threads = c.at("threads");
  h.hidden_sizes = c.at("hidden_sizes").get<std::vector<int>>();
  h.init_log_std = c.at("init_log_std");
  h.gamma = c.at("gamma");
  h.gae_lambda = c.at("gae_lambda");
  h.cost_gamma = c.at("cost_gamma").is_null() ? env_cost_gamma : c.at("cost_gamma").get<double>();
  h.cost_limit = c.at("cost_limit").is_null() ? env_cost_limit : c.at("cost_limit").get<double>();
  h.cost_return_window = c.at("cost_return") == "window";
  h.cost_advantage_centered = c.at("cost_advantage") == "centered";
  h.cost_gae_gamma = c.at("cost_gae_gamma").is_null() ? h.cost_gamma : c.at("cost_gae_gamma").get<double>();
  h.truncation_bootstrap = c.at("truncation") == "bootstrap";
  h.normalize_obs = c.at("normalize_obs");
  h.normalizer_per_batch = c.at("normalizer_update") == "per_batch";
  h.embedding_lookup = c.at("embedding_lookup");
  h.obs_clip = c.at("obs_clip");
  h.obs_std_floor = c.at("obs_std_floor");
  h.policy_lr = c.at("policy_lr");
  h.critic_lr = c.at("critic_lr");
  h.lr_decay = c.at("lr_decay");
  h.critic_epochs = c.at("critic_epochs");
  h.critic_follows_policy = c.at("critic_schedule") == "policy_epochs";
  h.critic_minibatch_size = c.at("critic_minibatch_size");
  h.critic_l2 = c.at("critic_l2");
  h.score_window = c.at("score_window");
  h.checkpoint_every = c.at("checkpoint_every");
  h.trace_iterations = c.at("trace_iterations").get<std::vector<int64_t>>();
  h.keep_checkpoints = c.at("keep_checkpoints").get<std::vector<int64_t>>();
  for (const auto& [key, list] :
       {std::pair{"trace_iterations", &h.trace_iterations}, std::pair{"keep_checkpoints", &h.keep_checkpoints}}) {
    for (int64_t k : *list) {
      if (k > h.iterations) {
        throw Error(std::string("host: ") + key + " has " + std::to_string(k) + ", beyond the run's " +
                    std::to_string(h.iterations) + " iterations");
      }
    }
  }
  h.eval_every = c.at("eval_every");
  h.eval_episodes = c.at("eval_episodes");
  if (h.steps_per_iteration % h.num_envs != 0) {
    throw Error("host: steps_per_iteration (" + std::to_string(h.steps_per_iteration) +
                ") must be a multiple of num_envs (" + std::to_string(h.num_envs) + ")");
  }
  return h;
}

}  // namespace srl::host
