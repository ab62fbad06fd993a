// The PID Lagrange multiplier of Stooke, Achiam and Abbeel (ICML 2020), updated once per
// iteration from the cost estimate J_C against the limit d as the authors' code and
// OmniSafe's CPPO-PID update it:
//   delta = J_C - d
//   I     = max(0, I + K_I delta)               (norm "diff": I <= 1 too)
//   p     = a_p p + (1 - a_p) delta             (smoothed error, from 0)
//   m     = a_d m + (1 - a_d) J_C               (smoothed cost, from 0)
//   dJ    = max(0, m - H.oldest)                (H: the last D values of m, from one 0)
//   lambda = max(0, K_P p + I + K_D dJ)         ("diff": lambda <= 1; "none": <= penalty_max)
// so the derivative term reads the rise of the smoothed cost over D iterations (for the
// first D updates the rise from 0, i.e. the cost level), not of the error.
#ifndef SRL_SDK_PID_LAGRANGE_MULTIPLIER_H_
#define SRL_SDK_PID_LAGRANGE_MULTIPLIER_H_

#include <algorithm>
#include <cstdint>
#include <deque>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "srl/sdk/status.h"

namespace srl::sdk {

// Schema of the PID multiplier and of how it weighs the cost advantage (see Mix).
inline constexpr const char* kPidLagrangianSchema = R"json({
  "pid_kp": {"type": "number", "default": 0.1, "min": 0, "doc": "proportional gain K_P on the smoothed error"},
  "pid_ki": {"type": "number", "default": 0.01, "min": 0, "doc": "integral gain K_I"},
  "pid_kd": {"type": "number", "default": 0.01, "min": 0, "doc": "derivative gain K_D on the smoothed cost's rise"},
  "pid_delay": {"type": "integer", "default": 10, "min": 1, "max": 100000, "doc": "D: iterations over which the derivative term measures the rise"},
  "pid_p_ema": {"type": "number", "default": 0.95, "min": 0, "max": 1, "doc": "a_p: EMA factor of the error the P term reads"},
  "pid_d_ema": {"type": "number", "default": 0.95, "min": 0, "max": 1, "doc": "a_d: EMA factor of the cost the D term reads"},
  "pid_integral_init": {"type": "number", "default": 0.001, "min": 0, "doc": "the integral's initial value"},
  "pid_norm": {"type": "string", "default": "sum", "choices": ["sum", "diff", "none"], "doc": "sum: (A - lambda Ac) / (1 + lambda); diff: (1 - lambda) A - lambda Ac with lambda in [0, 1]; none: A - lambda Ac with lambda <= penalty_max"},
  "penalty_max": {"type": "number", "default": 100, "min": 0, "doc": "upper bound of lambda with pid_norm none"}
})json";

class PidLagrangeMultiplier {
 public:
  enum class Norm { kSum, kDiff, kNone };
  struct Settings {
    double kp, ki, kd;
    int delay;
    double p_ema, d_ema;
    double integral_init;
    Norm norm;
    double penalty_max;
  };

  explicit PidLagrangeMultiplier(const Settings& s) : s_(s), integral_(s.integral_init), history_{0.0} {}

  // The settings described by kPidLagrangianSchema's keys.
  template <typename Json>
  static PidLagrangeMultiplier FromConfig(const Json& c) {
    const std::string norm = c.at("pid_norm");
    return PidLagrangeMultiplier(Settings{c.at("pid_kp"), c.at("pid_ki"), c.at("pid_kd"), c.at("pid_delay"),
                                          c.at("pid_p_ema"), c.at("pid_d_ema"), c.at("pid_integral_init"),
                                          norm == "diff"   ? Norm::kDiff
                                          : norm == "none" ? Norm::kNone
                                                           : Norm::kSum,
                                          c.at("penalty_max")});
  }

  // One update from the cost estimate `cost` (J_C) against the limit.
  void Update(double cost, double limit) {
    const double delta = cost - limit;
    integral_ = std::max(0.0, integral_ + s_.ki * delta);
    if (s_.norm == Norm::kDiff) integral_ = std::min(integral_, 1.0);
    error_ema_ = s_.p_ema * error_ema_ + (1.0 - s_.p_ema) * delta;
    cost_ema_ = s_.d_ema * cost_ema_ + (1.0 - s_.d_ema) * cost;
    rise_ = std::max(0.0, cost_ema_ - history_.front());
    const double upper = s_.norm == Norm::kDiff   ? 1.0
                         : s_.norm == Norm::kNone ? s_.penalty_max
                                                  : std::numeric_limits<double>::infinity();
    lambda_ = std::clamp(proportional() + integral_ + derivative(), 0.0, upper);
    history_.push_back(cost_ema_);
    if (static_cast<int>(history_.size()) > s_.delay) history_.pop_front();
  }

  double value() const { return lambda_; }
  // The three terms of the last update: K_P p, I and K_D dJ.
  double proportional() const { return s_.kp * error_ema_; }
  double integral() const { return integral_; }
  double derivative() const { return s_.kd * rise_; }

  // The advantage the policy step follows, at the current lambda (pid_norm).
  std::vector<double> Mix(const double* advantages, const double* cost_advantages, int64_t n) const {
    std::vector<double> mixed(n);
    for (int64_t i = 0; i < n; ++i) {
      const double a = advantages[i], ac = cost_advantages[i];
      mixed[i] = s_.norm == Norm::kSum    ? (a - lambda_ * ac) / (1.0 + lambda_)
                 : s_.norm == Norm::kDiff ? (1.0 - lambda_) * a - lambda_ * ac
                                          : a - lambda_ * ac;
    }
    return mixed;
  }

  // The statistics a plugin logs: lambda and its three terms.
  nlohmann::json Stats() const {
    return {{"lambda", lambda_}, {"pid_p", proportional()}, {"pid_i", integral_}, {"pid_d", derivative()}};
  }

  nlohmann::json Save() const {
    return {{"integral", integral_}, {"error_ema", error_ema_},
            {"cost_ema", cost_ema_}, {"rise", rise_},
            {"lambda", lambda_},     {"history", std::vector<double>(history_.begin(), history_.end())}};
  }
  void Load(const nlohmann::json& s) {
    integral_ = s.at("integral");
    error_ema_ = s.at("error_ema");
    cost_ema_ = s.at("cost_ema");
    rise_ = s.at("rise");
    lambda_ = s.at("lambda");
    const std::vector<double> history = s.at("history");
    if (history.empty()) throw Error(SRL_ERR_INVALID_ARGUMENT, "PID multiplier state without a cost history");
    history_.assign(history.begin(), history.end());
  }

 private:
  Settings s_;
  double integral_;
  double error_ema_ = 0.0, cost_ema_ = 0.0, rise_ = 0.0, lambda_ = 0.0;
  std::deque<double> history_;  // the smoothed costs of the last updates, oldest first
};

}  // namespace srl::sdk

#endif  // SRL_SDK_PID_LAGRANGE_MULTIPLIER_H_
