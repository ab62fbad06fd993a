#include "plugin_registry.h"

#include <dlfcn.h>
#include <algorithm>

#include <boost/dll/shared_library.hpp>
#include <cstddef>
#include <cstdlib>
#include <memory>
#include <string_view>

#include "abi_enum.h"
#include "error.h"
#include "library_probe.h"
#include "plain_name.h"
#include "suggest.h"

#ifndef SRL_BUILD_DIR
#define SRL_BUILD_DIR ""
#endif
#ifndef SRL_BUILD_PLUGIN_DIR
#define SRL_BUILD_PLUGIN_DIR ""
#endif
#ifndef SRL_PLUGIN_DIR_FROM_BINARY
#define SRL_PLUGIN_DIR_FROM_BINARY "../lib/safe-rl-bench/plugins"
#endif

namespace srl::host {
namespace {

// Libraries are never unloaded: they live in this process-wide list.
std::vector<std::unique_ptr<boost::dll::shared_library>>& KeptLibraries() {
  static auto* libraries = new std::vector<std::unique_ptr<boost::dll::shared_library>>();
  return *libraries;
}

bool IsLibrary(const std::filesystem::path& p) {
  const std::string ext = p.extension().string();
  return ext == ".so" || ext == ".dylib" || ext == ".dll";
}

// Sizes of the ABI 1.0 layouts. A later minor appends fields, so an older plugin's
// struct_size is smaller than the host's sizeof but never smaller than these.
constexpr size_t kInfoSizeV1_0 = offsetof(srl_plugin_info, api) + sizeof(void*);
constexpr size_t kEnvApiSizeV1_0 = offsetof(srl_env_api, step) + sizeof(void*);
constexpr size_t kAlgoApiSizeV1_0 = offsetof(srl_algo_api, load_state) + sizeof(void*);

// The dynamic loader's own words for why `path` cannot be loaded (Boost's error code
// alone says "Bad file descriptor" for a file that is not a library).
std::string LoaderReason(const std::filesystem::path& path, const std::string& fallback) {
  void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle != nullptr) {
    ::dlclose(handle);
    return fallback;
  }
  const char* reason = ::dlerror();
  return reason != nullptr ? reason : fallback;
}

const char* KindName(srl_plugin_kind kind) { return kind == SRL_KIND_ENVIRONMENT ? "environment" : "algorithm"; }

}  // namespace

void CheckDescriptor(const srl_plugin_info* info, const std::string& file) {
  if (info == nullptr) throw Error("plugin '" + file + "': " SRL_ENTRY_SYMBOL "() returned NULL");
  const std::string host_version = std::to_string(SRL_ABI_VERSION_MAJOR) + "." + std::to_string(SRL_ABI_VERSION_MINOR);
  const std::string plugin_version = std::to_string(info->abi_major) + "." + std::to_string(info->abi_minor);
  if (info->abi_major != SRL_ABI_VERSION_MAJOR) {
    throw Error("plugin '" + file + "' was built for ABI " + plugin_version + "; this host supports ABI " +
                host_version + " (the major version must match)");
  }
  if (info->abi_minor > SRL_ABI_VERSION_MINOR) {
    throw Error("plugin '" + file + "' was built for ABI " + plugin_version + ", newer than this host's ABI " +
                host_version + "; update safe-rl-bench");
  }
  if (info->struct_size < kInfoSizeV1_0) {
    throw Error("plugin '" + file + "' has a descriptor of " + std::to_string(info->struct_size) + " bytes; ABI " +
                host_version + " needs at least " + std::to_string(kInfoSizeV1_0));
  }
  const uint32_t kind = RawEnumValue(info->kind);
  if (kind != SRL_KIND_ENVIRONMENT && kind != SRL_KIND_ALGORITHM) {
    throw Error("plugin '" + file + "' has unknown kind " + std::to_string(static_cast<int32_t>(kind)));
  }
  if (info->name == nullptr || info->version == nullptr || info->api == nullptr || info->num_components == 0 ||
      info->components == nullptr) {
    throw Error("plugin '" + file + "' has an incomplete descriptor (name, version, components and api are required)");
  }
  if (!IsPlainName(info->name)) throw Error("plugin '" + file + "': its name '" + info->name + "' " + kPlainNameRule);
  for (uint32_t i = 0; i < info->num_components; ++i) {
    const char* name = info->components[i].name;
    if (name == nullptr) throw Error("plugin '" + file + "' has a component without a name");
    if (!IsPlainName(name)) throw Error("plugin '" + file + "': component name '" + name + "' " + kPlainNameRule);
    for (uint32_t j = 0; j < i; ++j) {
      if (std::string_view(name) == info->components[j].name) {
        throw Error("plugin '" + file + "' has two components named '" + name + "'");
      }
    }
  }
  // the function table must be complete for the kind
  if (info->kind == SRL_KIND_ENVIRONMENT) {
    const auto* api = static_cast<const srl_env_api*>(info->api);
    if (api->struct_size < kEnvApiSizeV1_0 || !api->create || !api->destroy || !api->spec || !api->reset ||
        !api->step) {
      throw Error("plugin '" + file + "' has an incomplete environment function table");
    }
  } else {
    const auto* api = static_cast<const srl_algo_api*>(info->api);
    if (api->struct_size < kAlgoApiSizeV1_0 || !api->create || !api->destroy || !api->update || !api->save_state ||
        !api->load_state) {
      throw Error("plugin '" + file + "' has an incomplete algorithm function table");
    }
  }
}

const LoadedPlugin& PluginRegistry::Load(const std::filesystem::path& path, bool probe) {
  const std::string file = path.string();
  // the file itself, by an absolute path: a bare name would send the loader searching the
  // system's library folders
  std::error_code exists_error;
  if (!std::filesystem::is_regular_file(path, exists_error)) {
    throw Error("cannot load plugin '" + file +
                "': " + (std::filesystem::exists(path, exists_error) ? "it is not a regular file" : "no such file"));
  }
  const std::filesystem::path absolute = std::filesystem::absolute(path);
  try {
    if (probe) ProbeLibraryLoad(absolute, SRL_ENTRY_SYMBOL);
  } catch (const Error& e) {
    load_faults_.push_back(e.what());
    throw;
  }
  auto library = std::make_unique<boost::dll::shared_library>();
  boost::dll::fs::error_code ec;
  // every symbol bound now: a plugin with an unresolved one is refused here, with the
  // loader's reason, instead of ending the process at its first call
  library->load(absolute.string(), boost::dll::load_mode::rtld_now | boost::dll::load_mode::rtld_local, ec);
  if (ec) throw Error("cannot load plugin '" + file + "': " + LoaderReason(absolute, ec.message()));
  if (!library->has(SRL_ENTRY_SYMBOL)) {
    throw Error("'" + file + "' is not a safe-rl-bench plugin: it exports no " SRL_ENTRY_SYMBOL "()");
  }
  auto entry = library->get<const srl_plugin_info*()>(SRL_ENTRY_SYMBOL);
  const srl_plugin_info* info = entry();
  CheckDescriptor(info, file);
  // a plugin name claimed twice: neither library silently wins, both are refused when asked for
  std::vector<std::filesystem::path> rivals;
  for (LoadedPlugin& p : plugins_) {
    if (p.info->kind != info->kind || std::string_view(p.info->name) != info->name) continue;
    p.rivals.push_back(path);
    rivals.push_back(p.path);
    problems_.push_back("plugin '" + file + "' is named '" + info->name + "', like '" + p.path.string() +
                        "'; neither is used until one is renamed or removed from the search path");
  }
  std::vector<bool> shared(info->num_components, false);
  for (uint32_t i = 0; i < info->num_components; ++i) {
    for (LoadedPlugin& p : plugins_) {
      if (p.info->kind != info->kind) continue;
      for (uint32_t j = 0; j < p.info->num_components; ++j) {
        if (std::string_view(info->components[i].name) != p.info->components[j].name) continue;
        shared[i] = true;
        p.shared[j] = true;
        problems_.push_back("'" + file + "': its " + KindName(info->kind) + " '" + info->components[i].name +
                            "' is also in '" + p.path.string() + "'; name one as " + info->name + ":" +
                            info->components[i].name + " or " + p.info->name + ":" + info->components[i].name);
      }
    }
  }
  KeptLibraries().push_back(std::move(library));
  plugins_.push_back(LoadedPlugin{path, info, std::move(shared), std::move(rivals)});
  return plugins_.back();
}

void PluginRegistry::LoadDirectories(const std::vector<std::filesystem::path>& dirs) {
  std::vector<std::filesystem::path> bundled;
  for (const auto& dir : BundledDirectories()) {
    std::error_code ec;
    const auto canonical = std::filesystem::canonical(dir, ec);
    if (!ec) bundled.push_back(canonical);
  }
  std::vector<std::filesystem::path> seen;
  for (const auto& dir : dirs) {
    std::error_code ec;
    if (!std::filesystem::is_directory(dir, ec)) continue;
    const auto canonical = std::filesystem::canonical(dir, ec);
    if (ec || std::find(seen.begin(), seen.end(), canonical) != seen.end()) continue;
    seen.push_back(canonical);
    std::vector<std::filesystem::path> files;
    for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
      std::error_code entry_ec;  // a symlink loop or dangling link is no library
      if (entry.is_regular_file(entry_ec) && IsLibrary(entry.path())) files.push_back(entry.path());
    }
    std::sort(files.begin(), files.end());
    const bool probe = std::find(bundled.begin(), bundled.end(), canonical) == bundled.end();
    for (const auto& f : files) {
      try {
        Load(f, probe);
      } catch (const Error& e) {
        problems_.push_back(e.what());
      }
    }
  }
}

ComponentRef PluginRegistry::Find(srl_plugin_kind kind, const std::string& name) const { return Lookup(&kind, name); }

ComponentRef PluginRegistry::FindAnyKind(const std::string& name) const { return Lookup(nullptr, name); }

ComponentRef PluginRegistry::Lookup(const srl_plugin_kind* kind, const std::string& name) const {
  const std::string what = kind == nullptr ? "algorithm or environment" : KindName(*kind);
  const size_t colon = name.find(':');
  const std::string plugin = colon == std::string::npos ? "" : name.substr(0, colon);
  const std::string component = colon == std::string::npos ? name : name.substr(colon + 1);
  std::vector<ComponentRef> found;
  std::vector<std::string> names;
  for (const LoadedPlugin& p : plugins_) {
    if (kind != nullptr && p.info->kind != *kind) continue;
    for (uint32_t i = 0; i < p.info->num_components; ++i) {
      const ComponentRef ref{&p, &p.info->components[i]};
      names.push_back(p.shared[i] ? ref.QualifiedName() : ref.component->name);
      if (component == ref.component->name && (plugin.empty() || plugin == p.info->name)) found.push_back(ref);
    }
  }
  for (const ComponentRef& ref : found) {
    const LoadedPlugin& p = *ref.plugin;
    if (p.rivals.empty()) continue;
    std::string files = "'" + p.path.string() + "'";
    for (const auto& rival : p.rivals) files += " and '" + rival.string() + "'";
    throw Error(what + " '" + name + "' comes from plugin '" + p.info->name + "', a name that " + files +
                " both claim; rename one of them or remove it from the search path (--plugin-dir, SRL_PLUGIN_PATH)");
  }
  if (found.size() == 1) return found.front();
  if (found.size() > 1) {
    std::string plugins;
    for (const ComponentRef& ref : found) {
      plugins += (plugins.empty() ? "" : ", ") + ref.QualifiedName() + " (" + ref.plugin->path.string() + ")";
    }
    throw Error(what + " '" + name + "' is provided by " + std::to_string(found.size()) + " plugins: " + plugins +
                "; name the one to use");
  }
  std::string message = "unknown " + what + " '" + Abbreviated(name) + "'" + SuggestName(name, names);
  if (names.empty()) message += "; no " + what + " plugins were found";
  if (!problems_.empty()) {
    message += "; " + std::to_string(problems_.size()) + " plugin librar" +
               (problems_.size() == 1 ? "y was" : "ies were") + " refused (see `safe-rl-bench list`)";
  }
  throw Error(message);
}

std::vector<std::filesystem::path> PluginRegistry::SearchPath(const std::vector<std::filesystem::path>& extra) {
  std::vector<std::filesystem::path> dirs = extra;
  if (const char* env = std::getenv("SRL_PLUGIN_PATH")) {
    std::string list = env;
    size_t start = 0;
    while (start <= list.size()) {
      const size_t end = std::min(list.find(':', start), list.size());
      if (end > start) dirs.emplace_back(list.substr(start, end - start));
      start = end + 1;
    }
  }
  for (auto& dir : BundledDirectories()) dirs.push_back(std::move(dir));
  return dirs;
}

std::vector<std::filesystem::path> PluginRegistry::BundledDirectories() {
  std::vector<std::filesystem::path> dirs;
  std::error_code ec;
  const std::filesystem::path binary = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return dirs;
  // an installed binary: PREFIX/bin/safe-rl-bench finds PREFIX/lib/safe-rl-bench/plugins
  dirs.push_back((binary.parent_path() / SRL_PLUGIN_DIR_FROM_BINARY).lexically_normal());
  // a binary of the build tree (the host, a test): the build's plugin folder
  const std::filesystem::path build = std::filesystem::path(SRL_BUILD_DIR).lexically_normal();
  const auto [end, unused] = std::mismatch(build.begin(), build.end(), binary.begin(), binary.end());
  if (!build.empty() && end == build.end()) dirs.emplace_back(SRL_BUILD_PLUGIN_DIR);
  return dirs;
}

}  // namespace srl::host
