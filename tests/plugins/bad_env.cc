// An environment that turns non-finite after a number of steps, to test that the host
// refuses NaN and Inf from an environment instead of training on them.
#include <limits>
#include <memory>

#include "srl/sdk/environment.h"
#include "srl/sdk/plugin.h"

namespace {

class BadEnv : public srl::sdk::Environment {
 public:
  explicit BadEnv(const nlohmann::json& c)
      : srl::sdk::Environment(Spec()), after_(c.at("after")), what_(c.at("what")) {}

  void Reset(uint64_t, std::span<double> obs) override {
    steps_ = 0;
    obs[0] = 0.0;
  }
  srl::sdk::Transition Step(std::span<const double>, std::span<double> obs, std::span<double>) override {
    const bool bad = ++steps_ > after_;
    obs[0] = bad && what_ == "nan_obs" ? std::numeric_limits<double>::quiet_NaN() : 0.5;
    return {.reward = bad && what_ == "inf_reward" ? std::numeric_limits<double>::infinity() : 1.0,
            .cost = 0.0,
            .terminated = false};
  }

 private:
  static srl::sdk::EnvSpec Spec() {
    srl::sdk::EnvSpec s;
    s.obs_dim = 1;
    s.num_actions = 2;
    s.time_limit = 50;
    s.default_cost_limit = 1.0;
    return s;
  }
  int after_;
  std::string what_;
  int steps_ = 0;
};

std::unique_ptr<srl::sdk::Environment> Make(std::string_view, const nlohmann::json& c) {
  return std::make_unique<BadEnv>(c);
}

const srl_component kComponents[] = {
    {"bad_env", "turns non-finite after `after` steps",
     R"json({"after": {"type": "integer", "default": 10, "min": 0, "doc": "good steps first"},
             "what": {"type": "string", "default": "nan_obs", "choices": ["nan_obs", "inf_reward"],
                      "doc": "which value goes bad"}})json"}};

}  // namespace

SRL_PLUGIN(SRL_KIND_ENVIRONMENT, "bad_env", "1.0.0", "test environment", kComponents,
           &srl::sdk::EnvAdapter<&Make>::kApi)
