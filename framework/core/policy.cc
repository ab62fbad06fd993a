#include "policy.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace srl {
namespace {

template <typename T>
constexpr T kHalfLog2Pi = static_cast<T>(0.91893853320467274178);  // 0.5 * log(2 pi)

// log of the softmax of one column, stably.
template <typename T, typename Col>
Eigen::Matrix<T, Eigen::Dynamic, 1> LogSoftmax(const Col& logits) {
  const T max = logits.maxCoeff();
  const T lse = max + std::log((logits.array() - max).exp().sum());
  return logits.array() - lse;
}

}  // namespace

template <typename T>
Policy<T>::Policy(ActionKind kind, int obs_dim, int action_size, const std::vector<int>& hidden, T init_log_std,
                  bool one_hot_obs)
    : kind_(kind),
      net_(
          [&] {
            std::vector<int> sizes{obs_dim};
            sizes.insert(sizes.end(), hidden.begin(), hidden.end());
            sizes.push_back(action_size);
            return sizes;
          }(),
          one_hot_obs),
      init_log_std_(init_log_std),
      theta_(net_.num_params() + (kind == ActionKind::kGaussian ? action_size : 0), T(0)) {}

template <typename T>
void Policy<T>::Initialize(Rng& rng) {
  net_.Initialize(rng, T(0.1), theta_.data());
  std::fill(theta_.begin() + net_.num_params(), theta_.end(), init_log_std_);
}

template <typename T>
typename Policy<T>::Vector Policy<T>::log_std() const {
  const int64_t n = num_params() - net_.num_params();
  return Eigen::Map<const Vector>(theta_.data() + net_.num_params(), n);
}

template <typename T>
void Policy<T>::Sample(const Eigen::Ref<const Matrix>& obs, std::span<Rng> rngs, Matrix& actions, Vector& logp,
                       Matrix& outputs) {
  cache_valid_ = false;  // one sampling step is too small to be worth caching
  outputs = net_.Forward(theta_.data(), obs, ws_);
  const Eigen::Index batch = obs.cols();
  actions.resize(action_dim(), batch);
  logp.resize(batch);
  if (kind_ == ActionKind::kGaussian) {
    const Vector ls = log_std();
    for (Eigen::Index j = 0; j < batch; ++j) {
      T lp = 0;
      for (Eigen::Index d = 0; d < ls.size(); ++d) {
        const T eps = static_cast<T>(rngs[j].Normal());
        actions(d, j) = outputs(d, j) + std::exp(ls[d]) * eps;
        lp += -T(0.5) * eps * eps - ls[d] - kHalfLog2Pi<T>;
      }
      logp[j] = lp;
    }
    return;
  }
  for (Eigen::Index j = 0; j < batch; ++j) {
    const Vector lp = LogSoftmax<T>(outputs.col(j));
    // inverse CDF; the last action absorbs rounding
    const double u = rngs[j].Uniform();
    double cumulative = 0;
    Eigen::Index a = lp.size() - 1;
    for (Eigen::Index k = 0; k + 1 < lp.size(); ++k) {
      cumulative += std::exp(static_cast<double>(lp[k]));
      if (u < cumulative) {
        a = k;
        break;
      }
    }
    actions(0, j) = static_cast<T>(a);
    logp[j] = lp[a];
  }
}

template <typename T>
void Policy<T>::Evaluate(const Eigen::Ref<const Matrix>& obs, const Eigen::Ref<const Matrix>& actions,
                         const Eigen::Ref<const Matrix>& old_outputs, const Vector& old_log_std, T* logp, T* kl,
                         T* entropy) {
  const Matrix& out = CachedForward(obs);
  const Eigen::Index batch = obs.cols();
  if (kind_ == ActionKind::kGaussian) {
    const Vector ls = log_std();
    const T ent = (ls.array() + T(0.5) + kHalfLog2Pi<T>).sum();
    const Vector inv_var_old = (-T(2) * old_log_std.array()).exp();
    const Vector var_ratio = (T(2) * (ls - old_log_std).array()).exp();
    const T kl_std = (old_log_std - ls).sum() + T(0.5) * (var_ratio.array() - T(1)).sum();
    for (Eigen::Index j = 0; j < batch; ++j) {
      if (logp) {
        const auto z = ((actions.col(j) - out.col(j)).array() * (-ls.array()).exp());
        logp[j] = (-T(0.5) * z.square() - ls.array() - kHalfLog2Pi<T>).sum();
      }
      if (kl) {
        kl[j] = kl_std + T(0.5) * ((out.col(j) - old_outputs.col(j)).array().square() * inv_var_old.array()).sum();
      }
      if (entropy) entropy[j] = ent;
    }
    return;
  }
  for (Eigen::Index j = 0; j < batch; ++j) {
    const Vector lp = LogSoftmax<T>(out.col(j));
    const Vector p = lp.array().exp();
    if (logp) logp[j] = lp[static_cast<Eigen::Index>(actions(0, j))];
    if (kl) kl[j] = (p.array() * (lp - LogSoftmax<T>(old_outputs.col(j))).array()).sum();
    if (entropy) entropy[j] = -(p.array() * lp.array()).sum();
  }
}

template <typename T>
void Policy<T>::Backward(const Eigen::Ref<const Matrix>& obs, const Eigen::Ref<const Matrix>& actions,
                         const Eigen::Ref<const Matrix>& old_outputs, const Vector& old_log_std, const T* dlogp,
                         const T* dkl, T* grad) {
  std::fill(grad, grad + num_params(), T(0));
  const Matrix& out = CachedForward(obs);
  const Eigen::Index batch = obs.cols();
  dout_.setZero(out.rows(), batch);
  if (kind_ == ActionKind::kGaussian) {
    const Vector ls = log_std();
    const Vector inv_var = (-T(2) * ls.array()).exp();
    const Vector inv_var_old = (-T(2) * old_log_std.array()).exp();
    const Vector var_ratio = (T(2) * (ls - old_log_std).array()).exp();
    Eigen::Map<Vector> dls(grad + net_.num_params(), ls.size());
    for (Eigen::Index j = 0; j < batch; ++j) {
      const T cl = dlogp ? dlogp[j] : T(0);
      const T ck = dkl ? dkl[j] : T(0);
      const auto diff = (actions.col(j) - out.col(j)).array();
      // d logp / d mean = (a - mu) / var; d logp / d log_std = z^2 - 1
      // d kl / d mean = (mu - mu_old) / var_old; d kl / d log_std = var / var_old - 1
      dout_.col(j) = cl * diff * inv_var.array() + ck * (out.col(j) - old_outputs.col(j)).array() * inv_var_old.array();
      dls.array() += cl * (diff.square() * inv_var.array() - T(1)) + ck * (var_ratio.array() - T(1));
    }
  } else {
    for (Eigen::Index j = 0; j < batch; ++j) {
      const Vector lp = LogSoftmax<T>(out.col(j));
      const Vector p = lp.array().exp();
      const T cl = dlogp ? dlogp[j] : T(0);
      const T ck = dkl ? dkl[j] : T(0);
      // d logp_a / d z = onehot(a) - p; d kl / d z = p (log p - log p_old - kl)
      Vector g = -cl * p;
      g[static_cast<Eigen::Index>(actions(0, j))] += cl;
      if (ck != T(0)) {
        const Vector log_ratio = lp - LogSoftmax<T>(old_outputs.col(j));
        const T kl = (p.array() * log_ratio.array()).sum();
        g.array() += ck * p.array() * (log_ratio.array() - kl);
      }
      dout_.col(j) = g;
    }
  }
  net_.Backward(theta_.data(), dout_, ws_, grad);
}

template <typename T>
void Policy<T>::FisherVectorProduct(const Eigen::Ref<const Matrix>& obs, const T* v, T* out) {
  std::fill(out, out + num_params(), T(0));
  const Matrix& outputs = CachedForward(obs);
  const Eigen::Index batch = obs.cols();
  const T inv_batch = T(1) / static_cast<T>(batch);
  net_.Jvp(theta_.data(), v, ws_, tangent_);
  if (kind_ == ActionKind::kGaussian) {
    // metric of a Gaussian in (mean, log_std): diag(1 / var) and 2, no cross terms
    const Vector inv_var = (-T(2) * log_std().array()).exp();
    dout_ = (tangent_.array().colwise() * inv_var.array()) * inv_batch;
    for (int64_t i = net_.num_params(); i < num_params(); ++i) out[i] = T(2) * v[i];
  } else {
    // metric of a Categorical in logits: diag(p) - p p^T
    dout_.resize(outputs.rows(), batch);
    for (Eigen::Index j = 0; j < batch; ++j) {
      const Vector p = LogSoftmax<T>(outputs.col(j)).array().exp();
      const T pt = p.dot(tangent_.col(j));
      dout_.col(j) = (p.array() * (tangent_.col(j).array() - pt)) * inv_batch;
    }
  }
  net_.Backward(theta_.data(), dout_, ws_, out);
}

template <typename T>
const typename Policy<T>::Matrix& Policy<T>::CachedForward(const Eigen::Ref<const Matrix>& obs) {
  const auto net_params = static_cast<size_t>(net_.num_params());
  const bool hit = cache_valid_ && cached_obs_.rows() == obs.rows() && cached_obs_.cols() == obs.cols() &&
                   cached_obs_ == obs && std::equal(theta_.begin(), theta_.begin() + net_params, cached_theta_.begin());
  if (hit) return ws_.activations.back();
  const Matrix& out = net_.Forward(theta_.data(), obs, ws_);
  cached_obs_ = obs;
  cached_theta_.assign(theta_.begin(), theta_.begin() + net_params);
  cache_valid_ = true;
  return out;
}

template class Policy<float>;
template class Policy<double>;

}  // namespace srl
