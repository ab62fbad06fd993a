#include "gae.h"

#include <stdexcept>

namespace srl {

void ComputeGae(std::span<const double> rewards, std::span<const double> values, std::span<const double> bootstrap,
                std::span<const StepEnd> ends, double gamma, double lambda, std::span<double> advantages,
                std::span<double> targets) {
  const size_t n = rewards.size();
  if (values.size() != n || bootstrap.size() != n || ends.size() != n || advantages.size() != n ||
      targets.size() != n) {
    throw std::invalid_argument("ComputeGae: all spans must have the same length");
  }
  if (n > 0 && ends[n - 1] == StepEnd::kNone) {
    throw std::invalid_argument("ComputeGae: the segment's last step must end an episode");
  }
  double next_advantage = 0.0;
  for (size_t t = n; t-- > 0;) {
    double next_value = 0.0;
    switch (ends[t]) {
      case StepEnd::kNone:
        next_value = values[t + 1];
        break;
      case StepEnd::kTerminated:
        next_value = 0.0;
        break;
      case StepEnd::kTruncated:
        next_value = bootstrap[t];
        break;
    }
    const double delta = rewards[t] + gamma * next_value - values[t];
    const double carry = ends[t] == StepEnd::kNone ? gamma * lambda * next_advantage : 0.0;
    advantages[t] = delta + carry;
    targets[t] = values[t] + advantages[t];
    next_advantage = advantages[t];
  }
}

}  // namespace srl
