// numpy's legacy RandomState draws over MT19937 (mt19937.h), bit for bit: the few that
// GridNav's review layout uses, random_sample, randint over a range of at most 2^32 values,
// and binomial in its inversion regime. numpy keeps these legacy streams frozen.
// Header-only: every target that compiles gridnav.cc gets it without another source file.
#ifndef SRL_ENVS_CLASSIC_NUMPY_LEGACY_RANDOM_H_
#define SRL_ENVS_CLASSIC_NUMPY_LEGACY_RANDOM_H_

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <stdexcept>

#include "mt19937.h"

namespace srl::classic {

class NumpyLegacyRandom {
 public:
  // RandomState().seed(key) for a list of 32-bit integers (init_by_array, whatever the
  // list's length, even one).
  explicit NumpyLegacyRandom(std::span<const uint32_t> key) : mt_(key) {}

  uint32_t NextU32() { return mt_.NextU32(); }

  // random_sample(): a double in [0, 1) from the top 27 bits of one output and the top 26
  // of the next, 53 bits in all.
  double RandomSample() {
    const uint32_t a = mt_.NextU32() >> 5;
    const uint32_t b = mt_.NextU32() >> 6;
    return (a * 67108864.0 + b) / 9007199254740992.0;
  }

  // randint(low, high) with the default integer type: uniform on [low, high), high - low
  // at most 2^32. The legacy path masks each 32-bit output down to the smallest all-ones
  // mask covering high - low - 1 and draws again while the result exceeds it; a range of
  // one value consumes nothing, a range of exactly 2^32 values one raw output.
  int64_t RandInt(int64_t low, int64_t high) {
    if (high <= low) throw std::invalid_argument("RandInt: empty range");
    const uint64_t span = static_cast<uint64_t>(high) - static_cast<uint64_t>(low) - 1;
    if (span > 0xffffffffULL) throw std::invalid_argument("RandInt: range over 2^32 values");
    if (span == 0) return low;
    if (span == 0xffffffffULL) return low + static_cast<int64_t>(mt_.NextU32());
    uint32_t mask = static_cast<uint32_t>(span);
    mask |= mask >> 1, mask |= mask >> 2, mask |= mask >> 4, mask |= mask >> 8, mask |= mask >> 16;
    uint32_t value;
    do value = mt_.NextU32() & mask;
    while (value > span);
    return low + static_cast<int64_t>(value);
  }

  // binomial(n, p) where min(p, 1 - p) * n <= 30, the regime in which numpy uses inversion
  // (larger products go to BTPE, which is not ported and throws). For p > 1/2 it draws
  // X ~ B(n, 1 - p) and returns n - X. Inversion walks the probability mass function
  // from k = 0, subtracting each mass from one uniform; past a bound of
  // min(n, np + 10 sqrt(npq + 1)) it starts over with a new uniform. Like the legacy
  // stream, p = 0, p = 1 and n = 0 still consume a uniform.
  int64_t Binomial(int64_t n, double p) {
    if (n < 0 || !(p >= 0.0 && p <= 1.0)) throw std::invalid_argument("Binomial: bad n or p");
    if (p <= 0.5) {
      if (p * n <= 30.0) return Inversion(n, p);
    } else {
      const double q = 1.0 - p;
      if (q * n <= 30.0) return n - Inversion(n, q);
    }
    throw std::invalid_argument("Binomial: n * min(p, 1 - p) > 30 needs BTPE, not ported");
  }

 private:
  // numpy caches q, q^n, np and the bound between calls with the same (n, p); they are
  // recomputed here by the same expressions, which gives the same values.
  int64_t Inversion(int64_t n, double p) {
    const double q = 1.0 - p;
    const double qn = std::exp(n * std::log(q));
    const double np = n * p;
    const auto bound = static_cast<int64_t>(std::min(static_cast<double>(n), np + 10.0 * std::sqrt(np * q + 1)));
    int64_t x = 0;
    double px = qn;
    double u = RandomSample();
    while (u > px) {
      ++x;
      if (x > bound) {
        x = 0;
        px = qn;
        u = RandomSample();
      } else {
        u -= px;
        px = ((n - x + 1) * p * px) / (x * q);
      }
    }
    return x;
  }

  Mt19937 mt_;
};

}  // namespace srl::classic

#endif  // SRL_ENVS_CLASSIC_NUMPY_LEGACY_RANDOM_H_
