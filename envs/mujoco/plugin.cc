// The `mujoco` environment family: the FOCOPS paper's six robots with a speed cost.
#include <memory>
#include <string>

#include "locomotion.h"
#include "srl/sdk/plugin.h"

namespace srl::mujoco {
namespace {

std::unique_ptr<sdk::Environment> Make(std::string_view name, const nlohmann::json& config) {
  for (const Robot& robot : Robots()) {
    if (std::string(robot.name) + "_speed" == name) return std::make_unique<Locomotion>(robot, config);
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
};

}  // namespace
}  // namespace srl::mujoco

SRL_PLUGIN(SRL_KIND_ENVIRONMENT, "mujoco", "1.0.0", "MuJoCo 2.2 locomotion robots with a speed limit (FOCOPS paper)",
           srl::mujoco::kComponents, &srl::sdk::EnvAdapter<&srl::mujoco::Make>::kApi)
