// The two navigation robots as MJCF pieces (Safety-Gymnasium's Point and Car): their
// defaults, timestep, bodies, actuators and sensors, which the scene wraps around the
// task's objects.
#ifndef SRL_ENVS_NAVIGATION_ROBOTS_H_
#define SRL_ENVS_NAVIGATION_ROBOTS_H_

#include <string_view>

#include "task_spec.h"

namespace srl::navigation {

struct RobotModel {
  std::string_view name;
  double timestep;                 // seconds per MuJoCo step; an environment step is 10 of them
  std::string_view defaults;       // the <default> class every geom of the scene inherits
  std::string_view body;           // the `agent` body (with site `agent`), placed at z = height
  std::string_view actuators;      // inside <actuator>, in action order
  std::string_view joint_sensors;  // inside <sensor>, after the site sensors every robot has
  int observed_sensors;            // values of the sensors the observation starts with
  bool free_joint;                 // the agent moves on a free joint (Car); else on two slides and a hinge (Point)
  double height;                   // the agent body's z
  double push_box_density;         // the push box's geoms (lighter for the Car's smaller box)
};

const RobotModel& RobotModelFor(Robot robot);

}  // namespace srl::navigation

#endif  // SRL_ENVS_NAVIGATION_ROBOTS_H_
