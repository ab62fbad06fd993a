#include "policy_server.h"

#include <cmath>
#include <numeric>
#include <string>

#include "srl/sdk/status.h"

namespace srl::host {
namespace {

PolicyServer& Self(void* ctx) { return *static_cast<PolicyServer*>(ctx); }

void CheckFinite(const double* values, int64_t n, const char* what) {
  for (int64_t i = 0; i < n; ++i) {
    if (!std::isfinite(values[i])) {
      throw sdk::Error(SRL_ERR_NUMERIC, std::string(what) + "[" + std::to_string(i) + "] is not finite");
    }
  }
}

}  // namespace

void PolicyServer::Bind(const PolicyBatch& batch, double learning_rate) {
  batch_ = batch;
  learning_rate_ = learning_rate;
}

srl_policy_service PolicyServer::service() {
  return srl_policy_service{sizeof(srl_policy_service), this,     &NumParams, &GetParams,
                            &SetParams,                 &Evaluate, &Backward,  &FisherVectorProduct,
                            &OptimizerStep,             &Permutation};
}

void PolicyServer::Gather(const int64_t* indices, int64_t count) {
  const int64_t n = batch_.obs->cols();
  if (indices == nullptr || count <= 0) throw sdk::Error(SRL_ERR_INVALID_ARGUMENT, "empty index set");
  for (int64_t j = 0; j < count; ++j) {
    if (indices[j] < 0 || indices[j] >= n) {
      throw sdk::Error(SRL_ERR_INVALID_ARGUMENT, "sample index " + std::to_string(indices[j]) +
                                                     " outside the batch of " + std::to_string(n));
    }
  }
  const Eigen::Map<const Eigen::Matrix<int64_t, Eigen::Dynamic, 1>> idx(indices, count);
  obs_ = (*batch_.obs)(Eigen::all, idx);
  actions_ = (*batch_.actions)(Eigen::all, idx);
  old_outputs_ = (*batch_.old_outputs)(Eigen::all, idx);
}

void PolicyServer::BatchMeans(double& kl, double& entropy) {
  const int64_t n = batch_.obs->cols();
  Eigen::VectorXd k(n), e(n);
  policy_.Evaluate(*batch_.obs, *batch_.actions, *batch_.old_outputs, batch_.old_log_std, nullptr,
                   k.data(), e.data());
  kl = k.mean();
  entropy = e.mean();
}

int64_t PolicyServer::NumParams(void* ctx) { return Self(ctx).policy_.num_params(); }

srl_status PolicyServer::GetParams(void* ctx, double* out, srl_error* err) {
  return sdk::Guard(err, [&] {
    const auto& theta = Self(ctx).policy_.params();
    std::copy(theta.begin(), theta.end(), out);
  });
}

srl_status PolicyServer::SetParams(void* ctx, const double* params, srl_error* err) {
  return sdk::Guard(err, [&] {
    auto& theta = Self(ctx).policy_.params();
    CheckFinite(params, static_cast<int64_t>(theta.size()), "params");
    std::copy(params, params + theta.size(), theta.begin());
  });
}

srl_status PolicyServer::Evaluate(void* ctx, const int64_t* indices, int64_t count, double* logp,
                                  double* kl, double* entropy, srl_error* err) {
  return sdk::Guard(err, [&] {
    PolicyServer& s = Self(ctx);
    s.Gather(indices, count);
    s.policy_.Evaluate(s.obs_, s.actions_, s.old_outputs_, s.batch_.old_log_std, logp, kl, entropy);
  });
}

srl_status PolicyServer::Backward(void* ctx, const int64_t* indices, int64_t count,
                                  const double* dlogp, const double* dkl, double* grad,
                                  srl_error* err) {
  return sdk::Guard(err, [&] {
    PolicyServer& s = Self(ctx);
    s.Gather(indices, count);
    if (dlogp) CheckFinite(dlogp, count, "dlogp");
    if (dkl) CheckFinite(dkl, count, "dkl");
    s.out_.resize(s.policy_.num_params());
    s.policy_.Backward(s.obs_, s.actions_, s.old_outputs_, s.batch_.old_log_std, dlogp, dkl, s.out_.data());
    std::copy(s.out_.begin(), s.out_.end(), grad);
  });
}

srl_status PolicyServer::FisherVectorProduct(void* ctx, const int64_t* indices, int64_t count,
                                             const double* v, double damping, double* out,
                                             srl_error* err) {
  return sdk::Guard(err, [&] {
    PolicyServer& s = Self(ctx);
    s.Gather(indices, count);
    const int64_t n = s.policy_.num_params();
    CheckFinite(v, n, "v");
    s.in_.assign(v, v + n);
    s.out_.resize(n);
    s.policy_.FisherVectorProduct(s.obs_, s.in_.data(), s.out_.data());
    for (int64_t i = 0; i < n; ++i) out[i] = s.out_[i] + damping * v[i];
  });
}

srl_status PolicyServer::OptimizerStep(void* ctx, const double* grad, srl_error* err) {
  return sdk::Guard(err, [&] {
    PolicyServer& s = Self(ctx);
    CheckFinite(grad, s.policy_.num_params(), "grad");
    s.optimizer_.Step(s.policy_.params().data(), grad, s.learning_rate_);
  });
}

srl_status PolicyServer::Permutation(void* ctx, int64_t* out, int64_t count, srl_error* err) {
  return sdk::Guard(err, [&] {
    if (count < 0) throw sdk::Error(SRL_ERR_INVALID_ARGUMENT, "negative permutation size");
    std::iota(out, out + count, int64_t{0});
    // Fisher-Yates from the run's algorithm stream
    Rng& rng = Self(ctx).rng_;
    for (int64_t i = count - 1; i > 0; --i) std::swap(out[i], out[rng.Below(static_cast<uint64_t>(i) + 1)]);
  });
}

}  // namespace srl::host
