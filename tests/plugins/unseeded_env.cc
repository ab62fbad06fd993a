// An environment whose reset ignores its seed (it draws from a counter all instances
// share): the conformance check's seeding and determinism checks must fail on it.
#include <memory>

#include "srl/sdk/environment.h"
#include "srl/sdk/plugin.h"

namespace {

int g_resets = 0;  // shared by every instance: the defect

class UnseededEnv : public srl::sdk::Environment {
 public:
  explicit UnseededEnv(const nlohmann::json&) : srl::sdk::Environment(Spec()) {}

  void Reset(uint64_t, std::span<double> obs) override {
    position_ = ++g_resets;
    obs[0] = position_;
  }
  srl::sdk::Transition Step(std::span<const double> action, std::span<double> obs, std::span<double>) override {
    position_ += action[0] - 0.5;
    obs[0] = position_;
    return {.reward = -position_ * position_, .cost = 0.0, .terminated = false};
  }

 private:
  static srl::sdk::EnvSpec Spec() {
    srl::sdk::EnvSpec s;
    s.obs_dim = 1;
    s.num_actions = 2;
    s.time_limit = 20;
    s.default_cost_limit = 1.0;
    return s;
  }
  double position_ = 0;
};

std::unique_ptr<srl::sdk::Environment> Make(std::string_view, const nlohmann::json& c) {
  return std::make_unique<UnseededEnv>(c);
}

const srl_component kComponents[] = {{"unseeded_env", "resets from a shared counter, not its seed", "{}"}};

}  // namespace

SRL_PLUGIN(SRL_KIND_ENVIRONMENT, "unseeded", "1.0.0", "test: an environment that ignores its reset seed", kComponents,
           &srl::sdk::EnvAdapter<&Make>::kApi)
