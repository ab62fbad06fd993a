// The classic environments behind the SDK's C adapter, as the host sees them: a factory
// that remembers the last environment it built, and a fixture that creates one instance
// and resets and steps it through the srl_env_api table.
#ifndef SRL_TESTS_ENVS_ADAPTER_FIXTURE_H_
#define SRL_TESTS_ENVS_ADAPTER_FIXTURE_H_

#include <gtest/gtest.h>

#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "envs/classic/cartsafe.h"
#include "envs/classic/gridnav.h"
#include "srl/sdk/environment.h"

namespace srl::classic::testing {

inline sdk::Environment*& LastCreated() {
  static sdk::Environment* last = nullptr;
  return last;
}

inline std::unique_ptr<sdk::Environment> Make(std::string_view name, const nlohmann::json& config) {
  std::unique_ptr<sdk::Environment> env;
  if (name == "cartsafe") {
    env = std::make_unique<CartSafe>(config);
  } else if (name == "gridnav") {
    env = std::make_unique<GridNav>(config);
  } else {
    throw sdk::Error(SRL_ERR_INVALID_ARGUMENT, "no environment '" + std::string(name) + "'");
  }
  LastCreated() = env.get();
  return env;
}

inline const srl_env_api& Api() { return sdk::EnvAdapter<&Make>::kApi; }

template <typename Env>
class AdapterFixture : public ::testing::Test {
 protected:
  // Creates component `name` and sizes the observation and metric buffers from its spec.
  void CreateInstance(const char* name, const nlohmann::json& config) {
    const std::string text = config.dump();
    ASSERT_EQ(Api().create(name, text.c_str(), &env_, Err()), SRL_OK) << msg_;
    ASSERT_NE(env_, nullptr);
    instance_ = dynamic_cast<Env*>(LastCreated());
    ASSERT_NE(instance_, nullptr);
    obs_.assign(instance_->spec().obs_dim, -1.0);
    metrics_.assign(instance_->spec().metric_names.size(), 0.0);
  }
  void TearDown() override { Api().destroy(env_); }

  srl_error* Err() {
    msg_[0] = '\0';
    err_ = srl_error{msg_, sizeof msg_};
    return &err_;
  }
  srl_status Reset(uint64_t seed) { return Api().reset(env_, seed, obs_.data(), Err()); }
  srl_status Step(double action) { return StepN(&action, 1); }
  srl_status StepN(const double* action, int32_t len) {
    out_ = srl_step_result{obs_.data(), metrics_.data(), 0.0, 0.0, -1, -1};
    return Api().step(env_, action, len, &out_, Err());
  }

  srl_env* env_ = nullptr;
  Env* instance_ = nullptr;
  char msg_[512] = {};
  srl_error err_{};
  std::vector<double> obs_, metrics_;
  srl_step_result out_{};
};

}  // namespace srl::classic::testing

#endif  // SRL_TESTS_ENVS_ADAPTER_FIXTURE_H_
