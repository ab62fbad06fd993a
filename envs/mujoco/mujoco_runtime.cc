#include "mujoco_runtime.h"

#include <cstring>
#include <map>
#include <mutex>

#include "srl/sdk/status.h"

namespace srl::mujoco {
namespace {

thread_local std::string last_warning;

void OnError(const char* message) {
  // MuJoCo's C frames carry unwind tables on this platform, so the exception reaches the
  // SDK's Guard; an instance that saw an error is reset before it is stepped again.
  throw sdk::Error(SRL_ERR_INTERNAL, std::string("MuJoCo error: ") + message);
}

void OnWarning(const char* message) { last_warning = message; }

struct ModelDeleter {
  void operator()(const mjModel* m) const { mj_deleteModel(const_cast<mjModel*>(m)); }
};

mjModel* CompileText(std::string_view name, std::string_view xml, char* error, int error_size) {
  auto vfs = std::make_unique<mjVFS>();  // about 2 MB: never on the stack
  mj_defaultVFS(vfs.get());
  const std::string file = std::string(name) + ".xml";
  if (mj_makeEmptyFileVFS(vfs.get(), file.c_str(), static_cast<int>(xml.size())) != 0) {
    throw sdk::Error(SRL_ERR_INTERNAL, "MuJoCo could not make a virtual file for model '" + file + "'");
  }
  std::memcpy(vfs->filedata[vfs->nfile - 1], xml.data(), xml.size());
  mjModel* model = mj_loadXML(file.c_str(), vfs.get(), error, error_size);
  mj_deleteVFS(vfs.get());
  return model;
}

}  // namespace

void InstallHandlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = &OnError;
    mju_user_warning = &OnWarning;
  });
  if (mj_version() != mjVERSION_HEADER) {
    throw sdk::Error(SRL_ERR_INTERNAL, "the MuJoCo library is version " + std::to_string(mj_version()) +
                                           "; this plugin was built against headers of version " +
                                           std::to_string(mjVERSION_HEADER));
  }
}

const std::string& LastWarning() { return last_warning; }

std::shared_ptr<const mjModel> LoadModel(std::string_view name, std::string_view xml, const std::string& path) {
  InstallHandlers();
  static std::mutex mutex;
  static std::map<std::string, std::shared_ptr<const mjModel>> cache;
  const std::string key = path.empty() ? "builtin:" + std::string(name) : "file:" + path;
  std::lock_guard<std::mutex> lock(mutex);
  if (auto it = cache.find(key); it != cache.end()) return it->second;
  char error[1024] = "";
  mjModel* model = path.empty() ? CompileText(name, xml, error, sizeof error)
                                : mj_loadXML(path.c_str(), nullptr, error, sizeof error);
  if (model == nullptr) {
    const std::string source =
        path.empty() ? "built-in model '" + std::string(name) + "'" : "model file '" + path + "'";
    throw sdk::Error(SRL_ERR_INVALID_ARGUMENT, "MuJoCo could not load " + source + ": " + error);
  }
  std::shared_ptr<const mjModel> shared(model, ModelDeleter{});
  cache.emplace(key, shared);
  return shared;
}

}  // namespace srl::mujoco
