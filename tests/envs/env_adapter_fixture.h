// An environment family behind the SDK's C adapter, as the host sees it: a factory that
// remembers the last environment it built, and a fixture that creates one instance and
// resets and steps it through that family's srl_env_api table. A test program defines
// its factory, takes EnvAdapter<&Factory>::kApi, and derives from AdapterFixture.
#ifndef SRL_TESTS_ENVS_ENV_ADAPTER_FIXTURE_H_
#define SRL_TESTS_ENVS_ENV_ADAPTER_FIXTURE_H_

#include <gtest/gtest.h>

#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "srl/sdk/environment.h"

namespace srl::envs_testing {

// The environment the test factory built last; a factory calls Remember on what it returns.
inline sdk::Environment*& LastCreated() {
  static sdk::Environment* last = nullptr;
  return last;
}

inline std::unique_ptr<sdk::Environment> Remember(std::unique_ptr<sdk::Environment> env) {
  LastCreated() = env.get();
  return env;
}

// `Api` returns the table under test; `Env` is the class the factory builds.
template <const srl_env_api& (*Api)(), typename Env>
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

}  // namespace srl::envs_testing

#endif  // SRL_TESTS_ENVS_ENV_ADAPTER_FIXTURE_H_
