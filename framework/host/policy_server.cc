#include "policy_server.h"

#include <cmath>
#include <numeric>
#include <span>
#include <string>

#include "framework/core/finite.h"
#include "framework/core/shuffle.h"
#include "srl/sdk/status.h"

namespace srl::host {
namespace {

void CheckFinite(const double* values, int64_t n, const char* what) {
  if (const auto i = FirstNonFinite(std::span<const double>(values, static_cast<size_t>(n)))) {
    throw sdk::Error(SRL_ERR_NUMERIC, std::string(what) + "[" + std::to_string(*i) + "] is not finite");
  }
}

template <typename T>
PolicyServer<T>& Self(void* ctx) {
  return *static_cast<PolicyServer<T>*>(ctx);
}

// `values` converted to T into `out` (null stays null).
template <typename T>
const T* Convert(const double* values, int64_t n, AlignedVector<T>& out) {
  if (values == nullptr) return nullptr;
  out.assign(values, values + n);
  return out.data();
}

}  // namespace

template <typename T>
void PolicyServer<T>::Bind(const PolicyBatch<T>& batch, double learning_rate) {
  batch_ = batch;
  learning_rate_ = learning_rate;
}

template <typename T>
srl_policy_service PolicyServer<T>::service() {
  return srl_policy_service{
      sizeof(srl_policy_service), this,           &NumParams,   &GetParams, &SetParams, &Evaluate, &Backward,
      &FisherVectorProduct,       &OptimizerStep, &Permutation, &KlTo,      &BackwardTo};
}

template <typename T>
void PolicyServer<T>::Gather(const int64_t* indices, int64_t count) {
  const int64_t n = batch_.obs->cols();
  if (indices == nullptr || count <= 0) throw sdk::Error(SRL_ERR_INVALID_ARGUMENT, "empty index set");
  for (int64_t j = 0; j < count; ++j) {
    if (indices[j] < 0 || indices[j] >= n) {
      throw sdk::Error(SRL_ERR_INVALID_ARGUMENT,
                       "sample index " + std::to_string(indices[j]) + " outside the batch of " + std::to_string(n));
    }
  }
  const Eigen::Map<const Eigen::Matrix<int64_t, Eigen::Dynamic, 1>> idx(indices, count);
  obs_ = (*batch_.obs)(Eigen::all, idx);
  actions_ = (*batch_.actions)(Eigen::all, idx);
  old_outputs_ = (*batch_.old_outputs)(Eigen::all, idx);
}

template <typename T>
void PolicyServer<T>::BatchMeans(double& kl, double& entropy) {
  const int64_t n = batch_.obs->cols();
  typename Policy<T>::Vector k(n), e(n);
  policy_.Evaluate(*batch_.obs, *batch_.actions, *batch_.old_outputs, batch_.old_log_std, nullptr, k.data(), e.data());
  kl = static_cast<double>(k.template cast<double>().mean());
  entropy = static_cast<double>(e.template cast<double>().mean());
}

template <typename T>
int64_t PolicyServer<T>::NumParams(void* ctx) {
  return Self<T>(ctx).policy_.num_params();
}

template <typename T>
srl_status PolicyServer<T>::GetParams(void* ctx, double* out, srl_error* err) {
  return sdk::Guard(err, [&] {
    const auto& theta = Self<T>(ctx).policy_.params();
    std::copy(theta.begin(), theta.end(), out);
  });
}

template <typename T>
srl_status PolicyServer<T>::SetParams(void* ctx, const double* params, srl_error* err) {
  return sdk::Guard(err, [&] {
    auto& theta = Self<T>(ctx).policy_.params();
    CheckFinite(params, static_cast<int64_t>(theta.size()), "params");
    std::copy(params, params + theta.size(), theta.begin());
  });
}

template <typename T>
srl_status PolicyServer<T>::Evaluate(void* ctx, const int64_t* indices, int64_t count, double* logp, double* kl,
                                     double* entropy, srl_error* err) {
  return sdk::Guard(err, [&] {
    PolicyServer& s = Self<T>(ctx);
    s.Gather(indices, count);
    for (auto* buffer : {&s.logp_, &s.kl_, &s.entropy_}) buffer->resize(count);
    s.policy_.Evaluate(s.obs_, s.actions_, s.old_outputs_, s.batch_.old_log_std, logp ? s.logp_.data() : nullptr,
                       kl ? s.kl_.data() : nullptr, entropy ? s.entropy_.data() : nullptr);
    if (logp) std::copy(s.logp_.begin(), s.logp_.end(), logp);
    if (kl) std::copy(s.kl_.begin(), s.kl_.end(), kl);
    if (entropy) std::copy(s.entropy_.begin(), s.entropy_.end(), entropy);
  });
}

template <typename T>
void PolicyServer<T>::BackwardAgainst(const Matrix& ref_outputs, const Vector& ref_log_std, int64_t count,
                                      const double* dlogp, const double* dkl, double* grad) {
  if (dlogp) CheckFinite(dlogp, count, "dlogp");
  if (dkl) CheckFinite(dkl, count, "dkl");
  const T* dlogp_t = Convert(dlogp, count, logp_);
  const T* dkl_t = Convert(dkl, count, kl_);
  out_.resize(policy_.num_params());
  policy_.Backward(obs_, actions_, ref_outputs, ref_log_std, dlogp_t, dkl_t, out_.data());
  std::copy(out_.begin(), out_.end(), grad);
}

template <typename T>
srl_status PolicyServer<T>::Backward(void* ctx, const int64_t* indices, int64_t count, const double* dlogp,
                                     const double* dkl, double* grad, srl_error* err) {
  return sdk::Guard(err, [&] {
    PolicyServer& s = Self<T>(ctx);
    s.Gather(indices, count);
    s.BackwardAgainst(s.old_outputs_, s.batch_.old_log_std, count, dlogp, dkl, grad);
  });
}

template <typename T>
srl_status PolicyServer<T>::FisherVectorProduct(void* ctx, const int64_t* indices, int64_t count, const double* v,
                                                double damping, double* out, srl_error* err) {
  return sdk::Guard(err, [&] {
    PolicyServer& s = Self<T>(ctx);
    s.Gather(indices, count);
    const int64_t n = s.policy_.num_params();
    CheckFinite(v, n, "v");
    s.out_.resize(n);
    s.policy_.FisherVectorProduct(s.obs_, Convert(v, n, s.in_), s.out_.data());
    for (int64_t i = 0; i < n; ++i) out[i] = static_cast<double>(s.out_[i]) + damping * v[i];
  });
}

template <typename T>
srl_status PolicyServer<T>::OptimizerStep(void* ctx, const double* grad, srl_error* err) {
  return sdk::Guard(err, [&] {
    PolicyServer& s = Self<T>(ctx);
    const int64_t n = s.policy_.num_params();
    CheckFinite(grad, n, "grad");
    s.optimizer_.Step(s.policy_.params().data(), Convert(grad, n, s.in_), s.learning_rate_);
  });
}

template <typename T>
srl_status PolicyServer<T>::Permutation(void* ctx, int64_t* out, int64_t count, srl_error* err) {
  return sdk::Guard(err, [&] {
    if (count < 0) throw sdk::Error(SRL_ERR_INVALID_ARGUMENT, "negative permutation size");
    std::iota(out, out + count, int64_t{0});
    Shuffle(std::span<int64_t>(out, static_cast<size_t>(count)), Self<T>(ctx).rng_);  // the algorithm stream
  });
}

template <typename T>
typename Policy<T>::Snapshot PolicyServer<T>::ReferenceDistribution(const double* reference) {
  AlignedVector<T>& theta = policy_.params();
  CheckFinite(reference, static_cast<int64_t>(theta.size()), "reference");
  // the network at the reference parameters, with theta put back afterwards whatever happens
  in_.assign(theta.begin(), theta.end());
  struct Restore {
    AlignedVector<T>& theta;
    const AlignedVector<T>& saved;
    ~Restore() { std::copy(saved.begin(), saved.end(), theta.begin()); }
  };
  const Restore restore{theta, in_};
  std::copy(reference, reference + theta.size(), theta.begin());
  return policy_.Distribution(obs_);
}

template <typename T>
srl_status PolicyServer<T>::KlTo(void* ctx, const int64_t* indices, int64_t count, const double* reference, double* kl,
                                 srl_error* err) {
  return sdk::Guard(err, [&] {
    PolicyServer& s = Self<T>(ctx);
    s.Gather(indices, count);
    const typename Policy<T>::Snapshot ref = s.ReferenceDistribution(reference);
    s.kl_.resize(count);
    s.policy_.Evaluate(s.obs_, s.actions_, ref.outputs, ref.log_std, nullptr, s.kl_.data(), nullptr);
    std::copy(s.kl_.begin(), s.kl_.end(), kl);
  });
}

template <typename T>
srl_status PolicyServer<T>::BackwardTo(void* ctx, const int64_t* indices, int64_t count, const double* reference,
                                       const double* dlogp, const double* dkl, double* grad, srl_error* err) {
  return sdk::Guard(err, [&] {
    PolicyServer& s = Self<T>(ctx);
    s.Gather(indices, count);
    const typename Policy<T>::Snapshot ref = s.ReferenceDistribution(reference);
    s.BackwardAgainst(ref.outputs, ref.log_std, count, dlogp, dkl, grad);
  });
}

template class PolicyServer<float>;
template class PolicyServer<double>;

}  // namespace srl::host
