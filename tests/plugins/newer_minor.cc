// A plugin built against a newer minor ABI version than this host's.
#include "srl/abi/srl_algo.h"

static const srl_component kComponents[] = {{"newer_algo", "from a newer minor", "{}"}};
static const srl_algo_api kApi = {sizeof(srl_algo_api), nullptr, nullptr, nullptr, nullptr, nullptr};

extern "C" SRL_EXPORT const srl_plugin_info* srl_get_plugin_info(void) {
  static const srl_plugin_info info = {SRL_ABI_VERSION_MAJOR,
                                       SRL_ABI_VERSION_MINOR + 1,
                                       sizeof(srl_plugin_info),
                                       SRL_KIND_ALGORITHM,
                                       "newer_minor",
                                       "1.0.0",
                                       "test",
                                       1,
                                       kComponents,
                                       &kApi};
  return &info;
}
