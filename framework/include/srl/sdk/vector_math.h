// Small dense-vector helpers for update rules written against the flat theta.
#ifndef SRL_SDK_VECTOR_MATH_H_
#define SRL_SDK_VECTOR_MATH_H_

#include <cmath>
#include <span>

namespace srl::sdk {

inline double Dot(std::span<const double> a, std::span<const double> b) {
  double sum = 0.0;
  for (size_t i = 0; i < a.size(); ++i) sum += a[i] * b[i];
  return sum;
}

// Scales `grad` so its Euclidean norm is at most `max_norm`; returns the norm before.
inline double ClipByNorm(std::span<double> grad, double max_norm) {
  const double norm = std::sqrt(Dot(grad, grad));
  if (norm > max_norm && norm > 0.0) {
    const double scale = max_norm / norm;
    for (double& g : grad) g *= scale;
  }
  return norm;
}

}  // namespace srl::sdk

#endif  // SRL_SDK_VECTOR_MATH_H_
