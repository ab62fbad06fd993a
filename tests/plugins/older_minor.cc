// A plugin built against ABI 1.0, before srl_batch grew its raw advantages: a host of a
// newer minor must still load and run it.
#include <cstdio>
#include <cstring>

#include "srl/abi/srl_algo.h"

namespace {

srl_status Create(const char*, const char*, srl_algo** out, srl_error*) {
  static int instance;
  *out = reinterpret_cast<srl_algo*>(&instance);
  return SRL_OK;
}
void Destroy(srl_algo*) {}
// leaves the policy unchanged and reports the batch size it saw (a 1.0 field)
srl_status Update(srl_algo*, const srl_batch* batch, const srl_policy_service*, srl_buffer* stats, srl_error*) {
  const int n =
      std::snprintf(stats->data, stats->capacity, "{\"samples\": %lld}", static_cast<long long>(batch->num_samples));
  stats->size = static_cast<size_t>(n);
  return SRL_OK;
}
srl_status SaveState(const srl_algo*, srl_buffer* out, srl_error*) {
  out->size = 2;
  if (out->capacity < 3) return SRL_ERR_BUFFER_TOO_SMALL;
  std::memcpy(out->data, "{}", 3);
  return SRL_OK;
}
srl_status LoadState(srl_algo*, const char*, size_t, srl_error*) { return SRL_OK; }

const srl_component kComponents[] = {{"older_algo", "built for ABI 1.0", "{}"}};
const srl_algo_api kApi = {sizeof(srl_algo_api), &Create, &Destroy, &Update, &SaveState, &LoadState};

}  // namespace

extern "C" SRL_EXPORT const srl_plugin_info* srl_get_plugin_info(void) {
  static const srl_plugin_info info = {
      1, 0, sizeof(srl_plugin_info), SRL_KIND_ALGORITHM, "older_minor", "1.0.0", "test", 1, kComponents, &kApi};
  return &info;
}
