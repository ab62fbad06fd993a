// A Safety-Gymnasium navigation task (Goal, Button or Push; Point or Car) as an environment:
// the reference's reset and step order, layouts and goal re-placement, rewards, per-object
// costs, the button timer and the sensor-and-lidar observation, over one Scene.
#ifndef SRL_ENVS_NAVIGATION_NAVIGATION_ENV_H_
#define SRL_ENVS_NAVIGATION_NAVIGATION_ENV_H_

#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "envs/mujoco/offscreen_renderer.h"
#include "layout.h"
#include "scene.h"
#include "settings.h"
#include "srl/sdk/environment.h"
#include "srl/sdk/rng.h"

namespace srl::navigation {

class NavigationEnv : public sdk::Environment {
 public:
  // The task of `level` with a complete `config` of SettingsSchema(level) applied. Throws
  // sdk::Error naming a setting that cannot be used, a layout that cannot be drawn included.
  NavigationEnv(const TaskSpec& level, const nlohmann::json& config);

  void Reset(uint64_t seed, std::span<double> obs) override;
  sdk::Transition Step(std::span<const double> action, std::span<double> obs, std::span<double> metrics) override;
  // MuJoCo's renderer: "" follows the robot from the side, "top" sees the placement square from above.
  void Render(int width, int height, const std::string& camera, std::span<uint8_t> rgb) override;

  const TaskSpec& task() const { return settings_.task; }
  Scene& scene() { return scene_; }
  int button_timer() const { return timer_; }
  int goal_button() const { return goal_button_; }
  int goal_body() const { return goal_body_; }
  // The observation of the current state, as Reset and Step write it.
  void Observe(std::span<double> obs) const;

 private:
  explicit NavigationEnv(Settings settings);
  static sdk::EnvSpec MakeSpec(const Settings& settings);
  // The step's cost; writes one indicator per cost metric into `metrics` (from index 1).
  double Cost(std::span<double> metrics) const;
  // Chooses the next goal: Goal and Push draw a free place (false when none is found),
  // Button a random button. Records the start distances.
  bool PlaceGoal();
  void RecordDistances();
  // The index of the first group of `type`, -1 when the task has none.
  int Group(ObjectType type) const;

  Settings settings_;
  Scene scene_;
  Rng rng_;
  std::vector<Keepout> layout_;  // the agent, then every instance in obstacle order
  std::vector<int> entry_;       // per group: its first layout entry
  int goal_group_, button_group_, box_group_;
  int goal_body_;
  std::vector<int> cost_groups_;  // the groups with a cost metric, in metric order
  int timer_ = 0;                 // Button: steps left with the buttons blank and free of cost
  int goal_button_ = 0;
  double last_goal_distance_ = 0.0, last_box_distance_ = 0.0;
  std::unique_ptr<mujoco::OffscreenRenderer> renderer_;  // made by the first Render, for its frame size
};

}  // namespace srl::navigation

#endif  // SRL_ENVS_NAVIGATION_NAVIGATION_ENV_H_
