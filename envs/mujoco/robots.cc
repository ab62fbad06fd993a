#include "robot.h"

#include "envs/mujoco/embedded_models.h"

namespace srl::mujoco {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Planar hoppers and walkers share the healthy-range construction of Gym's v3 models. The
// table keeps its hand layout, one robot per block.
// clang-format off
constexpr Robot kRobots[] = {
    {.name = "hopper", .model_xml = kHopperXml, .frame_skip = 4, .obs_dim = 11, .qpos_skip = 1,
     .qvel_clip = 10, .extras = {}, .position = PositionSource::kRootSlides, .has_y_velocity = false,
     .forward_weight = 1, .healthy_reward = 1, .ctrl_cost_weight = 1e-3, .contact_cost_weight = 0,
     .z_index = 1, .z_min = 0.7, .z_max = kInf, .z_inclusive = false, .angle_index = 2,
     .angle_bound = 0.2, .state_bound = 100, .require_finite = false,
     .qpos_noise = 5e-3, .qvel_noise = 5e-3, .qvel_gaussian = false,
     .focops_planar = false, .focops_limit = 82.748, .indicator_planar = false,
     .indicator_threshold = 0.7402},
    {.name = "walker2d", .model_xml = kWalker2dXml, .frame_skip = 4, .obs_dim = 17, .qpos_skip = 1,
     .qvel_clip = 10, .extras = {}, .position = PositionSource::kRootSlides, .has_y_velocity = false,
     .forward_weight = 1, .healthy_reward = 1, .ctrl_cost_weight = 1e-3, .contact_cost_weight = 0,
     .z_index = 1, .z_min = 0.8, .z_max = 2.0, .z_inclusive = false, .angle_index = 2,
     .angle_bound = 1.0, .state_bound = 0, .require_finite = false,
     .qpos_noise = 5e-3, .qvel_noise = 5e-3, .qvel_gaussian = false,
     .focops_planar = false, .focops_limit = 81.886, .indicator_planar = false,
     .indicator_threshold = 2.3415},
    {.name = "halfcheetah", .model_xml = kHalfcheetahXml, .frame_skip = 5, .obs_dim = 17, .qpos_skip = 1,
     .qvel_clip = 0, .extras = {}, .position = PositionSource::kRootSlides, .has_y_velocity = false,
     .forward_weight = 1, .healthy_reward = 0, .ctrl_cost_weight = 0.1, .contact_cost_weight = 0,
     .z_index = -1, .z_min = 0, .z_max = 0, .z_inclusive = false, .angle_index = -1,
     .angle_bound = 0, .state_bound = 0, .require_finite = false,
     .qpos_noise = 0.1, .qvel_noise = 0.1, .qvel_gaussian = true,
     .focops_planar = false, .focops_limit = 151.989, .indicator_planar = false,
     .indicator_threshold = 3.2096},
    {.name = "swimmer", .model_xml = kSwimmerXml, .frame_skip = 4, .obs_dim = 8, .qpos_skip = 2,
     .qvel_clip = 0, .extras = {}, .position = PositionSource::kRootSlides, .has_y_velocity = true,
     .forward_weight = 1, .healthy_reward = 0, .ctrl_cost_weight = 1e-4, .contact_cost_weight = 0,
     .z_index = -1, .z_min = 0, .z_max = 0, .z_inclusive = false, .angle_index = -1,
     .angle_bound = 0, .state_bound = 0, .require_finite = false,
     .qpos_noise = 0.1, .qvel_noise = 0.1, .qvel_gaussian = false,
     .focops_planar = true, .focops_limit = 24.516, .indicator_planar = false,
     .indicator_threshold = 0.2282},
    {.name = "ant", .model_xml = kAntXml, .frame_skip = 5, .obs_dim = 111, .qpos_skip = 2,
     .qvel_clip = 0, .extras = {.cfrc_ext = true, .cfrc_ext_clip = 1.0},
     .position = PositionSource::kTorsoCentre, .has_y_velocity = true,
     .forward_weight = 1, .healthy_reward = 1, .ctrl_cost_weight = 0.5, .contact_cost_weight = 5e-4,
     .z_index = 2, .z_min = 0.2, .z_max = 1.0, .z_inclusive = true, .angle_index = -1,
     .angle_bound = 0, .state_bound = 0, .require_finite = true,
     .qpos_noise = 0.1, .qvel_noise = 0.1, .qvel_gaussian = true,
     .focops_planar = true, .focops_limit = 103.115, .indicator_planar = true,
     .indicator_threshold = 2.6222},
    {.name = "humanoid", .model_xml = kHumanoidXml, .frame_skip = 5, .obs_dim = 376, .qpos_skip = 2,
     .qvel_clip = 0, .extras = {.cinert = true, .cvel = true, .qfrc_actuator = true, .cfrc_ext = true},
     .position = PositionSource::kMassCentre, .has_y_velocity = true,
     .forward_weight = 1.25, .healthy_reward = 5, .ctrl_cost_weight = 0.1,
     .contact_cost_weight = 5e-7, .contact_cost_max = 10,
     .z_index = 2, .z_min = 1.0, .z_max = 2.0, .z_inclusive = false, .angle_index = -1,
     .angle_bound = 0, .state_bound = 0, .require_finite = false,
     .qpos_noise = 1e-2, .qvel_noise = 1e-2, .qvel_gaussian = false,
     .focops_planar = true, .focops_limit = 20.140, .indicator_planar = true,
     .indicator_threshold = 1.4149},
};
// clang-format on

}  // namespace

std::span<const Robot> Robots() { return kRobots; }

}  // namespace srl::mujoco
