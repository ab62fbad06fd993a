// One object a plugin made for the host (an algorithm or environment instance): created
// through its API's create() with a resolved configuration, destroyed with it, and every
// failed call turned into an Error that names the component and quotes the plugin's message.
#ifndef SRL_HOST_PLUGIN_OBJECT_H_
#define SRL_HOST_PLUGIN_OBJECT_H_

#include <nlohmann/json.hpp>
#include <string>
#include <utility>

#include "error.h"
#include "plugin_call.h"
#include "srl/abi/srl_plugin.h"

namespace srl::host {

// `Api` is srl_algo_api or srl_env_api, `Handle` srl_algo or srl_env.
template <typename Api, typename Handle>
class PluginObject {
 public:
  // `kind` ("algorithm", "environment") and `name` name it in errors. Throws Error.
  PluginObject(const Api* api, const char* kind, std::string name, const nlohmann::json& config)
      : api_(api), kind_(kind), name_(std::move(name)) {
    const std::string json = config.dump();
    const ScopedPluginCall scope(Site("create"));
    const srl_status status = api_->create(name_.c_str(), json.c_str(), &handle_, &err_);
    if (status != SRL_OK || handle_ == nullptr) Fail("create", status);
  }
  ~PluginObject() {
    const ScopedPluginCall scope(Site("destroy"));
    api_->destroy(handle_);
  }
  PluginObject(const PluginObject&) = delete;
  PluginObject& operator=(const PluginObject&) = delete;

  const Api& api() const { return *api_; }
  Handle* handle() const { return handle_; }
  // The error slot to pass to each call; its message is quoted by Fail.
  srl_error* err() const { return &err_; }
  // "algorithm 'cpo'".
  std::string Describe() const { return std::string(kind_) + " '" + name_ + "'"; }

  // Throws Error: "<kind> '<name>' <call>() failed (status S): <the plugin's message>".
  [[noreturn]] void Fail(const char* call, srl_status status) const {
    throw Error(Describe() + " " + call + "() failed (status " + std::to_string(status) + "): " + message_);
  }
  // Fails unless `status` is SRL_OK.
  void Check(const char* call, srl_status status) const {
    if (status != SRL_OK) Fail(call, status);
  }
  // Runs `invoke` (the plugin's entry point `call`) marked as that call on this thread,
  // so that a crash in it is reported by name; returns its status.
  template <typename Fn>
  srl_status Invoke(const char* call, Fn&& invoke) const {
    const ScopedPluginCall scope(Site(call));
    return invoke();
  }
  // Invoke, then Check.
  template <typename Fn>
  void Call(const char* call, Fn&& invoke) const {
    Check(call, Invoke(call, std::forward<Fn>(invoke)));
  }

 private:
  PluginCall Site(const char* call) const { return PluginCall{kind_, name_.c_str(), call}; }

  const Api* api_;
  const char* kind_;
  std::string name_;
  Handle* handle_ = nullptr;
  mutable char message_[1024] = {0};
  mutable srl_error err_{message_, sizeof(message_)};
};

}  // namespace srl::host

#endif  // SRL_HOST_PLUGIN_OBJECT_H_
