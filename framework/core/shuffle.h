// Fisher-Yates shuffle from one of the run's random streams, in the one order of draws
// every shuffle of the host uses (from the last element down, each swapped with the element
// at Below(i + 1)), so that a minibatch order is a function of the stream alone.
#ifndef SRL_CORE_SHUFFLE_H_
#define SRL_CORE_SHUFFLE_H_

#include <cstdint>
#include <span>
#include <utility>

#include "srl/sdk/rng.h"

namespace srl {

template <typename T>
void Shuffle(std::span<T> values, Rng& rng) {
  for (int64_t i = static_cast<int64_t>(values.size()) - 1; i > 0; --i) {
    std::swap(values[i], values[rng.Below(static_cast<uint64_t>(i) + 1)]);
  }
}

}  // namespace srl

#endif  // SRL_CORE_SHUFFLE_H_
