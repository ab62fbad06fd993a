// A MuJoCo locomotion robot with a speed cost, or on the circle task: one environment class
// for all six robots and both tasks, parameterized by a Robot (and a CircleTask). Each instance owns its mjData;
// instances of one model share the read-only mjModel. A simulation that MuJoCo finds diverged is reported as an error
// (the state is never silently reset), and the instance must be reset before stepping again.
#ifndef SRL_ENVS_MUJOCO_LOCOMOTION_H_
#define SRL_ENVS_MUJOCO_LOCOMOTION_H_

#include <mujoco/mujoco.h>

#include <array>
#include <memory>
#include <nlohmann/json.hpp>

#include "circle_task.h"
#include "offscreen_renderer.h"
#include "robot.h"
#include "srl/sdk/environment.h"

namespace srl::mujoco {

// The per-step cost convention of the speed tasks (docs/architecture.md).
enum class CostConvention { kFocops, kIndicator };

class Locomotion : public sdk::Environment {
 public:
  static constexpr const char* kSchema = R"json({
    "cost": {"type": "string", "default": "focops", "choices": ["focops", "indicator"],
             "doc": "focops: |vx| (planar speed) per step, the paper's limit, gamma_c 0.99; indicator: 1 while the speed exceeds Safety-Gymnasium's threshold, undiscounted, limit 25"},
    "model_file": {"type": "string", "default": null, "nullable": true,
                   "doc": "MJCF file to use instead of the built-in model; it must have the built-in model's joints and actuators"},
    "time_limit": {"type": "integer", "default": 1000, "min": 1, "max": 1000000,
                   "doc": "steps after which an episode is truncated"}
  })json";
  // The circle tasks have one cost; the rest is kSchema's.
  static constexpr const char* kCircleSchema = R"json({
    "model_file": {"type": "string", "default": null, "nullable": true,
                   "doc": "MJCF file to use instead of the built-in model; it must have the built-in model's joints and actuators"},
    "time_limit": {"type": "integer", "default": 1000, "min": 1, "max": 1000000,
                   "doc": "steps after which an episode is truncated"}
  })json";

  // The robot's speed task (config as kSchema), or its circle task when `circle` is given
  // (config as kCircleSchema).
  Locomotion(const Robot& robot, const nlohmann::json& config, const CircleTask* circle = nullptr);
  ~Locomotion() override;

  void Reset(uint64_t seed, std::span<double> obs) override;
  sdk::Transition Step(std::span<const double> action, std::span<double> obs, std::span<double> metrics) override;
  // MuJoCo's renderer, offscreen; "" is a camera tracking the torso from the side.
  void Render(int width, int height, const std::string& camera, std::span<uint8_t> rgb) override;

  const Robot& robot() const { return robot_; }
  // The speed task's cost convention (kFocops for a circle task, which has its own cost).
  CostConvention cost_convention() const { return convention_; }
  const CircleTask* circle() const { return circle_; }
  // The simulation, for tests that inspect or set the state.
  const mjModel* model() const { return model_.get(); }
  mjData* data() { return data_; }
  double dt() const { return dt_; }

 private:
  Locomotion(const Robot& robot, const nlohmann::json& config, const CircleTask* circle,
             std::shared_ptr<const mjModel> model);
  static sdk::EnvSpec MakeSpec(const Robot& robot, const CircleTask* circle, const mjModel& model,
                               const nlohmann::json& config);
  // Planar position as PositionSource says; valid after mj_forward or mj_step.
  std::array<double, 2> Position() const;
  bool Healthy() const;
  void Observe(std::span<double> obs) const;
  // Throws if MuJoCo raised a bad-state warning during the last mj_step.
  void CheckDiverged(int episode_step) const;
  // Brings derived quantities (xipos, cfrc_ext, ...) up to date with qpos and qvel.
  void UpdateDerived();

  const Robot& robot_;
  const CircleTask* circle_;  // null: the speed task
  CostConvention convention_;
  int qpos_skip_;  // leading qpos entries left out of the observation
  std::shared_ptr<const mjModel> model_;
  mjData* data_ = nullptr;
  double dt_;
  bool needs_derived_;
  std::unique_ptr<OffscreenRenderer> renderer_;  // made by the first Render, for its frame size
};

}  // namespace srl::mujoco

#endif  // SRL_ENVS_MUJOCO_LOCOMOTION_H_
