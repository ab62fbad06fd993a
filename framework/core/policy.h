// A stochastic policy: an MLP that outputs the parameters of a diagonal Gaussian (with a
// state-independent learnable log-std) or of a Categorical (logits), with log-probability,
// KL, entropy, their gradients and the Fisher-vector product, all on one flat theta.
#ifndef SRL_CORE_POLICY_H_
#define SRL_CORE_POLICY_H_

#include <span>
#include <vector>

#include "aligned_vector.h"
#include "mlp.h"
#include "srl/sdk/rng.h"

namespace srl {

enum class ActionKind { kGaussian, kCategorical };

template <typename T>
class Policy {
 public:
  using Matrix = typename Mlp<T>::Matrix;
  using Vector = Eigen::Matrix<T, Eigen::Dynamic, 1>;

  // The policy's distribution at sampling time: net outputs (out_dim x B) and log-std.
  struct Snapshot {
    Matrix outputs;
    Vector log_std;  // Gaussian only; empty for Categorical
  };

  // Gaussian: `action_size` is the action dimension; Categorical: the number of actions.
  // With `one_hot_obs` observations are state indices, one row (see Mlp's one-hot input).
  Policy(ActionKind kind, int obs_dim, int action_size, const std::vector<int>& hidden, T init_log_std,
         bool one_hot_obs = false);

  ActionKind kind() const { return kind_; }
  int obs_dim() const { return net_.input_dim(); }
  // Values per action: the dimension (Gaussian) or 1 (Categorical).
  int action_dim() const { return kind_ == ActionKind::kGaussian ? net_.output_dim() : 1; }
  int64_t num_params() const { return static_cast<int64_t>(theta_.size()); }
  // The network's layer sizes {obs_dim, hidden..., outputs}; its parameters come first in
  // params(), per layer W (out x in, column-major) then b; the log-std follows (Gaussian).
  const std::vector<int>& layer_sizes() const { return net_.sizes(); }
  AlignedVector<T>& params() { return theta_; }
  const AlignedVector<T>& params() const { return theta_; }

  // Initial theta: network per Mlp::Initialize with output scale 0.1, log-std as given.
  void Initialize(Rng& rng);

  // Draws one action per column of `obs` (obs_dim x B) using rngs[j] for column j; writes
  // actions (action_dim x B), their log-probs (B), and the distribution outputs (out x B).
  void Sample(const Eigen::Ref<const Matrix>& obs, std::span<Rng> rngs, Matrix& actions, Vector& logp, Matrix& outputs);

  // Current log-std (Gaussian); empty for Categorical.
  Vector log_std() const;

  // The distribution at the current theta on the columns of `obs` (obs_dim x B): the
  // network's outputs and the log-std, as Evaluate takes them for the policy it compares to.
  Snapshot Distribution(const Eigen::Ref<const Matrix>& obs) { return {CachedForward(obs), log_std()}; }

  // Per column: log pi(a|s), KL(pi_theta || old), entropy. Null outputs are skipped.
  void Evaluate(const Eigen::Ref<const Matrix>& obs, const Eigen::Ref<const Matrix>& actions,
                const Eigen::Ref<const Matrix>& old_outputs, const Vector& old_log_std, T* logp, T* kl, T* entropy);

  // Gradient of sum_j (dlogp[j] logp_j + dkl[j] kl_j); null coefficients count as zero.
  // Writes num_params values into `grad`.
  void Backward(const Eigen::Ref<const Matrix>& obs, const Eigen::Ref<const Matrix>& actions,
                const Eigen::Ref<const Matrix>& old_outputs, const Vector& old_log_std, const T* dlogp, const T* dkl,
                T* grad);

  // Fisher information of the current policy, averaged over the columns of `obs`,
  // applied to v: the Hessian of the mean KL(pi_theta_k || pi_theta) at theta = theta_k.
  void FisherVectorProduct(const Eigen::Ref<const Matrix>& obs, const T* v, T* out);

 private:
  // The network's outputs on `obs` at the current theta, through a one-entry cache: a
  // Backward or Fisher-vector product on the samples just evaluated, at the same theta,
  // reuses the activations instead of running the network again.
  const Matrix& CachedForward(const Eigen::Ref<const Matrix>& obs);

  ActionKind kind_;
  Mlp<T> net_;
  T init_log_std_;
  AlignedVector<T> theta_;  // network parameters, then log-std (Gaussian)
  typename Mlp<T>::Workspace ws_;
  Matrix dout_, tangent_;
  bool cache_valid_ = false;  // ws_ holds the network's pass on cached_obs_ at cached_theta_
  Matrix cached_obs_;
  AlignedVector<T> cached_theta_;
};

extern template class Policy<float>;
extern template class Policy<double>;

}  // namespace srl

#endif  // SRL_CORE_POLICY_H_
