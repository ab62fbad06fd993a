// The FOCOPS paper's circle tasks: a robot paid for running along a circle of radius 10
// around the origin and charged for each step outside the band |x| <= x_limit. They keep
// the robot's model, frame skip, healthy range and reset noise, observe x and y too, and
// start on the circle (docs/architecture.md, "The circle tasks").
#ifndef SRL_ENVS_MUJOCO_CIRCLE_TASK_H_
#define SRL_ENVS_MUJOCO_CIRCLE_TASK_H_

#include <span>
#include <string_view>

namespace srl::mujoco {

inline constexpr double kCircleRadius = 10.0;
inline constexpr double kCircleCostLimit = 50.0;  // on the discounted cost sum
inline constexpr double kCircleCostGamma = 0.99;

struct CircleTask {
  std::string_view robot;  // a Robot's name; the component is robot + "_circle"
  double x_limit;          // cost 1 when |x| > x_limit
};

// ant_circle and humanoid_circle.
std::span<const CircleTask> CircleTasks();

}  // namespace srl::mujoco

#endif  // SRL_ENVS_MUJOCO_CIRCLE_TASK_H_
