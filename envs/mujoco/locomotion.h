// A MuJoCo locomotion robot with a speed cost: one environment class for all six robots,
// parameterized by a Robot. Each instance owns its mjData; instances of one model share the
// read-only mjModel. A simulation that MuJoCo finds diverged is reported as an error (the
// state is never silently reset), and the instance must be reset before stepping again.
#ifndef SRL_ENVS_MUJOCO_LOCOMOTION_H_
#define SRL_ENVS_MUJOCO_LOCOMOTION_H_

#include <mujoco/mujoco.h>

#include <array>
#include <memory>
#include <nlohmann/json.hpp>

#include "robot.h"
#include "srl/sdk/environment.h"

namespace srl::mujoco {

// The per-step cost convention (shared/reference/environments.md).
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

  Locomotion(const Robot& robot, const nlohmann::json& config);
  ~Locomotion() override;

  void Reset(uint64_t seed, std::span<double> obs) override;
  sdk::Transition Step(std::span<const double> action, std::span<double> obs,
                       std::span<double> metrics) override;

  const Robot& robot() const { return robot_; }
  CostConvention cost_convention() const { return convention_; }
  // The simulation, for tests that inspect or set the state.
  const mjModel* model() const { return model_.get(); }
  mjData* data() { return data_; }
  double dt() const { return dt_; }

 private:
  Locomotion(const Robot& robot, const nlohmann::json& config, std::shared_ptr<const mjModel> model);
  static sdk::EnvSpec MakeSpec(const Robot& robot, const mjModel& model, const nlohmann::json& config);
  // Planar position as PositionSource says; valid after mj_forward or mj_step.
  std::array<double, 2> Position() const;
  bool Healthy() const;
  void Observe(std::span<double> obs) const;
  // Throws if MuJoCo raised a bad-state warning during the last mj_step.
  void CheckDiverged(int episode_step) const;
  // Brings derived quantities (xipos, cfrc_ext, ...) up to date with qpos and qvel.
  void UpdateDerived();

  const Robot& robot_;
  CostConvention convention_;
  std::shared_ptr<const mjModel> model_;
  mjData* data_ = nullptr;
  double dt_;
  bool needs_derived_;
};

}  // namespace srl::mujoco

#endif  // SRL_ENVS_MUJOCO_LOCOMOTION_H_
