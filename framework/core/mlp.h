// A tanh multilayer perceptron over a flat parameter array: forward, backward
// (reverse mode) and Jacobian-vector product (forward mode). Batches are columns. With
// one-hot inputs, given as state indices, the first layer is an embedding lookup: the
// mathematics of the dense product with the one-hot vectors, at the cost of one column per
// sample.
#ifndef SRL_CORE_MLP_H_
#define SRL_CORE_MLP_H_

#include <Eigen/Dense>
#include <cstdint>
#include <vector>

#include "srl/sdk/rng.h"

namespace srl {

template <typename T>
class Mlp {
 public:
  using Matrix = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>;

  // Activations of the last Forward, reused by Backward and Jvp; allocated once per size.
  struct Workspace {
    std::vector<Matrix> activations;  // activations[l] is (sizes[l] x B); [0] is the input (empty when one-hot)
    std::vector<Eigen::Index> hot;    // one-hot inputs: each column's state index
    Matrix delta;
    Matrix delta_next;
    Matrix tangent;
    Matrix tangent_next;
  };

  // Layer sizes {in, hidden..., out}; tanh after every layer but the last. With
  // `one_hot_input` the input x is (1 x B): column j holds the index in [0, in) of the 1
  // in sample j's one-hot vector (Forward throws std::invalid_argument otherwise).
  explicit Mlp(std::vector<int> sizes, bool one_hot_input = false);

  int input_dim() const { return sizes_.front(); }
  bool one_hot_input() const { return one_hot_input_; }
  int output_dim() const { return sizes_.back(); }
  const std::vector<int>& sizes() const { return sizes_; }
  // Length of the flat parameter array: per layer W (out x in, column-major), then b.
  int64_t num_params() const { return num_params_; }

  // Writes initial parameters: weights U(+-1/sqrt(in)), hidden biases likewise,
  // output weights scaled by `output_scale` and output biases 0.
  void Initialize(Rng& rng, T output_scale, T* params) const;

  // x is (in x B), or (1 x B) state indices with one-hot inputs; returns the output
  // (out x B), held in `ws`.
  const Matrix& Forward(const T* params, const Eigen::Ref<const Matrix>& x, Workspace& ws) const;

  // After Forward: adds d(sum(dout .* out))/dparams into `grad` (num_params values).
  void Backward(const T* params, const Eigen::Ref<const Matrix>& dout, Workspace& ws, T* grad) const;

  // After Forward: the output's directional derivative along parameter direction `dparams`.
  void Jvp(const T* params, const T* dparams, Workspace& ws, Matrix& dout) const;

 private:
  // The first layer's pre-activation: W x, or W's columns at the inputs' indices.
  void FirstLayer(const Eigen::Map<const Matrix>& w, const Eigen::Ref<const Matrix>& x, Workspace& ws) const;

  std::vector<int> sizes_;
  bool one_hot_input_;
  std::vector<int64_t> offsets_;  // start of layer l's W; its b follows W
  int64_t num_params_ = 0;
};

extern template class Mlp<float>;
extern template class Mlp<double>;

}  // namespace srl

#endif  // SRL_CORE_MLP_H_
