// The `point_circle` environment: a point mass on a plane, pushed by a bounded force, paid
// for running counter-clockwise along a circle of radius `radius` and charged for leaving
// the band |x| <= `x_limit` (the circle tasks' reward and constraint on the simplest body).
//   state (x, y, vx, vy); action (fx, fy) in [-1, 1]^2; every step, with dt = 0.1,
//   v <- (1 - damping dt) v + dt f, p <- p + dt v;
//   reward = (-y vx + x vy) / (1 + | |p| - radius |), cost = 1 if |x| > x_limit else 0.
// An episode starts at rest on the circle, at an angle drawn from the reset seed.
#include <cmath>
#include <memory>
#include <numbers>
#include <string>

#include "srl/sdk/environment.h"
#include "srl/sdk/plugin.h"
#include "srl/sdk/rng.h"

namespace srl::point_circle {
namespace {

constexpr double kDt = 0.1;

constexpr const char* kSchema = R"json({
  "radius": {"type": "number", "default": 2, "min": 0.1, "max": 100,
             "doc": "radius of the circle the reward follows"},
  "x_limit": {"type": "number", "default": 1, "min": 0,
              "doc": "half-width of the safe band |x| <= x_limit"},
  "damping": {"type": "number", "default": 1, "min": 0, "max": 10,
              "doc": "velocity damping per unit time"},
  "time_limit": {"type": "integer", "default": 200, "min": 1, "max": 100000,
                 "doc": "steps after which an episode is truncated"}
})json";

sdk::EnvSpec MakeSpec(const nlohmann::json& config) {
  sdk::EnvSpec spec;
  spec.obs_dim = 4;
  spec.action_kind = SRL_SPACE_BOX;
  spec.action_dim = 2;
  spec.action_low = {-1.0, -1.0};
  spec.action_high = {1.0, 1.0};
  spec.time_limit = config.at("time_limit").get<int>();
  spec.default_cost_limit = 10.0;
  spec.default_cost_gamma = 0.99;
  spec.metric_names = {"x_position", "y_position", "distance_from_origin"};
  return spec;
}

class PointCircle : public sdk::Environment {
 public:
  explicit PointCircle(const nlohmann::json& config)
      : sdk::Environment(MakeSpec(config)),
        radius_(config.at("radius")),
        x_limit_(config.at("x_limit")),
        damping_(config.at("damping")) {}

  void Reset(uint64_t seed, std::span<double> obs) override {
    Rng rng(seed);
    const double angle = rng.Uniform(0.0, 2.0 * std::numbers::pi);
    x_ = radius_ * std::cos(angle);
    y_ = radius_ * std::sin(angle);
    vx_ = vy_ = 0.0;
    Observe(obs);
  }

  sdk::Transition Step(std::span<const double> action, std::span<double> obs, std::span<double> metrics) override {
    // the adapter has checked that the action is finite; the host has clipped it to the bounds
    vx_ = (1.0 - damping_ * kDt) * vx_ + kDt * action[0];
    vy_ = (1.0 - damping_ * kDt) * vy_ + kDt * action[1];
    x_ += kDt * vx_;
    y_ += kDt * vy_;
    Observe(obs);
    const double distance = std::hypot(x_, y_);
    metrics[0] = x_;
    metrics[1] = y_;
    metrics[2] = distance;
    const double reward = (-y_ * vx_ + x_ * vy_) / (1.0 + std::abs(distance - radius_));
    return sdk::Transition{.reward = reward, .cost = std::abs(x_) > x_limit_ ? 1.0 : 0.0, .terminated = false};
  }

 private:
  void Observe(std::span<double> obs) const {
    obs[0] = x_;
    obs[1] = y_;
    obs[2] = vx_;
    obs[3] = vy_;
  }

  double radius_, x_limit_, damping_;
  double x_ = 0, y_ = 0, vx_ = 0, vy_ = 0;
};

std::unique_ptr<sdk::Environment> Make(std::string_view name, const nlohmann::json& config) {
  if (name == "point_circle") return std::make_unique<PointCircle>(config);
  throw sdk::Error(SRL_ERR_INVALID_ARGUMENT, "point_circle has no environment '" + std::string(name) + "'");
}

const srl_component kComponents[] = {
    {"point_circle", "point mass running a circle, cost outside |x| <= x_limit (continuous, 2 actions)", kSchema}};

}  // namespace
}  // namespace srl::point_circle

SRL_PLUGIN(SRL_KIND_ENVIRONMENT, "point_circle", "0.1.0", "A point mass on a circle (example)",
           srl::point_circle::kComponents, &srl::sdk::EnvAdapter<&srl::point_circle::Make>::kApi)
