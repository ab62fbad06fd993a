// The build's plugins, loaded once for every benchmark of the process.
#ifndef SRL_BENCHMARKS_BUNDLED_PLUGINS_H_
#define SRL_BENCHMARKS_BUNDLED_PLUGINS_H_

#include <filesystem>

#include "framework/host/plugin_registry.h"

namespace srl::bench {

inline const host::PluginRegistry& BundledPlugins() {
  static const host::PluginRegistry* registry = [] {
    auto* r = new host::PluginRegistry;
    r->LoadDirectories({std::filesystem::path(SRL_BENCH_PLUGIN_DIR)});
    return r;
  }();
  return *registry;
}

}  // namespace srl::bench

#endif  // SRL_BENCHMARKS_BUNDLED_PLUGINS_H_
