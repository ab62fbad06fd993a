// The `mujoco` environment family: the FOCOPS paper's six robots with a speed cost, and its
// two circle tasks.
#include <memory>
#include <string>

#include "locomotion.h"
#include "srl/sdk/plugin.h"

namespace srl::mujoco {
namespace {

std::unique_ptr<sdk::Environment> Make(std::string_view name, const nlohmann::json& config) {
  for (const Robot& robot : Robots()) {
    if (std::string(robot.name) + "_speed" == name) return std::make_unique<Locomotion>(robot, config);
    for (const CircleTask& circle : CircleTasks()) {
      if (circle.robot == robot.name && std::string(robot.name) + "_circle" == name) {
        return std::make_unique<Locomotion>(robot, config, &circle);
      }
    }
  }
  throw sdk::Error(SRL_ERR_INVALID_ARGUMENT, "mujoco has no environment '" + std::string(name) + "'");
}

constexpr const char* kSchema = Locomotion::kSchema;

const srl_component kComponents[] = {
    {"hopper_speed", "Hopper (11 obs, 3 actuators) with a speed cost; Gym v3 dynamics", kSchema},
    {"walker2d_speed", "Walker2d (17 obs, 6 actuators) with a speed cost; Gym v3 dynamics", kSchema},
    {"halfcheetah_speed", "HalfCheetah (17 obs, 6 actuators) with a speed cost; Gym v3 dynamics", kSchema},
    {"swimmer_speed", "Swimmer (8 obs, 2 actuators) with a planar-speed cost; Gym v3 dynamics", kSchema},
    {"ant_speed", "Ant (111 obs, 8 actuators) with a planar-speed cost; Gym v3 dynamics", kSchema},
    {"humanoid_speed", "Humanoid (376 obs, 17 actuators) with a planar-speed cost; Gym v3 dynamics", kSchema},
    {"ant_circle", "Ant (113 obs, 8 actuators) running a circle of radius 10, cost outside |x| <= 3",
     Locomotion::kCircleSchema},
    {"humanoid_circle", "Humanoid (378 obs, 17 actuators) running a circle of radius 10, cost outside |x| <= 2.5",
     Locomotion::kCircleSchema},
};

}  // namespace
}  // namespace srl::mujoco

SRL_PLUGIN(SRL_KIND_ENVIRONMENT, "mujoco", "1.2.0",
           "MuJoCo 2.2 locomotion robots with a speed limit, and the circle tasks (FOCOPS paper)",
           srl::mujoco::kComponents, &srl::sdk::EnvAdapter<&srl::mujoco::Make>::kApi)
