// A Lagrange multiplier updated once per iteration from the constraint violation J_C - b,
// in the conventions the published implementations use:
//   "sgd":      x <- clip(x + lr (J_C - b), 0, max)                 (FOCOPS)
//   "adam":     Adam on -x (J_C - b), then clip to [0, max]           (OmniSafe, SafePO)
//   "softplus": Adam on -rho (J_C - b), multiplier softplus(rho)     (safety-starter-agents)
#ifndef SRL_SDK_LAGRANGE_MULTIPLIER_H_
#define SRL_SDK_LAGRANGE_MULTIPLIER_H_

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "srl/sdk/status.h"

namespace srl::sdk {

// Schema of a multiplier on (A - lambda Ac) / (1 + lambda), as PPO-L and TRPO-L use it.
inline constexpr const char* kLagrangianSchema = R"json({
  "multiplier_rule": {"type": "string", "default": "adam", "choices": ["adam", "softplus"],
                      "doc": "adam: projected Adam (OmniSafe/SafePO); softplus: lambda = softplus(rho) (safety-starter-agents)"},
  "multiplier_init": {"type": "number", "default": 0.001, "min": 0,
                      "doc": "initial lambda (OmniSafe 0.001; safety-starter-agents 1)"},
  "multiplier_lr": {"type": "number", "default": 0.035, "min": 0,
                    "doc": "Adam learning rate of the multiplier (OmniSafe 0.035; safety-starter-agents 0.05)"},
  "multiplier_max": {"type": "number", "default": 1e6, "min": 0, "doc": "upper bound of the projected multiplier"}
})json";

class LagrangeMultiplier {
 public:
  // `init` is the multiplier's initial value (for softplus, rho = softplus^-1(init)).
  LagrangeMultiplier(const std::string& rule, double init, double lr, double max_value)
      : rule_(rule), lr_(lr), max_(max_value) {
    if (rule != "sgd" && rule != "adam" && rule != "softplus") {
      throw Error(SRL_ERR_INVALID_ARGUMENT, "unknown multiplier rule '" + rule + "'");
    }
    if (rule_ == "softplus" && init <= 0) throw Error(SRL_ERR_INVALID_ARGUMENT, "softplus multiplier needs init > 0");
    x_ = rule_ == "softplus" ? std::log(std::expm1(init)) : init;
  }

  // The multiplier's current value (>= 0).
  double value() const { return rule_ == "softplus" ? std::log1p(std::exp(x_)) : x_; }

  // One update from the violation J_C - b (positive: the constraint is broken).
  void Update(double violation) {
    if (rule_ == "sgd") {
      x_ = std::clamp(x_ + lr_ * violation, 0.0, max_);
      return;
    }
    // Adam on the loss -x * violation, whose gradient is -violation
    const double grad = -violation;
    ++t_;
    m_ = 0.9 * m_ + 0.1 * grad;
    v_ = 0.999 * v_ + 0.001 * grad * grad;
    const double m_hat = m_ / (1.0 - std::pow(0.9, static_cast<double>(t_)));
    const double v_hat = v_ / (1.0 - std::pow(0.999, static_cast<double>(t_)));
    x_ -= lr_ * m_hat / (std::sqrt(v_hat) + 1e-8);
    if (rule_ == "adam") x_ = std::clamp(x_, 0.0, max_);
  }

  // The multiplier described by kLagrangianSchema's keys.
  template <typename Json>
  static LagrangeMultiplier FromLagrangianConfig(const Json& c) {
    return LagrangeMultiplier(c.at("multiplier_rule"), c.at("multiplier_init"), c.at("multiplier_lr"),
                              c.at("multiplier_max"));
  }

  // (A - lambda Ac) / (1 + lambda) over the batch, at the current value.
  std::vector<double> CombinedAdvantages(const double* advantages, const double* cost_advantages, int64_t n) const {
    const double lambda = value();
    std::vector<double> combined(n);
    for (int64_t i = 0; i < n; ++i) combined[i] = (advantages[i] - lambda * cost_advantages[i]) / (1.0 + lambda);
    return combined;
  }

  nlohmann::json Save() const { return {{"x", x_}, {"m", m_}, {"v", v_}, {"t", t_}}; }
  void Load(const nlohmann::json& s) {
    x_ = s.at("x");
    m_ = s.at("m");
    v_ = s.at("v");
    t_ = s.at("t");
  }

 private:
  std::string rule_;
  double lr_, max_;
  double x_ = 0.0, m_ = 0.0, v_ = 0.0;
  int64_t t_ = 0;
};

}  // namespace srl::sdk

#endif  // SRL_SDK_LAGRANGE_MULTIPLIER_H_
