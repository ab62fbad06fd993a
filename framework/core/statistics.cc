#include "statistics.h"

#include <cmath>
#include <limits>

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

void Standardize(std::span<double> x, double epsilon) {
  const double mean = Mean(x);
  const double scale = 1.0 / (StdDev(x, 1) + epsilon);
  for (double& v : x) v = (v - mean) * scale;
}

}  // namespace srl
