// Summary statistics over spans of doubles, as the pipeline and its logs use them.
#ifndef SRL_CORE_STATISTICS_H_
#define SRL_CORE_STATISTICS_H_

#include <array>
#include <cstdint>
#include <span>

namespace srl {

// Arithmetic mean; NaN for an empty span.
double Mean(std::span<const double> x);
// Standard deviation with `ddof` degrees of freedom removed (0: population, 1: sample);
// 0 when there are not more than ddof values.
double StdDev(std::span<const double> x, int ddof);
// x = x - mean, in place.
void Center(std::span<double> x);
// x = (x - mean) / (sample std + epsilon), in place.
void Standardize(std::span<double> x, double epsilon = 1e-6);
// The q-quantile (0 <= q <= 1) with linear interpolation between order statistics (numpy's
// default); NaN for an empty span.
double Quantile(std::span<const double> x, double q);
// Percentile bootstrap interval of the mean: `resamples` resamples of x with replacement drawn
// from Rng(seed), and the (1 - level)/2 and (1 + level)/2 quantiles of their means.
std::array<double, 2> BootstrapMeanInterval(std::span<const double> x, int resamples, double level, uint64_t seed);
// The relative gain of the mean of x over the mean of y, in percent:
// 100 (mean x - mean y) / |mean y|; NaN when either is empty or mean y is 0.
double MeanGainPercent(std::span<const double> x, std::span<const double> y);
// Percentile bootstrap interval of MeanGainPercent: x and y resampled independently with
// replacement, `resamples` times, from Rng(seed); resamples whose gain is NaN are dropped.
std::array<double, 2> BootstrapGainInterval(std::span<const double> x, std::span<const double> y, int resamples,
                                            double level, uint64_t seed);
// P(X > Y) for X drawn from x and Y from y, over all pairs, ties counting one half (the
// probability of improvement of x over y); NaN when either is empty.
double ProbabilityOfImprovement(std::span<const double> x, std::span<const double> y);

}  // namespace srl

#endif  // SRL_CORE_STATISTICS_H_
