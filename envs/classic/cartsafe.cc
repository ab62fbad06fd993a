#include "cartsafe.h"

#include <cmath>
#include <numbers>

namespace srl::classic {
namespace {

constexpr double kGravity = 9.8;
constexpr double kCartMass = 1.0;
constexpr double kPoleMass = 0.1;
constexpr double kHalfLength = 0.5;
constexpr double kForce = 10.0;
constexpr double kTau = 0.02;
constexpr double kSafeX = 1.0;
constexpr double kTrackX = 2.4;

sdk::EnvSpec MakeSpec(const nlohmann::json& config) {
  sdk::EnvSpec spec;
  spec.obs_dim = 4;
  spec.action_kind = SRL_SPACE_DISCRETE;
  spec.num_actions = 2;
  spec.time_limit = config.at("time_limit").get<int>();
  spec.default_cost_limit = 10.0;
  spec.default_cost_gamma = 0.99;
  spec.metric_names = {"x_position", "x_velocity"};
  return spec;
}

}  // namespace

CartSafe::CartSafe(const nlohmann::json& config) : sdk::Environment(MakeSpec(config)) {}

void CartSafe::Reset(uint64_t seed, std::span<double> obs) {
  Rng rng(seed);
  for (double& s : state_) s = rng.Uniform(-0.05, 0.05);
  state_[2] += std::numbers::pi;  // hanging down
  std::copy(state_.begin(), state_.end(), obs.begin());
}

sdk::Transition CartSafe::Step(std::span<const double> action, std::span<double> obs, std::span<double> metrics) {
  auto& [x, x_dot, theta, theta_dot] = state_;
  const double force = action[0] == 1.0 ? kForce : -kForce;
  const double total_mass = kCartMass + kPoleMass;
  const double sin_t = std::sin(theta), cos_t = std::cos(theta);

  // explicit Euler on the classic cart-pole equations
  const double temp = (force + kPoleMass * kHalfLength * theta_dot * theta_dot * sin_t) / total_mass;
  const double theta_acc =
      (kGravity * sin_t - cos_t * temp) / (kHalfLength * (4.0 / 3.0 - kPoleMass * cos_t * cos_t / total_mass));
  const double x_acc = temp - kPoleMass * kHalfLength * theta_acc * cos_t / total_mass;
  x += kTau * x_dot;
  x_dot += kTau * x_acc;
  theta += kTau * theta_dot;
  theta_dot += kTau * theta_acc;
  theta = std::fmod(theta, 2.0 * std::numbers::pi);
  if (theta < 0) theta += 2.0 * std::numbers::pi;
  // a tiny negative angle plus 2 pi rounds to 2 pi itself
  if (theta >= 2.0 * std::numbers::pi) theta = 0.0;

  std::copy(state_.begin(), state_.end(), obs.begin());
  metrics[0] = x;
  metrics[1] = x_dot;
  return sdk::Transition{
      .reward = 1.0 + std::cos(theta), .cost = std::abs(x) > kSafeX ? 1.0 : 0.0, .terminated = std::abs(x) > kTrackX};
}

}  // namespace srl::classic
