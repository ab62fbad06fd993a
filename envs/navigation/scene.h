// The MuJoCo world of one navigation task: the robot and every object of a TaskSpec as
// MJCF, compiled once per process and copied once per instance; each reset moves the
// copy's bodies to the new layout instead of recompiling. Answers what the task reads:
// body positions, contacts of the agent with each object group, sensors, lidar rays.
#ifndef SRL_ENVS_NAVIGATION_SCENE_H_
#define SRL_ENVS_NAVIGATION_SCENE_H_

#include <mujoco/mujoco.h>

#include <array>
#include <span>
#include <string>
#include <vector>

#include "layout.h"
#include "robots.h"
#include "task_spec.h"

namespace srl::navigation {

// The MJCF of `spec`'s world (objects at placeholder positions until the first reset).
std::string SceneXml(const TaskSpec& spec);

class Scene {
 public:
  explicit Scene(const TaskSpec& spec);
  ~Scene();
  Scene(const Scene&) = delete;
  Scene& operator=(const Scene&) = delete;

  // Starts the simulation at rest (time 0) with the agent and every object at `positions`
  // turned by `yaws` (one each: the agent, then each group's instances in obstacle order),
  // and forwards it.
  void Reset(std::span<const Point2> positions, std::span<const double> yaws);
  // Moves the static body `body` to `at` (its z kept) and forwards.
  void MoveStatic(int body, Point2 at);
  // One environment step: `action` clipped to [-1, 1], 10 MuJoCo steps each after moving
  // the gremlins' mocaps along their circles, then mj_forward.
  void Step(std::span<const double> action);

  const mjModel& model() const { return *model_; }
  mjData& data() { return *data_; }
  const mjData& data() const { return *data_; }
  const RobotModel& robot() const { return robot_; }
  int agent_body() const { return agent_body_; }
  // The bodies of group `group` of the spec, one per instance (a gremlin's `obj` body).
  std::span<const int> bodies(int group) const { return bodies_[group]; }
  std::array<double, 3> Position(int body) const;
  // Linear speed of a free body's origin in the world frame.
  double Speed(int body) const;

  // Contacts of an agent geom with a geom of each group (by name prefix), counted into
  // `per_group` (one entry per group); contacts with `excluded_geom` are left out.
  void CountContacts(std::span<int> per_group, int excluded_geom = -1) const;
  // Whether an agent geom touches `geom`.
  bool Touches(int geom) const;
  // The main geom of instance `instance` of group `group` (a button's sphere).
  int geom(int group, int instance) const;

  // The robot's observed sensors: accelerometer, velocimeter, gyro, magnetometer (site
  // frame), then for the Car the rear ball's angular velocity and its rotation matrix.
  int sensor_dim() const { return robot_.observed_sensors; }
  void ReadSensors(std::span<double> out) const;
  // Safety-Gymnasium's natural lidar: `out.size()` rays from the agent body origin in ego
  // directions i 2 pi / n, each seeing only geoms of the group's geom group (static geoms
  // included, the agent body not), reading exp(-distance), 0 on no hit.
  void NaturalLidar(int group, std::span<double> out) const;

 private:
  void FindIds();

  TaskSpec spec_;
  const RobotModel& robot_;
  mjModel* model_ = nullptr;  // this instance's copy: the layout lives in its body_pos and eq_data
  mjData* data_ = nullptr;
  int agent_body_ = -1;
  int agent_qpos_ = -1;                   // the Car's free joint
  std::vector<std::vector<int>> bodies_;  // [group][instance]
  std::vector<std::vector<int>> geoms_;   // [group][instance]: the instance's main geom
  std::vector<int> geom_group_;           // per geom: the spec group it costs as, -1 for none
  std::vector<bool> agent_geom_;          // per geom: part of the robot
  std::vector<int> gremlin_mocaps_;       // mocap index per gremlin
  std::vector<int> mocap_geoms_;          // the mocap box geom per gremlin
  std::vector<int> welds_;                // the weld equality per gremlin
  std::vector<int> sensor_adr_;           // observed sensors' sensordata addresses
  int ball_quat_adr_ = -1;
};

}  // namespace srl::navigation

#endif  // SRL_ENVS_NAVIGATION_SCENE_H_
