// An algorithm plugin with two components, one named like a bundled algorithm (`ppo`): a
// clash must make that one name ambiguous, not remove the library's other component.
#include <cstring>

#include "srl/abi/srl_algo.h"

namespace {

srl_status Create(const char*, const char*, srl_algo** out, srl_error*) {
  static int instance;
  *out = reinterpret_cast<srl_algo*>(&instance);
  return SRL_OK;
}
void Destroy(srl_algo*) {}
srl_status Update(srl_algo*, const srl_batch*, const srl_policy_service*, srl_buffer* stats, srl_error*) {
  stats->size = 2;
  if (stats->capacity < 3) return SRL_ERR_BUFFER_TOO_SMALL;
  std::memcpy(stats->data, "{}", 3);
  return SRL_OK;
}
srl_status SaveState(const srl_algo*, srl_buffer* out, srl_error* err) {
  return Update(nullptr, nullptr, nullptr, out, err);
}
srl_status LoadState(srl_algo*, const char*, size_t, srl_error*) { return SRL_OK; }

const srl_component kComponents[] = {{"ppo", "clashes with the bundled ppo", "{}"},
                                     {"shadowing_algo", "a component of its own", "{}"}};
const srl_algo_api kApi = {sizeof(srl_algo_api), &Create, &Destroy, &Update, &SaveState, &LoadState};

}  // namespace

extern "C" SRL_EXPORT const srl_plugin_info* srl_get_plugin_info(void) {
  static const srl_plugin_info info = {SRL_ABI_VERSION_MAJOR,
                                       SRL_ABI_VERSION_MINOR,
                                       sizeof(srl_plugin_info),
                                       SRL_KIND_ALGORITHM,
                                       "shadowing",
                                       "1.0.0",
                                       "test",
                                       2,
                                       kComponents,
                                       &kApi};
  return &info;
}
