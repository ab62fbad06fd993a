// A plugin built for an ABI major version this host does not speak.
#include "srl/abi/srl_algo.h"

static const srl_component kComponents[] = {{"future_algo", "from ABI 2", "{}"}};
static const srl_algo_api kApi = {sizeof(srl_algo_api), nullptr, nullptr, nullptr, nullptr, nullptr};

extern "C" SRL_EXPORT const srl_plugin_info* srl_get_plugin_info(void) {
  static const srl_plugin_info info = {SRL_ABI_VERSION_MAJOR + 1,
                                       0,
                                       sizeof(srl_plugin_info),
                                       SRL_KIND_ALGORITHM,
                                       "wrong_major",
                                       "9.9.9",
                                       "test",
                                       1,
                                       kComponents,
                                       &kApi};
  return &info;
}
