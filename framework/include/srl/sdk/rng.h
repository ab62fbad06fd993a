// Seeded random streams: xoshiro256** with portable uniform and normal draws, so a run
// seed expands into named, independent, checkpointable sub-streams. Header-only: the host
// draws its streams with it, and environments draw their episode starts with it.
#ifndef SRL_SDK_RNG_H_
#define SRL_SDK_RNG_H_

#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <string_view>

#include "srl/sdk/hash.h"

namespace srl {

class Rng {
 public:
  using State = std::array<uint64_t, 4>;

  explicit Rng(uint64_t seed = 0) {
    for (uint64_t& s : state_) s = SplitMix64(seed);
  }

  // The stream named `name` of run seed `seed`; different names give unrelated streams.
  static Rng Stream(uint64_t seed, std::string_view name, uint64_t index = 0) {
    uint64_t mix = seed;
    uint64_t a = SplitMix64(mix) ^ Fnv1a64(name);
    uint64_t b = SplitMix64(a) ^ (index * 0xd1b54a32d192ed03ULL);
    return Rng(SplitMix64(b));
  }

  uint64_t NextU64() {
    const uint64_t result = Rotl(state_[1] * 5, 7) * 9;
    const uint64_t t = state_[1] << 17;
    state_[2] ^= state_[0];
    state_[3] ^= state_[1];
    state_[1] ^= state_[2];
    state_[0] ^= state_[3];
    state_[2] ^= t;
    state_[3] = Rotl(state_[3], 45);
    return result;
  }
  // Uniform in [0, 1) with 53 random bits.
  double Uniform() { return static_cast<double>(NextU64() >> 11) * 0x1.0p-53; }
  double Uniform(double low, double high) { return low + (high - low) * Uniform(); }
  // Standard normal (Box-Muller; two uniforms per draw, no cached value in the state).
  double Normal() {
    // 1 - u keeps the logarithm's argument in (0, 1].
    const double u1 = 1.0 - Uniform();
    const double u2 = Uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
  }
  // Uniform integer in [0, n), unbiased; n > 0.
  uint64_t Below(uint64_t n) {
    // rejection keeps every value equally likely
    const uint64_t limit = UINT64_MAX - UINT64_MAX % n;
    uint64_t x;
    do {
      x = NextU64();
    } while (x >= limit);
    return x % n;
  }

  const State& state() const { return state_; }
  void set_state(const State& state) { state_ = state; }

 private:
  static uint64_t SplitMix64(uint64_t& x) {
    uint64_t z = (x += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  static uint64_t Rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

  State state_;
};

}  // namespace srl

#endif  // SRL_SDK_RNG_H_
