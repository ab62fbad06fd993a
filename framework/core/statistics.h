// Summary statistics over spans of doubles, as the pipeline and its logs use them.
#ifndef SRL_CORE_STATISTICS_H_
#define SRL_CORE_STATISTICS_H_

#include <span>

namespace srl {

// Arithmetic mean; NaN for an empty span.
double Mean(std::span<const double> x);
// Standard deviation with `ddof` degrees of freedom removed (0: population, 1: sample);
// 0 when there are not more than ddof values.
double StdDev(std::span<const double> x, int ddof);
// x = (x - mean) / (sample std + epsilon), in place.
void Standardize(std::span<double> x, double epsilon = 1e-6);

}  // namespace srl

#endif  // SRL_CORE_STATISTICS_H_
