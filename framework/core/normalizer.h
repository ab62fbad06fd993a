// Running observation normalizer: per-dimension mean and standard deviation over every
// observation seen (Welford), std floored, normalized values clipped.
#ifndef SRL_CORE_NORMALIZER_H_
#define SRL_CORE_NORMALIZER_H_

#include <cstdint>
#include <span>
#include <vector>

namespace srl {

class RunningNormalizer {
 public:
  explicit RunningNormalizer(int dim, double std_floor = 1e-2, double clip = 5.0);

  // Folds one observation into the statistics.
  void Update(std::span<const double> x);

  // Folds in the statistics of `other` (same dimension), as if its observations had been
  // folded in one by one after this one's, up to rounding (Chan, Golub and LeVeque's
  // pairwise update).
  void Merge(const RunningNormalizer& other);
  // out = clip((x - mean) / max(std, floor), -clip, clip); where max(std, floor) is 0 (a
  // floor of 0 and no spread yet), out = clip(x - mean, -clip, clip).
  void Normalize(std::span<const double> x, std::span<double> out) const;

  int dim() const { return static_cast<int>(mean_.size()); }
  int64_t count() const { return count_; }
  const std::vector<double>& mean() const { return mean_; }
  // Sample standard deviation (n - 1 denominator) before the floor; 0 for n < 2.
  std::vector<double> std() const;

  // Raw state, for checkpoints.
  std::vector<double>& mean_state() { return mean_; }
  std::vector<double>& m2_state() { return m2_; }
  const std::vector<double>& m2_state() const { return m2_; }
  void set_count(int64_t count) { count_ = count; }

 private:
  double std_floor_, clip_;
  int64_t count_ = 0;
  std::vector<double> mean_, m2_;
};

}  // namespace srl

#endif  // SRL_CORE_NORMALIZER_H_
