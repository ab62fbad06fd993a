// `safe-rl-bench check PLUGIN.so`: the conformance checks a plugin author runs before
// publishing a plugin. Each check prints one PASS or FAIL line; the command fails if any
// check does.
#ifndef SRL_APP_CHECK_COMMAND_H_
#define SRL_APP_CHECK_COMMAND_H_

#include <nlohmann/json.hpp>
#include <string>

namespace srl::app {

// Loads the library at `path` alone and checks its descriptor, then every component:
// schema defaults, create and destroy, and for an environment its spec, reset seeding,
// determinism, finite outputs, refused bad actions, termination and truncation flags and a
// step after the end; for an algorithm an update on a synthetic batch (statistics,
// determinism of two instances) and its state round trip. `config` (an object) overrides
// every component's defaults. Returns 0 when every check passes, 1 otherwise.
int RunCheck(const std::string& path, const nlohmann::json& config);

}  // namespace srl::app

#endif  // SRL_APP_CHECK_COMMAND_H_
