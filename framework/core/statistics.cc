#include "statistics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "srl/sdk/rng.h"

namespace srl {

double Mean(std::span<const double> x) {
  if (x.empty()) return std::numeric_limits<double>::quiet_NaN();
  double sum = 0.0;
  for (double v : x) sum += v;
  return sum / static_cast<double>(x.size());
}

double StdDev(std::span<const double> x, int ddof) {
  if (x.size() <= static_cast<size_t>(ddof)) return 0.0;
  const double mean = Mean(x);
  double sum = 0.0;
  for (double v : x) sum += (v - mean) * (v - mean);
  return std::sqrt(sum / static_cast<double>(x.size() - ddof));
}

void Center(std::span<double> x) {
  const double mean = Mean(x);
  for (double& v : x) v -= mean;
}

void Standardize(std::span<double> x, double epsilon) {
  const double mean = Mean(x);
  const double scale = 1.0 / (StdDev(x, 1) + epsilon);
  for (double& v : x) v = (v - mean) * scale;
}

double Quantile(std::span<const double> x, double q) {
  if (x.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::vector<double> sorted(x.begin(), x.end());
  std::sort(sorted.begin(), sorted.end());
  const double position = q * static_cast<double>(sorted.size() - 1);
  const auto below = static_cast<size_t>(std::floor(position));
  const size_t above = std::min(below + 1, sorted.size() - 1);
  return sorted[below] + (position - static_cast<double>(below)) * (sorted[above] - sorted[below]);
}

std::array<double, 2> BootstrapMeanInterval(std::span<const double> x, int resamples, double level, uint64_t seed) {
  if (x.empty() || resamples <= 0)
    return {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
  Rng rng(seed);
  std::vector<double> means(static_cast<size_t>(resamples));
  for (double& m : means) {
    double sum = 0.0;
    for (size_t i = 0; i < x.size(); ++i) sum += x[rng.Below(x.size())];
    m = sum / static_cast<double>(x.size());
  }
  return {Quantile(means, (1.0 - level) / 2.0), Quantile(means, (1.0 + level) / 2.0)};
}

double MeanGainPercent(std::span<const double> x, std::span<const double> y) {
  const double base = Mean(y);
  if (x.empty() || y.empty() || base == 0.0) return std::numeric_limits<double>::quiet_NaN();
  return 100.0 * (Mean(x) - base) / std::abs(base);
}

std::array<double, 2> BootstrapGainInterval(std::span<const double> x, std::span<const double> y, int resamples,
                                            double level, uint64_t seed) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  if (x.empty() || y.empty() || resamples <= 0) return {kNaN, kNaN};
  Rng rng(seed);
  std::vector<double> gains, rx(x.size()), ry(y.size());
  gains.reserve(static_cast<size_t>(resamples));
  for (int k = 0; k < resamples; ++k) {
    for (double& v : rx) v = x[rng.Below(x.size())];
    for (double& v : ry) v = y[rng.Below(y.size())];
    const double g = MeanGainPercent(rx, ry);
    if (std::isfinite(g)) gains.push_back(g);
  }
  return {Quantile(gains, (1.0 - level) / 2.0), Quantile(gains, (1.0 + level) / 2.0)};
}

double ProbabilityOfImprovement(std::span<const double> x, std::span<const double> y) {
  if (x.empty() || y.empty()) return std::numeric_limits<double>::quiet_NaN();
  double wins = 0.0;
  for (double a : x) {
    for (double b : y) wins += a > b ? 1.0 : (a == b ? 0.5 : 0.0);
  }
  return wins / (static_cast<double>(x.size()) * static_cast<double>(y.size()));
}

}  // namespace srl
