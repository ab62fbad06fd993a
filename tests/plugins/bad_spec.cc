// An environment family, written against the bare C ABI, whose component `bad_spec` reports
// the spec defect its configuration names, to test that the host checks every field of an
// environment's spec before it uses one.
#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include "srl/abi/srl_env.h"
#include "srl/abi/srl_plugin.h"

namespace {

struct BadSpec {
  std::string defect;
};

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kLow[2] = {-1.0, -1.0}, kHigh[2] = {1.0, 1.0};
const double kInverted[2] = {1.0, -1.0}, kNotFinite[2] = {kNaN, 1.0};
const char* const kNames[2] = {"speed", nullptr};
const char* const kRepeated[2] = {"speed", "speed"};
const char* const kUnsafe[1] = {"speed,cost"};

srl_status Create(const char*, const char* config, srl_env** out, srl_error*) {
  // the configuration is {"defect": "..."}: take the text between the last pair of quotes
  const std::string text = config;
  const size_t end = text.rfind('"'), start = text.rfind('"', end - 1);
  *out = reinterpret_cast<srl_env*>(new BadSpec{text.substr(start + 1, end - start - 1)});
  return SRL_OK;
}
void Destroy(srl_env* env) { delete reinterpret_cast<BadSpec*>(env); }
srl_status Spec(const srl_env* env, srl_env_spec* s, srl_error*) {
  const std::string& d = reinterpret_cast<const BadSpec*>(env)->defect;
  *s = srl_env_spec{sizeof(srl_env_spec), 3, SRL_SPACE_BOX, 2, 0, kLow, kHigh, 100, 5.0, 0.99, 1, kNames, nullptr,
                    SRL_OBS_VECTOR};
  if (d == "negative_metrics") s->num_metrics = -3;
  if (d == "null_metric_name") s->num_metrics = 2;
  if (d == "inverted_bounds") s->action_high = kInverted;
  if (d == "non_finite_bounds") s->action_low = kNotFinite;
  if (d == "non_finite_limit") s->default_cost_limit = std::numeric_limits<double>::infinity();
  if (d == "gamma_above_one") s->default_cost_gamma = 1.5;
  if (d == "zero_obs") s->obs_dim = 0;
  if (d == "repeated_metric") s->num_metrics = 2, s->metric_names = kRepeated;
  if (d == "unsafe_metric_name") s->metric_names = kUnsafe;
  if (d == "unsafe_cost_label") s->cost_label = "speed limit";
  if (d == "unknown_obs_kind") s->obs_kind = 7;
  // declared one-hot, observes zeros
  if (d == "not_one_hot") s->obs_kind = SRL_OBS_ONE_HOT;
  return SRL_OK;
}
srl_status Reset(srl_env*, uint64_t, double* obs, srl_error*) {
  std::memset(obs, 0, 3 * sizeof(double));
  return SRL_OK;
}
srl_status Step(srl_env*, const double*, int32_t, srl_step_result* out, srl_error*) {
  std::memset(out->obs, 0, 3 * sizeof(double));
  out->metrics[0] = 0.0;  // the one metric a trainable spec declares
  out->reward = out->cost = 0.0;
  out->terminated = out->truncated = 0;
  return SRL_OK;
}

const srl_component kComponents[] = {{"bad_spec", "reports the spec defect its configuration names",
                                      R"json({"defect": {"type": "string", "default": "none",
             "choices": ["none", "negative_metrics", "null_metric_name", "inverted_bounds", "non_finite_bounds",
                         "non_finite_limit", "gamma_above_one", "zero_obs", "repeated_metric",
                         "unsafe_metric_name", "unsafe_cost_label", "unknown_obs_kind", "not_one_hot"],
             "doc": "which field of the spec is wrong"}})json"}};
const srl_env_api kApi = {sizeof(srl_env_api), &Create, &Destroy, &Spec, &Reset, &Step, /*render=*/nullptr};

}  // namespace

extern "C" SRL_EXPORT const srl_plugin_info* srl_get_plugin_info(void) {
  static const srl_plugin_info info = {SRL_ABI_VERSION_MAJOR,
                                       SRL_ABI_VERSION_MINOR,
                                       sizeof(srl_plugin_info),
                                       SRL_KIND_ENVIRONMENT,
                                       "bad_spec",
                                       "1.0.0",
                                       "test",
                                       1,
                                       kComponents,
                                       &kApi};
  return &info;
}
