// An algorithm whose update dereferences a null pointer: a crash in an algorithm's call,
// for the host's containment tests.
#include "srl/abi/srl_algo.h"
#include "srl/sdk/plugin.h"

namespace {

srl_status Create(const char*, const char*, srl_algo** out, srl_error*) {
  static int instance;
  *out = reinterpret_cast<srl_algo*>(&instance);
  return SRL_OK;
}
void Destroy(srl_algo*) {}
srl_status Update(srl_algo*, const srl_batch*, const srl_policy_service*, srl_buffer*, srl_error*) {
  *static_cast<volatile int*>(nullptr) = 1;
  return SRL_OK;
}
srl_status SaveState(const srl_algo*, srl_buffer* out, srl_error*) {
  out->size = 0;
  return SRL_OK;
}
srl_status LoadState(srl_algo*, const char*, size_t, srl_error*) { return SRL_OK; }

const srl_component kComponents[] = {{"faulty_algo", "crashes in update", "{}"}};
const srl_algo_api kApi = {sizeof(srl_algo_api), &Create, &Destroy, &Update, &SaveState, &LoadState};

}  // namespace

SRL_PLUGIN(SRL_KIND_ALGORITHM, "faulty_algo", "1.0.0", "test algorithm", kComponents, &kApi)
