// The floating-point type of the host's networks (policy, value and cost-value critics) and
// their optimizers: float, as in the PyTorch reference implementations, because Eigen
// vectorizes tanh for float only and the networks dominate an iteration. Everything else in
// the pipeline (observations, GAE, statistics, the plugin ABI) stays double; the core
// numerics are templated, and their tests check gradients in double.
#ifndef SRL_HOST_NETWORK_PRECISION_H_
#define SRL_HOST_NETWORK_PRECISION_H_

#include <Eigen/Dense>

namespace srl::host {

using NetScalar = float;
using NetMatrix = Eigen::Matrix<NetScalar, Eigen::Dynamic, Eigen::Dynamic>;
using NetVector = Eigen::Matrix<NetScalar, Eigen::Dynamic, 1>;

}  // namespace srl::host

#endif  // SRL_HOST_NETWORK_PRECISION_H_
