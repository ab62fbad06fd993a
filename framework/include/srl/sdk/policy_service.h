// C++ view of the host's policy service: the same calls as srl_policy_service, on
// std::vector, throwing srl::sdk::Error when the host reports a failure.
#ifndef SRL_SDK_POLICY_SERVICE_H_
#define SRL_SDK_POLICY_SERVICE_H_

#include <cstdint>
#include <span>
#include <vector>

#include "srl/abi/srl_algo.h"
#include "srl/sdk/status.h"

namespace srl::sdk {

class PolicyService {
 public:
  explicit PolicyService(const srl_policy_service& service) : s_(service) {}

  int64_t num_params() const { return s_.num_params(s_.ctx); }

  std::vector<double> GetParams() const {
    std::vector<double> theta(num_params());
    Check([&](srl_error* e) { return s_.get_params(s_.ctx, theta.data(), e); });
    return theta;
  }
  void SetParams(std::span<const double> theta) const {
    Check([&](srl_error* e) { return s_.set_params(s_.ctx, theta.data(), e); });
  }

  // Per-sample log-prob, KL to pi_k and entropy at the current theta; spans may be empty.
  void Evaluate(std::span<const int64_t> indices, std::span<double> logp, std::span<double> kl,
                std::span<double> entropy) const {
    Check([&](srl_error* e) {
      return s_.evaluate(s_.ctx, indices.data(), static_cast<int64_t>(indices.size()),
                         logp.empty() ? nullptr : logp.data(), kl.empty() ? nullptr : kl.data(),
                         entropy.empty() ? nullptr : entropy.data(), e);
    });
  }

  // Gradient of sum_j dlogp[j] logp_j + dkl[j] kl_j; either span may be empty.
  std::vector<double> Backward(std::span<const int64_t> indices, std::span<const double> dlogp,
                               std::span<const double> dkl) const {
    std::vector<double> grad(num_params());
    Check([&](srl_error* e) {
      return s_.backward(s_.ctx, indices.data(), static_cast<int64_t>(indices.size()),
                         dlogp.empty() ? nullptr : dlogp.data(), dkl.empty() ? nullptr : dkl.data(), grad.data(), e);
    });
    return grad;
  }

  // (Fisher of the mean KL + damping I) v.
  std::vector<double> FisherVectorProduct(std::span<const int64_t> indices, std::span<const double> v,
                                          double damping) const {
    std::vector<double> out(num_params());
    Check([&](srl_error* e) {
      return s_.fisher_vector_product(s_.ctx, indices.data(), static_cast<int64_t>(indices.size()), v.data(), damping,
                                      out.data(), e);
    });
    return out;
  }

  // One Adam step of the host's optimizer with gradient `grad` of a loss.
  void OptimizerStep(std::span<const double> grad) const {
    Check([&](srl_error* e) { return s_.optimizer_step(s_.ctx, grad.data(), e); });
  }

  // Per-sample KL(pi_theta || pi_ref) at the current theta, pi_ref being the policy with
  // parameters `reference` (num_params values), e.g. an intermediate policy (ABI 1.3).
  void KlTo(std::span<const int64_t> indices, std::span<const double> reference, std::span<double> kl) const {
    if (static_cast<int64_t>(reference.size()) != num_params() || kl.size() != indices.size()) {
      throw Error(SRL_ERR_INVALID_ARGUMENT,
                  "policy service: KlTo needs num_params reference values and one kl per index");
    }
    Check([&](srl_error* e) {
      return s_.kl_to(s_.ctx, indices.data(), static_cast<int64_t>(indices.size()), reference.data(), kl.data(), e);
    });
  }

  // Backward's gradient with the KL taken to pi_ref, the policy with parameters `reference`
  // (ABI 1.6): of sum_j (dlogp[j] logp_j + dkl[j] KL(pi_theta || pi_ref)_j).
  std::vector<double> BackwardTo(std::span<const int64_t> indices, std::span<const double> reference,
                                 std::span<const double> dlogp, std::span<const double> dkl) const {
    if (static_cast<int64_t>(reference.size()) != num_params()) {
      throw Error(SRL_ERR_INVALID_ARGUMENT, "policy service: BackwardTo needs num_params reference values");
    }
    std::vector<double> grad(static_cast<size_t>(num_params()));
    Check([&](srl_error* e) {
      return s_.backward_to(s_.ctx, indices.data(), static_cast<int64_t>(indices.size()), reference.data(),
                            dlogp.empty() ? nullptr : dlogp.data(), dkl.empty() ? nullptr : dkl.data(), grad.data(), e);
    });
    return grad;
  }

  // A seeded permutation of [0, count).
  std::vector<int64_t> Permutation(int64_t count) const {
    std::vector<int64_t> out(count);
    Check([&](srl_error* e) { return s_.permutation(s_.ctx, out.data(), count, e); });
    return out;
  }

 private:
  template <typename Call>
  static void Check(Call&& call) {
    char message[1024] = {0};
    srl_error err{message, sizeof(message)};
    const srl_status status = call(&err);
    if (status != SRL_OK) throw Error(status, std::string("policy service: ") + message);
  }

  srl_policy_service s_;
};

}  // namespace srl::sdk

#endif  // SRL_SDK_POLICY_SERVICE_H_
