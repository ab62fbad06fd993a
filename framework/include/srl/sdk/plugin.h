// SRL_PLUGIN defines a plugin's one exported entry point and its static descriptor.
#ifndef SRL_SDK_PLUGIN_H_
#define SRL_SDK_PLUGIN_H_

#include <iterator>

#include "srl/abi/srl_plugin.h"

// Use once per library, at namespace scope:
//   SRL_PLUGIN(SRL_KIND_ALGORITHM, "ppo", "1.0.0", "one line", kComponents, &api)
// where kComponents is a static srl_component array.
#define SRL_PLUGIN(kind, name, version, description, components, api)                  \
  extern "C" SRL_EXPORT const srl_plugin_info* srl_get_plugin_info(void) {             \
    static const srl_plugin_info info = {SRL_ABI_VERSION_MAJOR,                        \
                                         SRL_ABI_VERSION_MINOR,                        \
                                         sizeof(srl_plugin_info),                      \
                                         kind,                                         \
                                         name,                                         \
                                         version,                                      \
                                         description,                                  \
                                         static_cast<uint32_t>(std::size(components)), \
                                         components,                                   \
                                         api};                                         \
    return &info;                                                                      \
  }

#endif  // SRL_SDK_PLUGIN_H_
