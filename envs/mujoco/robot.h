// What distinguishes one locomotion robot from another: its model, observation layout,
// reward terms, healthy range, reset noise and speed-cost parameters, as plain data read by
// the one Locomotion environment. The values follow Gym 0.17.3's MuJoCo v3 environments and
// Safety-Gymnasium's velocity tasks (docs/architecture.md, "The MuJoCo environments").
#ifndef SRL_ENVS_MUJOCO_ROBOT_H_
#define SRL_ENVS_MUJOCO_ROBOT_H_

#include <limits>
#include <span>
#include <string_view>

namespace srl::mujoco {

// Where the robot's planar position (for x_velocity and y_velocity) is read.
enum class PositionSource {
  kRootSlides,   // qpos[0] (and qpos[1] for a robot with a y slide)
  kTorsoCentre,  // xipos of the body named "torso"
  kMassCentre,   // mass-weighted mean of every body's xipos
};

// Observation blocks after qpos[qpos_skip:] and qvel, in this order when enabled.
struct ObservationExtras {
  bool cinert = false;         // com-based inertia of every body (10 each)
  bool cvel = false;           // com-based velocity of every body (6 each)
  bool qfrc_actuator = false;  // actuator force per dof
  bool cfrc_ext = false;       // external contact force of every body (6 each)
  double cfrc_ext_clip = 0.0;  // clip cfrc_ext to +-this in the observation (0: no clip)
};

struct Robot {
  std::string_view name;       // "hopper"; the component is name + "_speed"
  std::string_view model_xml;  // built-in MJCF
  int frame_skip;
  int obs_dim;       // checked against the compiled model's sizes
  int qpos_skip;     // leading qpos entries left out of the observation
  double qvel_clip;  // clip qvel to +-this in the observation (0: no clip)
  ObservationExtras extras;
  PositionSource position;
  bool has_y_velocity;

  // reward = forward_weight * vx + healthy_reward - ctrl_cost_weight * sum a^2 - contact cost,
  // contact cost = min(contact_cost_weight * sum f^2, contact_cost_max), f = cfrc_ext clipped
  // to +-extras.cfrc_ext_clip when that is set
  double forward_weight;
  double healthy_reward;
  double ctrl_cost_weight;
  double contact_cost_weight;
  double contact_cost_max = std::numeric_limits<double>::infinity();

  // healthy (else terminated): z = qpos[z_index] in (z_min, z_max) ([z_min, z_max] when
  // inclusive), |qpos[angle_index]| < angle_bound, every qpos[2:] and qvel within
  // +-state_bound, and every qpos and qvel finite when require_finite. An index of -1 or a
  // bound of 0 disables that test.
  int z_index;
  double z_min, z_max;
  bool z_inclusive;
  int angle_index;
  double angle_bound;
  double state_bound;
  bool require_finite;

  // reset: qpos = qpos0 + U(+-qpos_noise); qvel = qvel_noise * N(0, 1) when
  // qvel_gaussian, else U(+-qvel_noise)
  double qpos_noise;
  double qvel_noise;
  bool qvel_gaussian;

  // costs: `focops` charges |vx| (planar speed when focops_planar) per step against
  // focops_limit with gamma_c 0.99; `indicator` charges 1 when vx (planar speed when
  // indicator_planar) exceeds indicator_threshold, undiscounted, limit 25
  bool focops_planar;
  double focops_limit;
  bool indicator_planar;
  double indicator_threshold;
};

// The six robots, in the FOCOPS paper's order of discussion.
std::span<const Robot> Robots();

}  // namespace srl::mujoco

#endif  // SRL_ENVS_MUJOCO_ROBOT_H_
