#include "mlp.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace srl {

template <typename T>
Mlp<T>::Mlp(std::vector<int> sizes, bool one_hot_input) : sizes_(std::move(sizes)), one_hot_input_(one_hot_input) {
  if (sizes_.size() < 2) throw std::invalid_argument("Mlp needs at least input and output sizes");
  for (size_t l = 0; l + 1 < sizes_.size(); ++l) {
    if (sizes_[l] <= 0 || sizes_[l + 1] <= 0) throw std::invalid_argument("Mlp sizes must be > 0");
    offsets_.push_back(num_params_);
    num_params_ += int64_t{sizes_[l + 1]} * sizes_[l] + sizes_[l + 1];
  }
}

template <typename T>
void Mlp<T>::Initialize(Rng& rng, T output_scale, T* params) const {
  const size_t layers = offsets_.size();
  for (size_t l = 0; l < layers; ++l) {
    const int in = sizes_[l], out = sizes_[l + 1];
    const double bound = 1.0 / std::sqrt(static_cast<double>(in));
    const bool last = l + 1 == layers;
    T* w = params + offsets_[l];
    for (int64_t i = 0; i < int64_t{in} * out; ++i) {
      const T value = static_cast<T>(rng.Uniform(-bound, bound));
      w[i] = last ? value * output_scale : value;
    }
    T* b = w + int64_t{in} * out;
    for (int i = 0; i < out; ++i) b[i] = last ? T(0) : static_cast<T>(rng.Uniform(-bound, bound));
  }
}

template <typename T>
void Mlp<T>::FirstLayer(const Eigen::Map<const Matrix>& w, const Eigen::Ref<const Matrix>& x, Workspace& ws) const {
  Matrix& a = ws.activations[1];
  if (!one_hot_input_) {
    ws.activations[0] = x;
    a.noalias() = w * ws.activations[0];
    return;
  }
  if (x.rows() != 1) throw std::invalid_argument("Mlp one-hot input needs one row of state indices");
  ws.activations[0].resize(0, 0);
  ws.hot.resize(static_cast<size_t>(x.cols()));
  a.resize(w.rows(), x.cols());
  for (Eigen::Index j = 0; j < x.cols(); ++j) {
    const T index = x(0, j);
    // in range before the conversion, which is undefined for a value out of range or NaN
    if (!(index >= T(0) && index < static_cast<T>(w.cols())) || std::floor(index) != index) {
      throw std::invalid_argument("Mlp one-hot input has a state index outside [0, " + std::to_string(w.cols()) + ")");
    }
    const auto k = static_cast<Eigen::Index>(index);
    ws.hot[static_cast<size_t>(j)] = k;
    a.col(j) = w.col(k);
  }
}

template <typename T>
const typename Mlp<T>::Matrix& Mlp<T>::Forward(const T* params, const Eigen::Ref<const Matrix>& x,
                                               Workspace& ws) const {
  const size_t layers = offsets_.size();
  ws.activations.resize(layers + 1);
  for (size_t l = 0; l < layers; ++l) {
    const int in = sizes_[l], out = sizes_[l + 1];
    Eigen::Map<const Matrix> w(params + offsets_[l], out, in);
    Eigen::Map<const Eigen::Matrix<T, Eigen::Dynamic, 1>> b(params + offsets_[l] + int64_t{in} * out, out);
    Matrix& a = ws.activations[l + 1];
    if (l == 0) {
      FirstLayer(w, x, ws);
    } else {
      a.noalias() = w * ws.activations[l];
    }
    a.colwise() += b;
    if (l + 1 < layers) a = a.array().tanh();
  }
  return ws.activations.back();
}

template <typename T>
void Mlp<T>::Backward(const T* params, const Eigen::Ref<const Matrix>& dout, Workspace& ws, T* grad) const {
  const size_t layers = offsets_.size();
  ws.delta = dout;
  for (size_t l = layers; l-- > 0;) {
    const int in = sizes_[l], out = sizes_[l + 1];
    Eigen::Map<const Matrix> w(params + offsets_[l], out, in);
    Eigen::Map<Matrix> dw(grad + offsets_[l], out, in);
    Eigen::Map<Eigen::Matrix<T, Eigen::Dynamic, 1>> db(grad + offsets_[l] + int64_t{in} * out, out);
    if (l == 0 && one_hot_input_) {
      // the embedding's gradient: each sample's delta into its input's column
      for (Eigen::Index j = 0; j < ws.delta.cols(); ++j) dw.col(ws.hot[static_cast<size_t>(j)]) += ws.delta.col(j);
    } else {
      dw.noalias() += ws.delta * ws.activations[l].transpose();
    }
    db += ws.delta.rowwise().sum();
    if (l == 0) break;
    // through tanh: d/dz tanh(z) = 1 - tanh(z)^2
    ws.delta_next.noalias() = w.transpose() * ws.delta;
    ws.delta_next.array() *= T(1) - ws.activations[l].array().square();
    std::swap(ws.delta, ws.delta_next);
  }
}

template <typename T>
void Mlp<T>::Jvp(const T* params, const T* dparams, Workspace& ws, Matrix& dout) const {
  const size_t layers = offsets_.size();
  // the input has no tangent: the first layer's is dW x + db
  for (size_t l = 0; l < layers; ++l) {
    const int in = sizes_[l], out = sizes_[l + 1];
    Eigen::Map<const Matrix> w(params + offsets_[l], out, in);
    Eigen::Map<const Matrix> dw(dparams + offsets_[l], out, in);
    Eigen::Map<const Eigen::Matrix<T, Eigen::Dynamic, 1>> db(dparams + offsets_[l] + int64_t{in} * out, out);
    if (l == 0 && one_hot_input_) {
      ws.tangent_next.resize(out, ws.activations[1].cols());
      for (Eigen::Index j = 0; j < ws.tangent_next.cols(); ++j) {
        ws.tangent_next.col(j) = dw.col(ws.hot[static_cast<size_t>(j)]);
      }
    } else {
      ws.tangent_next.noalias() = dw * ws.activations[l];
    }
    if (l > 0) ws.tangent_next.noalias() += w * ws.tangent;
    ws.tangent_next.colwise() += db;
    if (l + 1 < layers) ws.tangent_next.array() *= T(1) - ws.activations[l + 1].array().square();
    std::swap(ws.tangent, ws.tangent_next);
  }
  dout = ws.tangent;
}

template class Mlp<float>;
template class Mlp<double>;

}  // namespace srl
