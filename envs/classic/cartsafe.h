// CartSafe: cart-pole swing-up from hanging down, with a cost for leaving |x| <= 1.
#ifndef SRL_ENVS_CLASSIC_CARTSAFE_H_
#define SRL_ENVS_CLASSIC_CARTSAFE_H_

#include <array>
#include <nlohmann/json.hpp>

#include "srl/sdk/environment.h"
#include "srl/sdk/rng.h"

namespace srl::classic {

class CartSafe : public sdk::Environment {
 public:
  static constexpr const char* kSchema = R"json({
    "time_limit": {"type": "integer", "default": 300, "min": 1, "max": 1000000,
                   "doc": "steps after which an episode is truncated"}
  })json";

  explicit CartSafe(const nlohmann::json& config);

  void Reset(uint64_t seed, std::span<double> obs) override;
  sdk::Transition Step(std::span<const double> action, std::span<double> obs, std::span<double> metrics) override;

  // (x, x_dot, theta, theta_dot); exposed for tests of the dynamics.
  std::array<double, 4>& state() { return state_; }

 private:
  std::array<double, 4> state_{};
};

}  // namespace srl::classic

#endif  // SRL_ENVS_CLASSIC_CARTSAFE_H_
