#include "adam.h"

#include <cmath>

namespace srl {

template <typename T>
Adam<T>::Adam(int64_t size, double beta1, double beta2, double epsilon)
    : beta1_(beta1), beta2_(beta2), epsilon_(epsilon), m_(size, T(0)), v_(size, T(0)) {}

template <typename T>
void Adam<T>::Step(T* params, const T* grad, double lr) {
  ++steps_;
  const double correction1 = 1.0 - std::pow(beta1_, static_cast<double>(steps_));
  const double correction2 = 1.0 - std::pow(beta2_, static_cast<double>(steps_));
  const T step = static_cast<T>(lr / correction1);
  const T scale2 = static_cast<T>(1.0 / std::sqrt(correction2));
  const T b1 = static_cast<T>(beta1_), b2 = static_cast<T>(beta2_);
  const T eps = static_cast<T>(epsilon_);
  for (size_t i = 0; i < m_.size(); ++i) {
    m_[i] = b1 * m_[i] + (T(1) - b1) * grad[i];
    v_[i] = b2 * v_[i] + (T(1) - b2) * grad[i] * grad[i];
    params[i] -= step * m_[i] / (std::sqrt(v_[i]) * scale2 + eps);
  }
}

template class Adam<float>;
template class Adam<double>;

}  // namespace srl
