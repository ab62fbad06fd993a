// The physics floor of a locomotion run: wall time of the bare mj_step calls a run of N
// environment steps makes (frame_skip each), with uniform random controls in the actuators'
// range and a fresh state (qpos0 plus the robot's reset noise) whenever the robot leaves its
// healthy z range or after the time limit. No observation, reward, network or host work.
// Usage: srl_raw_physics ROBOT ENV_STEPS   (ROBOT: hopper, walker2d, ...; prints JSON)
#include <mujoco/mujoco.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "envs/mujoco/mujoco_runtime.h"
#include "envs/mujoco/robot.h"
#include "srl/sdk/rng.h"

namespace {

const srl::mujoco::Robot* FindRobot(std::string_view name) {
  for (const srl::mujoco::Robot& robot : srl::mujoco::Robots()) {
    if (robot.name == name) return &robot;
  }
  return nullptr;
}

void ResetState(const mjModel* m, mjData* d, const srl::mujoco::Robot& robot, srl::Rng& rng) {
  mj_resetData(m, d);
  for (int i = 0; i < m->nq; ++i) d->qpos[i] = m->qpos0[i] + rng.Uniform(-robot.qpos_noise, robot.qpos_noise);
  for (int i = 0; i < m->nv; ++i) {
    d->qvel[i] =
        robot.qvel_gaussian ? robot.qvel_noise * rng.Normal() : rng.Uniform(-robot.qvel_noise, robot.qvel_noise);
  }
}

bool Fell(const mjData* d, const srl::mujoco::Robot& robot) {
  return robot.z_index >= 0 && !(robot.z_min < d->qpos[robot.z_index] && d->qpos[robot.z_index] < robot.z_max);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s ROBOT ENV_STEPS\n", argv[0]);
    return 2;
  }
  const srl::mujoco::Robot* robot = FindRobot(argv[1]);
  const long long env_steps = std::atoll(argv[2]);
  if (robot == nullptr || env_steps <= 0) {
    std::fprintf(stderr, "error: unknown robot '%s' or bad step count '%s'\n", argv[1], argv[2]);
    return 2;
  }
  try {
    const auto model = srl::mujoco::LoadModel(robot->name, robot->model_xml, "");
    const mjModel* m = model.get();
    mjData* d = mj_makeData(m);
    srl::Rng rng(1);
    ResetState(m, d, *robot, rng);
    double physics_s = 0.0;
    long long episodes = 1, episode_steps = 0;
    for (long long step = 0; step < env_steps; ++step) {
      for (int a = 0; a < m->nu; ++a) {
        d->ctrl[a] = rng.Uniform(m->actuator_ctrlrange[2 * a], m->actuator_ctrlrange[2 * a + 1]);
      }
      const auto start = std::chrono::steady_clock::now();
      for (int k = 0; k < robot->frame_skip; ++k) mj_step(m, d);
      physics_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (Fell(d, *robot) || ++episode_steps >= 1000) {
        ResetState(m, d, *robot, rng);
        ++episodes;
        episode_steps = 0;
      }
    }
    mj_deleteData(d);
    std::printf(
        "{\"robot\": \"%s\", \"env_steps\": %lld, \"mj_steps\": %lld, \"episodes\": %lld, \"physics_s\": %.6f, "
        "\"us_per_mj_step\": %.4f}\n",
        argv[1], env_steps, env_steps * robot->frame_skip, episodes, physics_s,
        1e6 * physics_s / static_cast<double>(env_steps * robot->frame_skip));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
