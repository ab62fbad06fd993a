// A plugin that needs a symbol no library provides: with lazy binding it would load and
// then end the process at its first call; the host must refuse it when loading.
#include "srl/abi/srl_plugin.h"

extern "C" const srl_plugin_info* srl_test_symbol_nobody_defines(void);

extern "C" SRL_EXPORT const srl_plugin_info* srl_get_plugin_info(void) { return srl_test_symbol_nobody_defines(); }
