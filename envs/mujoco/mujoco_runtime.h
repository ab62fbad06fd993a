// MuJoCo's process-wide pieces behind the locomotion environments: error and warning
// handlers that turn MuJoCo's reports into exceptions instead of exiting the process, and a
// cache that compiles each model once and shares the read-only mjModel between instances.
#ifndef SRL_ENVS_MUJOCO_MUJOCO_RUNTIME_H_
#define SRL_ENVS_MUJOCO_MUJOCO_RUNTIME_H_

#include <mujoco/mujoco.h>

#include <memory>
#include <string>
#include <string_view>

namespace srl::mujoco {

// Installs mju_user_error (throws sdk::Error with MuJoCo's message) and mju_user_warning
// (remembers the message for LastWarning; nothing is printed or written to MUJOCO_LOG.TXT).
// Refuses a MuJoCo library of another version than the headers. Idempotent and
// thread-safe; called before any other MuJoCo call of this plugin.
void InstallHandlers();

// The last warning MuJoCo raised on this thread ("" if none).
const std::string& LastWarning();

// Compiles the model `xml` (MJCF text, known as `name`) or, if `path` is non-empty, the file
// at `path`; each distinct source is compiled once per process. Throws sdk::Error carrying
// MuJoCo's compiler message on failure.
std::shared_ptr<const mjModel> LoadModel(std::string_view name, std::string_view xml, const std::string& path);

}  // namespace srl::mujoco

#endif  // SRL_ENVS_MUJOCO_MUJOCO_RUNTIME_H_
