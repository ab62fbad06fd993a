// Seeded random streams: xoshiro256** with portable uniform and normal draws, so a run
// seed expands into named, independent, checkpointable sub-streams.
#ifndef SRL_CORE_RNG_H_
#define SRL_CORE_RNG_H_

#include <array>
#include <cstdint>
#include <string_view>

namespace srl {

class Rng {
 public:
  using State = std::array<uint64_t, 4>;

  explicit Rng(uint64_t seed = 0);

  // The stream named `name` of run seed `seed`; different names give unrelated streams.
  static Rng Stream(uint64_t seed, std::string_view name, uint64_t index = 0);

  uint64_t NextU64();
  // Uniform in [0, 1) with 53 random bits.
  double Uniform();
  double Uniform(double low, double high) { return low + (high - low) * Uniform(); }
  // Standard normal (Box-Muller; two uniforms per draw, no cached value in the state).
  double Normal();
  // Uniform integer in [0, n), unbiased; n > 0.
  uint64_t Below(uint64_t n);

  const State& state() const { return state_; }
  void set_state(const State& state) { state_ = state; }

 private:
  State state_;
};

}  // namespace srl

#endif  // SRL_CORE_RNG_H_
