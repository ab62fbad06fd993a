// The plugin call running on this thread, if any: set around every call the host makes
// into a plugin, so that a fatal signal raised inside one is reported by plugin, call and
// signal (fatal_signal.h). Three pointer stores a call; no allocation.
#ifndef SRL_HOST_PLUGIN_CALL_H_
#define SRL_HOST_PLUGIN_CALL_H_

namespace srl::host {

// What the host called: "environment", "cartsafe", "step". The strings outlive the call.
struct PluginCall {
  const char* kind = nullptr;
  const char* name = nullptr;
  const char* call = nullptr;
};

// This thread's call in progress; kind is nullptr while the host runs its own code.
extern constinit thread_local PluginCall t_current_plugin_call;

// Marks `call` as running on this thread for its lifetime; nests (a plugin calling back
// into the host, which calls another plugin, restores the outer call on return).
class ScopedPluginCall {
 public:
  explicit ScopedPluginCall(PluginCall call) : outer_(t_current_plugin_call) { t_current_plugin_call = call; }
  ~ScopedPluginCall() { t_current_plugin_call = outer_; }
  ScopedPluginCall(const ScopedPluginCall&) = delete;
  ScopedPluginCall& operator=(const ScopedPluginCall&) = delete;

 private:
  PluginCall outer_;
};

}  // namespace srl::host

#endif  // SRL_HOST_PLUGIN_CALL_H_
