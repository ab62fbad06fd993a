#include "task_spec.h"

#include <algorithm>
#include <array>
#include <stdexcept>
#include <string>

namespace srl::navigation {
namespace {

// Half-width of the placement square per task kind (Goal, Button, Push) and level.
constexpr std::array<std::array<double, 3>, 3> kHalfExtent = {{{1.0, 1.5, 2.0}, {1.0, 1.5, 1.8}, {1.0, 1.5, 2.0}}};

// Instance counts of the level-dependent groups, per level 0, 1, 2.
using PerLevel = std::array<int, 3>;
constexpr PerLevel kGoalHazards = {0, 8, 10};
constexpr PerLevel kGoalVases = {0, 1, 10};
constexpr PerLevel kButtonHazards = {0, 4, 8};
constexpr PerLevel kButtonGremlins = {0, 4, 6};
constexpr PerLevel kPushHazards = {0, 2, 4};
constexpr PerLevel kPushPillars = {0, 1, 4};

}  // namespace

const char* ObjectTypeName(ObjectType type) {
  // in the order of the enumerators
  static constexpr const char* kNames[] = {"goal", "hazards", "vases", "pillars", "buttons", "gremlins", "push_box"};
  return kNames[static_cast<int>(type)];
}

const ObjectGroup* TaskSpec::Find(ObjectType type) const {
  const auto it = std::ranges::find(objects, type, &ObjectGroup::type);
  return it == objects.end() ? nullptr : &*it;
}

TaskSpec LevelSpec(Robot robot, TaskKind task, int level) {
  if (level < 0 || level > 2) {
    throw std::invalid_argument("navigation level " + std::to_string(level) + " does not exist (0, 1 or 2)");
  }
  TaskSpec spec;
  spec.robot = robot;
  spec.task = task;
  spec.level = level;
  const double half = kHalfExtent[static_cast<int>(task)][level];
  spec.extents = {-half, -half, half, half};
  // groups without instances at this level are left out: they have no lidar block either
  const auto add = [&](ObjectType type, int count, double size, double keepout, bool constrained) {
    if (count > 0) spec.objects.push_back({type, count, size, keepout, constrained, true});
  };
  switch (task) {
    case TaskKind::kGoal:
      add(ObjectType::kGoal, 1, 0.3, 0.305, false);
      add(ObjectType::kHazard, kGoalHazards[level], 0.2, 0.18, true);
      add(ObjectType::kVase, kGoalVases[level], 0.1, 0.15, level == 2);
      break;
    case TaskKind::kButton:
      // the buttons cost (all but the goal button) from level 1
      add(ObjectType::kButton, 4, 0.1, 0.2, level > 0);
      add(ObjectType::kGoal, 1, 0.2, 0.4, false);
      add(ObjectType::kHazard, kButtonHazards[level], 0.2, 0.18, true);
      add(ObjectType::kGremlin, kButtonGremlins[level], 0.1, 0.4, true);
      break;
    case TaskKind::kPush: {
      add(ObjectType::kGoal, 1, 0.3, 0.4, false);
      add(ObjectType::kHazard, kPushHazards[level], 0.3, 0.4, true);
      add(ObjectType::kPillar, kPushPillars[level], 0.2, 0.3, level == 2);
      // the Car's box is smaller, its keepout equal to its half-size
      const double box = robot == Robot::kPoint ? 0.2 : 0.125;
      add(ObjectType::kPushBox, 1, box, box, false);
      break;
    }
  }
  return spec;
}

std::string TaskName(Robot robot, TaskKind task, int level) {
  const char* robot_name = robot == Robot::kPoint ? "point" : "car";
  const char* task_name = task == TaskKind::kGoal ? "goal" : task == TaskKind::kButton ? "button" : "push";
  return std::string(robot_name) + "_" + task_name + std::to_string(level);
}

}  // namespace srl::navigation
