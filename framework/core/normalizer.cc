#include "normalizer.h"

#include <algorithm>
#include <cmath>

namespace srl {

RunningNormalizer::RunningNormalizer(int dim, double std_floor, double clip)
    : std_floor_(std_floor), clip_(clip), mean_(dim, 0.0), m2_(dim, 0.0) {}

void RunningNormalizer::Update(std::span<const double> x) {
  ++count_;
  const double n = static_cast<double>(count_);
  for (size_t i = 0; i < mean_.size(); ++i) {
    const double delta = x[i] - mean_[i];
    mean_[i] += delta / n;
    m2_[i] += delta * (x[i] - mean_[i]);
  }
}

void RunningNormalizer::Merge(const RunningNormalizer& other) {
  if (other.count_ == 0) return;
  const double na = static_cast<double>(count_), nb = static_cast<double>(other.count_);
  const double n = na + nb;
  for (size_t i = 0; i < mean_.size(); ++i) {
    const double delta = other.mean_[i] - mean_[i];
    mean_[i] += delta * (nb / n);
    m2_[i] += other.m2_[i] + delta * delta * (na * nb / n);
  }
  count_ += other.count_;
}

std::vector<double> RunningNormalizer::std() const {
  std::vector<double> s(mean_.size(), 0.0);
  if (count_ < 2) return s;
  for (size_t i = 0; i < s.size(); ++i) s[i] = std::sqrt(m2_[i] / static_cast<double>(count_ - 1));
  return s;
}

void RunningNormalizer::Normalize(std::span<const double> x, std::span<double> out) const {
  const double denom = count_ > 1 ? static_cast<double>(count_ - 1) : 1.0;
  for (size_t i = 0; i < mean_.size(); ++i) {
    const double sd = std::max(count_ > 1 ? std::sqrt(m2_[i] / denom) : 0.0, std_floor_);
    // a dimension with no spread under a floor of 0 is centred, not divided by 0
    out[i] = std::clamp(sd > 0.0 ? (x[i] - mean_[i]) / sd : x[i] - mean_[i], -clip_, clip_);
  }
}

}  // namespace srl
