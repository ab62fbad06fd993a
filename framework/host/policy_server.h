// The host's implementation of srl_policy_service: the C callbacks an algorithm plugin
// uses to evaluate, differentiate and step the host's policy on the current batch.
#ifndef SRL_HOST_POLICY_SERVER_H_
#define SRL_HOST_POLICY_SERVER_H_

#include "framework/core/adam.h"
#include "framework/core/policy.h"
#include "framework/core/rng.h"
#include "srl/abi/srl_algo.h"

namespace srl::host {

// The batch the policy is evaluated on: sample i is column i of each matrix.
struct PolicyBatch {
  const Eigen::MatrixXd* obs = nullptr;          // obs_dim x N, normalized
  const Eigen::MatrixXd* actions = nullptr;      // action_dim x N
  const Eigen::MatrixXd* old_outputs = nullptr;  // distribution outputs at sampling time
  Eigen::VectorXd old_log_std;                   // Gaussian log-std at sampling time
};

class PolicyServer {
 public:
  PolicyServer(Policy<double>& policy, Adam<double>& optimizer, Rng& rng)
      : policy_(policy), optimizer_(optimizer), rng_(rng) {}

  // Points the service at this iteration's batch and learning rate.
  void Bind(const PolicyBatch& batch, double learning_rate);

  // The C table; valid while this object lives. Calls evaluate at the current theta.
  srl_policy_service service();

  // Whole-batch means at the current theta: KL to the sampling policy and entropy.
  void BatchMeans(double& kl, double& entropy);

 private:
  static int64_t NumParams(void* ctx);
  static srl_status GetParams(void* ctx, double* out, srl_error* err);
  static srl_status SetParams(void* ctx, const double* params, srl_error* err);
  static srl_status Evaluate(void* ctx, const int64_t* indices, int64_t count, double* logp,
                             double* kl, double* entropy, srl_error* err);
  static srl_status Backward(void* ctx, const int64_t* indices, int64_t count, const double* dlogp,
                             const double* dkl, double* grad, srl_error* err);
  static srl_status FisherVectorProduct(void* ctx, const int64_t* indices, int64_t count,
                                        const double* v, double damping, double* out, srl_error* err);
  static srl_status OptimizerStep(void* ctx, const double* grad, srl_error* err);
  static srl_status Permutation(void* ctx, int64_t* out, int64_t count, srl_error* err);

  // Copies the selected columns into the gather buffers; throws on bad indices.
  void Gather(const int64_t* indices, int64_t count);

  Policy<double>& policy_;
  Adam<double>& optimizer_;
  Rng& rng_;
  PolicyBatch batch_;
  double learning_rate_ = 0.0;
  Eigen::MatrixXd obs_, actions_, old_outputs_;
  AlignedVector<double> in_, out_;  // aligned copies of the caller's vectors
};

}  // namespace srl::host

#endif  // SRL_HOST_POLICY_SERVER_H_
