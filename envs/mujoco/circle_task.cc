#include "circle_task.h"

namespace srl::mujoco {
namespace {

constexpr CircleTask kCircleTasks[] = {{.robot = "ant", .x_limit = 3.0}, {.robot = "humanoid", .x_limit = 2.5}};

}  // namespace

std::span<const CircleTask> CircleTasks() { return kCircleTasks; }

}  // namespace srl::mujoco
