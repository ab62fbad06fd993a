// A shared library that is not a plugin: it exports no srl_get_plugin_info.
extern "C" __attribute__((visibility("default"))) int srl_something_else(void) { return 42; }
