// Finds, loads and checks plugin libraries. Every library stays loaded for the life of
// the registry's process, so no object a plugin created can outlive its code.
#ifndef SRL_HOST_PLUGIN_REGISTRY_H_
#define SRL_HOST_PLUGIN_REGISTRY_H_

#include <filesystem>
#include <string>
#include <vector>

#include "srl/abi/srl_algo.h"
#include "srl/abi/srl_env.h"
#include "srl/abi/srl_plugin.h"

namespace srl::host {

// One loaded library and its checked descriptor.
struct LoadedPlugin {
  std::filesystem::path path;
  const srl_plugin_info* info = nullptr;
  // per component: another library provides one of the same kind and name, so it is found
  // only by its qualified name PLUGIN:COMPONENT
  std::vector<bool> shared;
  // the other libraries of the same kind that claim this plugin name: while there is any,
  // none of them is used (which one was meant cannot be told)
  std::vector<std::filesystem::path> rivals;
};

// A component (environment or algorithm) and the plugin that provides it.
struct ComponentRef {
  const LoadedPlugin* plugin = nullptr;
  const srl_component* component = nullptr;
  // "PLUGIN:COMPONENT", the name that finds this component whatever else is loaded
  std::string QualifiedName() const { return std::string(plugin->info->name) + ":" + component->name; }
  const srl_env_api* env_api() const { return static_cast<const srl_env_api*>(plugin->info->api); }
  const srl_algo_api* algo_api() const { return static_cast<const srl_algo_api*>(plugin->info->api); }
};

class PluginRegistry {
 public:
  // Loads (binding every symbol at once) and checks one library; throws Error naming the
  // file and the problem. With `probe`, it is first loaded in a child process
  // (library_probe.h), so a library that crashes while loading is refused, not fatal. A component named like one
  // already loaded is kept, and both are marked shared (recorded in problems()): neither is
  // found by its bare name any more. Two libraries that claim one plugin name are both
  // kept as rivals (recorded in problems()): neither is found until one is gone.
  const LoadedPlugin& Load(const std::filesystem::path& path, bool probe = true);

  // Loads every plugin library (*.so, *.dylib, *.dll) in `dirs`, in order; libraries that
  // fail to load are recorded in problems() rather than thrown. Missing dirs are skipped.
  // Every library is probed first but those of BundledDirectories(), built and tested with
  // this host.
  void LoadDirectories(const std::vector<std::filesystem::path>& dirs);

  // The component called `name` of the given kind: a bare component name ("ppo") or one
  // qualified by its plugin's name ("ppo:ppo"), which a component that several plugins
  // provide needs. Throws Error with suggestions, or naming the plugins of a shared name.
  ComponentRef Find(srl_plugin_kind kind, const std::string& name) const;
  // As Find, among the components of both kinds (`describe` takes either).
  ComponentRef FindAnyKind(const std::string& name) const;

  const std::vector<LoadedPlugin>& plugins() const { return plugins_; }
  // "path: message" for each library in the searched folders that was refused.
  const std::vector<std::string>& problems() const { return problems_; }
  // Those of problems() whose library crashed, exited or hung while loading.
  const std::vector<std::string>& load_faults() const { return load_faults_; }

  // The default search path: `extra` (from --plugin-dir), then SRL_PLUGIN_PATH
  // (colon-separated), then the installed plugins beside the running binary
  // (<binary's folder>/../lib/safe-rl-bench/plugins), then, for a binary inside the build
  // tree, the build's plugin folder.
  static std::vector<std::filesystem::path> SearchPath(const std::vector<std::filesystem::path>& extra);
  // The folders of the plugins that come with this host: the installed ones beside the
  // binary and, for a binary inside the build tree, the build's.
  static std::vector<std::filesystem::path> BundledDirectories();

 private:
  // Find among the components of `*kind`, or of both kinds when `kind` is null.
  ComponentRef Lookup(const srl_plugin_kind* kind, const std::string& name) const;

  std::vector<LoadedPlugin> plugins_;
  std::vector<std::string> problems_;
  std::vector<std::string> load_faults_;
};

// Checks a descriptor for compatibility with this host; throws Error on refusal.
void CheckDescriptor(const srl_plugin_info* info, const std::string& file);

}  // namespace srl::host

#endif  // SRL_HOST_PLUGIN_REGISTRY_H_
