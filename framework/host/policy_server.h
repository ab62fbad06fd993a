// The host's implementation of srl_policy_service: the C callbacks an algorithm plugin
// uses to evaluate, differentiate and step the host's policy on the current batch. The
// service speaks double; the policy computes in T (the host's NetScalar, or double in tests
// of the math) and values are converted at this boundary.
#ifndef SRL_HOST_POLICY_SERVER_H_
#define SRL_HOST_POLICY_SERVER_H_

#include "framework/core/adam.h"
#include "framework/core/policy.h"
#include "srl/abi/srl_algo.h"
#include "srl/sdk/rng.h"

namespace srl::host {

// The batch the policy is evaluated on: sample i is column i of each matrix.
template <typename T>
struct PolicyBatch {
  using Matrix = typename Policy<T>::Matrix;
  const Matrix* obs = nullptr;             // obs_dim x N, normalized
  const Matrix* actions = nullptr;         // action_dim x N
  const Matrix* old_outputs = nullptr;     // distribution outputs at sampling time
  typename Policy<T>::Vector old_log_std;  // Gaussian log-std at sampling time
};

template <typename T>
class PolicyServer {
 public:
  PolicyServer(Policy<T>& policy, Adam<T>& optimizer, Rng& rng) : policy_(policy), optimizer_(optimizer), rng_(rng) {}

  // Points the service at this iteration's batch and learning rate.
  void Bind(const PolicyBatch<T>& batch, double learning_rate);

  // The C table; valid while this object lives. Calls evaluate at the current theta.
  srl_policy_service service();

  // Whole-batch means at the current theta: KL to the sampling policy and entropy.
  void BatchMeans(double& kl, double& entropy);

 private:
  static int64_t NumParams(void* ctx);
  static srl_status GetParams(void* ctx, double* out, srl_error* err);
  static srl_status SetParams(void* ctx, const double* params, srl_error* err);
  static srl_status Evaluate(void* ctx, const int64_t* indices, int64_t count, double* logp, double* kl,
                             double* entropy, srl_error* err);
  static srl_status Backward(void* ctx, const int64_t* indices, int64_t count, const double* dlogp, const double* dkl,
                             double* grad, srl_error* err);
  static srl_status FisherVectorProduct(void* ctx, const int64_t* indices, int64_t count, const double* v,
                                        double damping, double* out, srl_error* err);
  static srl_status OptimizerStep(void* ctx, const double* grad, srl_error* err);
  static srl_status Permutation(void* ctx, int64_t* out, int64_t count, srl_error* err);
  static srl_status KlTo(void* ctx, const int64_t* indices, int64_t count, const double* reference, double* kl,
                         srl_error* err);
  static srl_status BackwardTo(void* ctx, const int64_t* indices, int64_t count, const double* reference,
                               const double* dlogp, const double* dkl, double* grad, srl_error* err);

  using Matrix = typename Policy<T>::Matrix;
  using Vector = typename Policy<T>::Vector;
  // The distribution of the policy with parameters `reference` on the gathered samples.
  typename Policy<T>::Snapshot ReferenceDistribution(const double* reference);
  // Backward's gradient on the gathered samples, the KL taken to the given distribution.
  void BackwardAgainst(const Matrix& ref_outputs, const Vector& ref_log_std, int64_t count, const double* dlogp,
                       const double* dkl, double* grad);

  // Copies the selected columns into the gather buffers; throws on bad indices.
  void Gather(const int64_t* indices, int64_t count);

  Policy<T>& policy_;
  Adam<T>& optimizer_;
  Rng& rng_;
  PolicyBatch<T> batch_;
  double learning_rate_ = 0.0;
  typename Policy<T>::Matrix obs_, actions_, old_outputs_;
  AlignedVector<T> in_, out_, logp_, kl_, entropy_;  // the caller's vectors, in T and aligned
};

extern template class PolicyServer<float>;
extern template class PolicyServer<double>;

}  // namespace srl::host

#endif  // SRL_HOST_POLICY_SERVER_H_
