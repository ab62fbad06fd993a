// An environment with one deliberate fault of a plugin author's kind, chosen by its
// `fault` setting, after `after` good steps of the instance (counted across episodes): a
// crash in step (null pointer, abort, stack overflow), or a step that writes more or fewer
// values than its spec declares. The host's containment tests train and check it.
#include <cstdlib>
#include <memory>
#include <string>

#include "srl/sdk/environment.h"
#include "srl/sdk/plugin.h"

namespace {

constexpr int kObs = 6, kMetrics = 2;

// Recursion the compiler cannot turn into a loop: the stack runs out.
int Deeper(volatile int* depth) {
  volatile char frame[512];
  frame[0] = static_cast<char>(*depth);
  ++*depth;
  return Deeper(depth) + frame[0];
}

class FaultyEnv : public srl::sdk::Environment {
 public:
  explicit FaultyEnv(const nlohmann::json& c)
      : srl::sdk::Environment(Spec()), fault_(c.at("fault")), after_(c.at("after")) {}

  void Reset(uint64_t, std::span<double> obs) override { Fill(obs.data(), kObs); }
  srl::sdk::Transition Step(std::span<const double>, std::span<double> obs, std::span<double> metrics) override {
    const bool faulty = ++steps_ > after_;
    int obs_written = kObs, metrics_written = kMetrics;
    if (faulty) {
      if (fault_ == "null_step") *static_cast<volatile int*>(nullptr) = 1;
      if (fault_ == "abort_step") std::abort();
      if (fault_ == "stack_overflow") {
        volatile int depth = 0;
        Deeper(&depth);
      }
      if (fault_ == "long_obs") obs_written = kObs + 2;
      if (fault_ == "short_obs") obs_written = kObs - 2;
      if (fault_ == "far_obs") obs.data()[kObs + 200] = 1.0;  // past the canary words, into the next page
      if (fault_ == "long_metrics") metrics_written = kMetrics + 1;
    }
    Fill(obs.data(), obs_written);
    Fill(metrics.data(), metrics_written);
    return {.reward = 1.0, .cost = 0.0, .terminated = false};
  }

 private:
  static srl::sdk::EnvSpec Spec() {
    srl::sdk::EnvSpec s;
    s.obs_dim = kObs;
    s.num_actions = 2;
    s.time_limit = 50;
    s.default_cost_limit = 1.0;
    s.metric_names = {"first", "second"};
    return s;
  }
  // Writes `count` values from `out` on, whatever the spec says.
  static void Fill(double* out, int count) {
    for (int i = 0; i < count; ++i) out[i] = 0.25 * i;
  }

  std::string fault_;
  int after_;
  int steps_ = 0;
};

std::unique_ptr<srl::sdk::Environment> Make(std::string_view, const nlohmann::json& c) {
  return std::make_unique<FaultyEnv>(c);
}

const srl_component kComponents[] = {{"faulty_env", "one deliberate plugin fault after `after` steps",
                                      R"json({"fault": {"type": "string", "default": "none",
                       "choices": ["none", "null_step", "abort_step", "stack_overflow", "long_obs", "short_obs",
                                   "far_obs", "long_metrics"],
                       "doc": "the fault"},
             "after": {"type": "integer", "default": 10, "min": 0, "doc": "good steps first"}})json"}};

}  // namespace

// built twice: as itself, and as an impostor named like a bundled plugin (FAULTY_ENV_PLUGIN_NAME)
#ifndef FAULTY_ENV_PLUGIN_NAME
#define FAULTY_ENV_PLUGIN_NAME "faulty_env"
#endif

SRL_PLUGIN(SRL_KIND_ENVIRONMENT, FAULTY_ENV_PLUGIN_NAME, "1.0.0", "test environment", kComponents,
           &srl::sdk::EnvAdapter<&Make>::kApi)
