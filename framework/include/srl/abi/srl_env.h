/* srl_env.h: the environment ABI. One instance is one stream of episodes; the host
 * vectorizes by creating several instances and stepping them on worker threads. */
#ifndef SRL_ABI_SRL_ENV_H_
#define SRL_ABI_SRL_ENV_H_

#include "srl/abi/srl_plugin.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct srl_env srl_env; /* opaque instance owned by the plugin */

typedef enum srl_space_kind {
  SRL_SPACE_BOX = 1,     /* real vector with per-dimension bounds */
  SRL_SPACE_DISCRETE = 2 /* one integer in [0, n), passed as a double */
} srl_space_kind;

typedef enum srl_obs_kind {
  SRL_OBS_VECTOR = 0, /* real vector */
  SRL_OBS_ONE_HOT = 1 /* one of obs_dim states: a 1 at its index, 0 elsewhere */
} srl_obs_kind;

/* What an instance observes and accepts. Arrays are owned by the instance and valid
 * until it is destroyed. */
typedef struct srl_env_spec {
  uint32_t struct_size;
  int32_t obs_dim;
  srl_space_kind action_kind;
  int32_t action_dim;        /* Box: vector length; Discrete: 1 */
  int32_t num_actions;       /* Discrete: n; Box: 0 */
  const double* action_low;  /* Box: action_dim values; Discrete: NULL */
  const double* action_high; /* Box: action_dim values; Discrete: NULL */
  int32_t time_limit;        /* steps after which an episode is truncated */
  double default_cost_limit; /* the limit this environment is usually run with */
  double default_cost_gamma; /* discount of the cost return that limit refers to */
  int32_t num_metrics;       /* named per-step metrics reported by step() */
  const char* const* metric_names;
  /* ABI 1.2: what the cost measures, a plain name (e.g. "focops" or "indicator" for the
   * MuJoCo speed tasks' two conventions). Results are grouped by it, since returns under
   * different costs are not comparable. NULL, or a plugin of ABI 1.0 or 1.1: "default". */
  const char* cost_label;
  /* ABI 1.5: SRL_OBS_ONE_HOT declares that every observation is one-hot (the host checks
   * it), so that a network's first layer can be an embedding lookup with the same
   * mathematics. 0, or a plugin of ABI 1.0 to 1.4: SRL_OBS_VECTOR. */
  int32_t obs_kind;
} srl_env_spec;

/* One transition. `obs` and `metrics` point to caller-owned arrays of obs_dim and
 * num_metrics doubles that step() fills. On terminated or truncated, `obs` holds the
 * final observation of the episode; the host calls reset() to start the next. */
typedef struct srl_step_result {
  double* obs;
  double* metrics;
  double reward;
  double cost;
  int32_t terminated; /* the MDP ended (no bootstrap) */
  int32_t truncated;  /* the time limit cut the episode (bootstrap from obs) */
} srl_step_result;

typedef struct srl_env_api {
  uint32_t struct_size;
  /* Creates an instance of component `name` with a complete JSON configuration. */
  srl_status (*create)(const char* name, const char* config_json, srl_env** out, srl_error* err);
  /* Destroys an instance; NULL is ignored. */
  void (*destroy)(srl_env* env);
  /* Fills `out` with the instance's spec. */
  srl_status (*spec)(const srl_env* env, srl_env_spec* out, srl_error* err);
  /* Starts an episode whose randomness comes from `seed`; writes obs_dim doubles. */
  srl_status (*reset)(srl_env* env, uint64_t seed, double* obs, srl_error* err);
  /* Applies `action` (action_len doubles) and fills `out`. A wrong action length or a
   * non-finite action is an error, not a silent fix; the host refuses a non-finite
   * observation, reward, cost or metric in the result and stops the run. */
  srl_status (*step)(srl_env* env, const double* action, int32_t action_len, srl_step_result* out, srl_error* err);
  /* ABI 1.4, optional: NULL (or a plugin of ABI 1.0 to 1.3) when the family cannot draw
   * itself. Draws the instance's current state (after reset or a step) as `width` x
   * `height` RGB pixels into `rgb` (width * height * 3 bytes, rows top to bottom). `camera`
   * names a camera of the environment, or is NULL or "" for its default view. An instance
   * that cannot render (a component of a family that can) returns SRL_ERR_STATE. */
  srl_status (*render)(srl_env* env, int32_t width, int32_t height, const char* camera, uint8_t* rgb, srl_error* err);
} srl_env_api;

#ifdef __cplusplus
}
#endif

#endif /* SRL_ABI_SRL_ENV_H_ */
