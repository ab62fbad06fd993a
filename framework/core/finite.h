// The one scan for values that are NaN or infinite, behind every check of numbers a plugin
// hands the host (observations, rewards, costs, metrics, parameters, gradients).
#ifndef SRL_CORE_FINITE_H_
#define SRL_CORE_FINITE_H_

#include <cmath>
#include <cstddef>
#include <optional>
#include <span>

namespace srl {

// The index of the first value of `values` that is NaN or infinite; nullopt when all are finite.
inline std::optional<size_t> FirstNonFinite(std::span<const double> values) {
  for (size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) return i;
  }
  return std::nullopt;
}

}  // namespace srl

#endif  // SRL_CORE_FINITE_H_
