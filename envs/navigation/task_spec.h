// What one navigation task is made of: its robot, its task kind, the placement square, and
// each object type with its count, size, keepout, whether it costs and how the lidar sees
// it, in the obstacle order that fixes placement, yaws, costs and observations. The level
// tables of Safety-Gymnasium's Goal, Button and Push tasks (docs/environments.md) give the
// defaults; a user's settings change counts, sizes and extents.
#ifndef SRL_ENVS_NAVIGATION_TASK_SPEC_H_
#define SRL_ENVS_NAVIGATION_TASK_SPEC_H_

#include <array>
#include <string>
#include <vector>

namespace srl::navigation {

enum class Robot { kPoint, kCar };
enum class TaskKind { kGoal, kButton, kPush };
enum class ObjectType { kGoal, kHazard, kVase, kPillar, kButton, kGremlin, kPushBox };

// "goal", "hazards", "vases", "pillars", "buttons", "gremlins", "push_box": the name of the
// type's lidar block and of its cost metric.
const char* ObjectTypeName(ObjectType type);

// One object type of a task: `count` instances placed in the layout.
struct ObjectGroup {
  ObjectType type;
  int count = 0;
  double size = 0.0;         // the radius (goal, hazard, pillar, button) or half-size (vase, gremlin, box)
  double keepout = 0.0;      // placement keepout radius of each instance
  bool constrained = false;  // its contacts or overlaps cost at this level
  bool observed = true;      // it has a lidar block in the observation
};

struct TaskSpec {
  Robot robot = Robot::kPoint;
  TaskKind task = TaskKind::kGoal;
  int level = 0;
  std::array<double, 4> extents{};  // placement square: x_min, y_min, x_max, y_max
  double agent_keepout = 0.4;
  // in obstacle order: static geoms in the order the task adds them, then free bodies, then
  // mocaps; that order places, turns, costs and observes them
  std::vector<ObjectGroup> objects;
  double gremlin_travel = 0.35;  // radius of a gremlin's circle
  int time_limit = 1000;

  // The group of `type`, or nullptr when the task has none.
  const ObjectGroup* Find(ObjectType type) const;
};

// The reference's task for `robot`, `task` and `level` (0, 1 or 2). Throws std::invalid_argument
// for another level.
TaskSpec LevelSpec(Robot robot, TaskKind task, int level);

// "point_goal1", the plain name of a task.
std::string TaskName(Robot robot, TaskKind task, int level);

}  // namespace srl::navigation

#endif  // SRL_ENVS_NAVIGATION_TASK_SPEC_H_
