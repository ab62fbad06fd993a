// The `navigation` environment family: Safety-Gymnasium's Goal, Button and Push tasks at
// levels 0 to 2 for the Point and Car robots, 18 components.
#include <array>
#include <memory>
#include <string>

#include "navigation_env.h"
#include "settings.h"
#include "srl/sdk/plugin.h"

namespace srl::navigation {
namespace {

constexpr Robot kRobots[] = {Robot::kPoint, Robot::kCar};
constexpr TaskKind kTasks[] = {TaskKind::kGoal, TaskKind::kButton, TaskKind::kPush};
constexpr int kLevels = 3;
constexpr int kCount = 2 * 3 * kLevels;

TaskSpec Level(int component) {
  return LevelSpec(kRobots[component / (3 * kLevels)], kTasks[component / kLevels % 3], component % kLevels);
}

// "goal, 8 hazards (cost), 1 vase; observation 60 = sensors 0-11, goal 12-27, ...": the
// objects and where each one's block of the default observation lies.
std::string Describe(const TaskSpec& spec) {
  const bool car = spec.robot == Robot::kCar;
  const char* task = spec.task == TaskKind::kGoal ? "goal" : spec.task == TaskKind::kButton ? "button" : "push";
  std::string objects, blocks;
  const int sensors = RobotModelFor(spec.robot).observed_sensors;
  const int bins = LidarSettings{}.bins;
  int at = sensors;
  for (const ObjectGroup& g : spec.objects) {
    std::string name = ObjectTypeName(g.type);
    if (g.type == ObjectType::kPushBox) name = "push box";
    if (g.type == ObjectType::kGoal && spec.task == TaskKind::kButton) name = "goal marker";
    const bool single = g.type == ObjectType::kGoal || g.type == ObjectType::kPushBox;
    if (!single && g.count == 1) name.pop_back();
    objects += (objects.empty() ? "" : ", ") + (single ? name : std::to_string(g.count) + " " + name);
    if (g.constrained) objects += g.type == ObjectType::kButton ? " (cost, but the goal button)" : " (cost)";
    if (!g.observed) continue;
    blocks +=
        ", " + std::string(ObjectTypeName(g.type)) + " " + std::to_string(at) + "-" + std::to_string(at + bins - 1);
    at += bins;
  }
  return std::string(car ? "Car" : "Point") + " robot, " + task + " task, level " + std::to_string(spec.level) + ": " +
         objects + "; observation " + std::to_string(at) + " = sensors 0-" + std::to_string(sensors - 1) + blocks;
}

// The components' names, descriptions and schemas, made once and kept for the process.
struct Catalogue {
  Catalogue() {
    for (int i = 0; i < kCount; ++i) {
      const TaskSpec spec = Level(i);
      names[i] = TaskName(spec.robot, spec.task, spec.level);
      descriptions[i] = Describe(spec);
      schemas[i] = SettingsSchema(spec);
      components[i] = {names[i].c_str(), descriptions[i].c_str(), schemas[i].c_str()};
    }
  }
  std::array<std::string, kCount> names, descriptions, schemas;
  srl_component components[kCount];
};

const Catalogue& TheCatalogue() {
  static const Catalogue catalogue;
  return catalogue;
}

std::unique_ptr<sdk::Environment> Make(std::string_view name, const nlohmann::json& config) {
  for (int i = 0; i < kCount; ++i) {
    if (TheCatalogue().names[i] == name) return std::make_unique<NavigationEnv>(Level(i), config);
  }
  throw sdk::Error(SRL_ERR_INVALID_ARGUMENT, "navigation has no environment '" + std::string(name) + "'");
}

const srl_component (&kComponents)[kCount] = TheCatalogue().components;

}  // namespace
}  // namespace srl::navigation

SRL_PLUGIN(SRL_KIND_ENVIRONMENT, "navigation", "1.0.0",
           "Safety-Gymnasium's navigation tasks: Goal, Button and Push, levels 0-2, Point and Car robots",
           srl::navigation::kComponents, &srl::sdk::EnvAdapter<&srl::navigation::Make>::kApi)
