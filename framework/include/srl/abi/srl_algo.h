/* srl_algo.h: the algorithm ABI. An algorithm owns only its policy-update rule; the host
 * owns sampling, networks, normalization, advantages and critics, and lends the plugin a
 * policy service that works on the flat parameter vector theta of its policy network. */
#ifndef SRL_ABI_SRL_ALGO_H_
#define SRL_ABI_SRL_ALGO_H_

#include "srl/abi/srl_plugin.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct srl_algo srl_algo; /* opaque instance owned by the plugin */

/* One iteration's data, sample i in [0, num_samples). Arrays are host-owned and valid
 * for the duration of update(). Advantages are standardized over the batch. */
typedef struct srl_batch {
  uint32_t struct_size;
  int64_t num_samples;
  const double* advantages;      /* reward advantage A_i */
  const double* cost_advantages; /* cost advantage Ac_i */
  const double* old_logp;        /* log pi_k(a_i|s_i) at sampling time */
  const double* returns;         /* reward critic targets */
  const double* cost_returns;    /* cost critic targets */
  double cost_return;            /* J_C: estimated cost return of pi_k */
  double cost_limit;             /* b */
  double mean_episode_length;    /* of the episodes that ended in the batch */
  int64_t iteration;             /* k, from 0 */
  int64_t num_iterations;        /* K */
  /* ABI 1.1: the GAE advantages before standardization, for update rules that need the
   * cost advantage in the units of J_C (CPO's linearized constraint). */
  const double* raw_advantages;
  const double* raw_cost_advantages;
  double cost_gamma; /* ABI 1.1: the discount of J_C (and of the cost advantages, unless the
                        host's cost_gae_gamma sets theirs apart) */
  /* ABI 1.3: the host's reward discount and GAE lambda (of both advantages), for update
   * rules that redo an estimate themselves */
  double gamma;
  double gae_lambda;
} srl_batch;

/* Host callbacks on the policy. `ctx` is passed back to every call. Index arrays select
 * samples of the current batch. Every evaluation is at the current parameters theta
 * against the sampling-time policy pi_k. */
typedef struct srl_policy_service {
  uint32_t struct_size;
  void* ctx;
  /* Length of theta. */
  int64_t (*num_params)(void* ctx);
  /* Copies theta into `out` (num_params doubles). */
  srl_status (*get_params)(void* ctx, double* out, srl_error* err);
  /* Sets theta from `params` (num_params doubles); non-finite values are refused. */
  srl_status (*set_params)(void* ctx, const double* params, srl_error* err);
  /* Per selected sample: log pi_theta(a|s), KL(pi_theta || pi_k) summed over action
   * dimensions, entropy of pi_theta. Any output pointer may be NULL. */
  srl_status (*evaluate)(void* ctx, const int64_t* indices, int64_t count, double* logp, double* kl, double* entropy,
                         srl_error* err);
  /* Gradient w.r.t. theta of sum_j (dlogp[j] * logp_j + dkl[j] * kl_j) over the selected
   * samples; `dlogp` or `dkl` may be NULL (treated as zero). Writes num_params doubles. */
  srl_status (*backward)(void* ctx, const int64_t* indices, int64_t count, const double* dlogp, const double* dkl,
                         double* grad, srl_error* err);
  /* Fisher information of pi_theta at the current theta, averaged over the selected
   * samples, applied to `v`, plus damping * v. While theta = theta_k (as in CPO) this is
   * the Hessian of mean_j KL(pi_k || pi_theta). Writes num_params doubles. */
  srl_status (*fisher_vector_product)(void* ctx, const int64_t* indices, int64_t count, const double* v, double damping,
                                      double* out, srl_error* err);
  /* One step of the host's Adam on theta with gradient `grad` (of a loss to minimize),
   * at the run's learning rate for this iteration (linear decay to 0). */
  srl_status (*optimizer_step)(void* ctx, const double* grad, srl_error* err);
  /* Writes a permutation of [0, count) drawn from the run's seeded algorithm stream. */
  srl_status (*permutation)(void* ctx, int64_t* out, int64_t count, srl_error* err);
  /* ABI 1.3: per selected sample, KL(pi_theta || pi_ref) summed over action dimensions,
   * where pi_ref is the policy with parameters `reference` (num_params doubles, e.g. an
   * intermediate policy the plugin keeps): evaluate's KL against any policy, not only pi_k. */
  srl_status (*kl_to)(void* ctx, const int64_t* indices, int64_t count, const double* reference, double* kl,
                      srl_error* err);
  /* ABI 1.6: backward with the KL taken to pi_ref (as kl_to) instead of pi_k: the gradient
   * w.r.t. theta of sum_j (dlogp[j] * logp_j + dkl[j] * KL(pi_theta || pi_ref)_j), e.g. the
   * pull toward an intermediate policy of CUP's projection. */
  srl_status (*backward_to)(void* ctx, const int64_t* indices, int64_t count, const double* reference,
                            const double* dlogp, const double* dkl, double* grad, srl_error* err);
} srl_policy_service;

typedef struct srl_algo_api {
  uint32_t struct_size;
  /* Creates an instance of component `name` with a complete JSON configuration. */
  srl_status (*create)(const char* name, const char* config_json, srl_algo** out, srl_error* err);
  /* Destroys an instance; NULL is ignored. */
  void (*destroy)(srl_algo* algo);
  /* Updates the policy for one iteration and writes a JSON object of named numeric
   * statistics (e.g. {"epochs": 7, "nu": 0.3}) into `stats`. One key is read by the host:
   * an integer "epochs", the passes over the batch the update made, which the critics
   * repeat under the host's critic_schedule "policy_epochs" (omit it for a single step). */
  srl_status (*update)(srl_algo* algo, const srl_batch* batch, const srl_policy_service* policy, srl_buffer* stats,
                       srl_error* err);
  /* Serializes the instance's own state (multipliers, counters) into `out`. */
  srl_status (*save_state)(const srl_algo* algo, srl_buffer* out, srl_error* err);
  /* Restores a state written by save_state. */
  srl_status (*load_state)(srl_algo* algo, const char* data, size_t size, srl_error* err);
} srl_algo_api;

#ifdef __cplusplus
}
#endif

#endif /* SRL_ABI_SRL_ALGO_H_ */
