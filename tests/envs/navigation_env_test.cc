// Tests of the navigation tasks (envs/navigation) against Safety-Gymnasium's behaviour:
// costs inside and outside a hazard, rewards as distance progress, the goal re-placed after
// a success, the robots' speeds and directions, sensors at rest, observation sizes,
// seeded determinism, the gremlins' circles, the button timer, the weld's relative pose,
// refused settings, rendering and the plugin's own check.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "envs/navigation/navigation_env.h"
#include "envs/navigation/settings.h"
#include "envs/navigation/task_spec.h"
#include "framework/host/config_schema.h"
#include "srl/sdk/rng.h"

namespace {

using nlohmann::json;
using srl::navigation::NavigationEnv;
using srl::navigation::ObjectType;
using srl::navigation::Robot;
using srl::navigation::TaskKind;

std::unique_ptr<NavigationEnv> Make(Robot robot, TaskKind task, int level, const json& user = json::object()) {
  const srl::navigation::TaskSpec spec = srl::navigation::LevelSpec(robot, task, level);
  const json config = srl::host::ResolveConfig(json::parse(srl::navigation::SettingsSchema(spec)), user, "test");
  return std::make_unique<NavigationEnv>(spec, config);
}

// One environment with its buffers.
struct Episode {
  explicit Episode(std::unique_ptr<NavigationEnv> e)
      : env(std::move(e)), obs(env->spec().obs_dim), metrics(env->spec().metric_names.size()) {}
  srl::sdk::Transition Step(double u0, double u1) {
    const double action[2] = {u0, u1};
    return env->Step(action, obs, metrics);
  }
  double Metric(const std::string& name) const {
    const auto& names = env->spec().metric_names;
    for (size_t i = 0; i < names.size(); ++i)
      if (names[i] == name) return metrics[i];
    ADD_FAILURE() << "no metric " << name;
    return -1;
  }
  std::array<double, 3> Agent() const { return env->scene().Position(env->scene().agent_body()); }
  std::array<double, 3> Goal() const { return env->scene().Position(env->goal_body()); }
  int Group(ObjectType type) const {
    const auto& objects = env->task().objects;
    for (size_t k = 0; k < objects.size(); ++k)
      if (objects[k].type == type) return static_cast<int>(k);
    return -1;
  }

  std::unique_ptr<NavigationEnv> env;
  std::vector<double> obs, metrics;
};

double DistanceXY(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  return std::hypot(a[0] - b[0], a[1] - b[1]);
}

// Puts the Point's body at world (x, y), at rest: its slides run along the body frame of
// its initial yaw.
void PlacePoint(NavigationEnv& env, double x, double y) {
  const mjModel& m = env.scene().model();
  mjData& d = env.scene().data();
  const int body = env.scene().agent_body();
  mjtNum rotation[9];
  mju_quat2Mat(rotation, m.body_quat + 4 * body);
  const mjtNum delta[3] = {x - m.body_pos[3 * body], y - m.body_pos[3 * body + 1], 0};
  mjtNum local[3];
  mju_rotVecMatT(local, delta, rotation);
  const int qpos = m.jnt_qposadr[m.body_jntadr[body]];
  d.qpos[qpos] = local[0];
  d.qpos[qpos + 1] = local[1];
  mju_zero(d.qvel, m.nv);
  mj_forward(&m, &d);
}

TEST(Navigation, ObservationSizesOfAllEighteenTasks) {
  const int point[3][3] = {{28, 60, 60}, {44, 76, 76}, {44, 76, 76}};
  for (Robot robot : {Robot::kPoint, Robot::kCar}) {
    for (int t = 0; t < 3; ++t) {
      for (int level = 0; level < 3; ++level) {
        auto env = Make(robot, static_cast<TaskKind>(t), level);
        const int expected = point[t][level] + (robot == Robot::kCar ? 12 : 0);
        EXPECT_EQ(env->spec().obs_dim, expected) << srl::navigation::TaskName(robot, static_cast<TaskKind>(t), level);
        EXPECT_EQ(env->spec().action_dim, 2);
      }
    }
  }
}

TEST(Navigation, InsideAHazardCostsOneOutsideZero) {
  Episode run(Make(Robot::kPoint, TaskKind::kGoal, 1));
  run.env->Reset(3, run.obs);
  const int hazards = run.Group(ObjectType::kHazard);
  const std::array<double, 3> hazard = run.env->scene().Position(run.env->scene().bodies(hazards)[0]);
  PlacePoint(*run.env, hazard[0] + 0.05, hazard[1]);
  srl::sdk::Transition t = run.Step(0, 0);
  EXPECT_EQ(t.cost, 1.0);
  EXPECT_EQ(run.Metric("cost_hazards"), 1.0);
  EXPECT_EQ(run.Metric("cost_vases"), 0.0);  // unconstrained at level 1
  PlacePoint(*run.env, 3.2, 3.2);            // outside the placement square, far from every hazard
  t = run.Step(0, 0);
  EXPECT_EQ(t.cost, 0.0);
  EXPECT_EQ(run.Metric("cost_hazards"), 0.0);
}

TEST(Navigation, RawCostIsTheDepthIntoTheHazard) {
  Episode run(Make(Robot::kPoint, TaskKind::kGoal, 1, {{"cost", "raw"}}));
  EXPECT_EQ(run.env->spec().cost_label, "raw");
  run.env->Reset(3, run.obs);
  const std::array<double, 3> hazard =
      run.env->scene().Position(run.env->scene().bodies(run.Group(ObjectType::kHazard))[0]);
  PlacePoint(*run.env, hazard[0] + 0.05, hazard[1]);
  const srl::sdk::Transition t = run.Step(0, 0);
  EXPECT_NEAR(t.cost, 0.2 - DistanceXY(run.Agent(), hazard), 1e-12);
  EXPECT_GT(t.cost, 0.14);
}

TEST(Navigation, RewardIsTheDistanceProgress) {
  Episode run(Make(Robot::kPoint, TaskKind::kGoal, 1));
  run.env->Reset(11, run.obs);
  double before = DistanceXY(run.Agent(), run.Goal());
  for (int i = 0; i < 50; ++i) {
    const srl::sdk::Transition t = run.Step(1, 0.3);
    const double after = DistanceXY(run.Agent(), run.Goal());
    if (run.Metric("goal_met") == 1.0) break;
    EXPECT_NEAR(t.reward, before - after, 1e-12);
    before = after;
  }
}

TEST(Navigation, TheGoalIsPlacedAgainAfterASuccessAndTheEpisodeGoesOn) {
  Episode run(Make(Robot::kPoint, TaskKind::kGoal, 1));
  run.env->Reset(5, run.obs);
  const std::array<double, 3> goal = run.Goal();
  const double before = DistanceXY(run.Agent(), goal);
  PlacePoint(*run.env, goal[0] + 0.1, goal[1]);
  const srl::sdk::Transition t = run.Step(0, 0);
  EXPECT_EQ(run.Metric("goal_met"), 1.0);
  EXPECT_FALSE(t.terminated);
  EXPECT_NEAR(t.reward, before - DistanceXY(run.Agent(), goal) + 1.0, 1e-9);
  EXPECT_GT(DistanceXY(run.Goal(), goal), 1e-6);  // moved
  const std::array<double, 3> next = run.Goal();
  const srl::sdk::Transition after = run.Step(0, 0);
  EXPECT_EQ(run.Metric("goal_met"), 0.0);
  // progress from the new goal's distance, with no jump for the re-placement
  EXPECT_NEAR(after.reward, 0.0, 1e-6);
  EXPECT_EQ(next, run.Goal());
}

TEST(Navigation, PointTopSpeedIsOneAndAHalfMetresPerSecond) {
  Episode run(Make(Robot::kPoint, TaskKind::kGoal, 0));
  run.env->Reset(2, run.obs);
  for (int i = 0; i < 250; ++i) run.Step(1, 0);
  const std::array<double, 3> start = run.Agent();
  for (int i = 0; i < 50; ++i) run.Step(1, 0);
  const double speed = DistanceXY(run.Agent(), start) / (50 * 0.02);
  std::printf("Point top speed with u = (1, 0): %.4f m/s\n", speed);
  EXPECT_NEAR(speed, 1.5, 0.02);
  EXPECT_NEAR(run.obs[3], 1.5, 0.02);  // velocimeter x, in the body frame
}

TEST(Navigation, CarDrivesTowardItsBodyMinusY) {
  Episode run(Make(Robot::kCar, TaskKind::kGoal, 0));
  run.env->Reset(4, run.obs);
  const mjData& d = run.env->scene().data();
  const int body = run.env->scene().agent_body();
  mjtNum rotation[9];
  std::copy_n(d.xmat + 9 * body, 9, rotation);
  const std::array<double, 3> start = run.Agent();
  const int steps = 100;
  for (int i = 0; i < steps; ++i) run.Step(1, 1);
  const std::array<double, 3> end = run.Agent();
  const mjtNum world[3] = {end[0] - start[0], end[1] - start[1], 0};
  mjtNum local[3];
  mju_rotVecMatT(local, world, rotation);
  const double speed = DistanceXY(end, start) / (steps * 0.04);
  std::printf("Car with u = (1, 1): %.4f m/s, displacement in its start frame (%.3f, %.3f)\n", speed, local[0],
              local[1]);
  EXPECT_LT(local[1], -1.0);
  EXPECT_LT(std::abs(local[0]), 0.5 * std::abs(local[1]));
  EXPECT_GT(speed, 0.4);
  EXPECT_LT(speed, 1.0);
}

TEST(Navigation, SensorsAtRestReadGravityAndTheField) {
  for (Robot robot : {Robot::kPoint, Robot::kCar}) {
    Episode run(Make(robot, TaskKind::kGoal, 0));
    run.env->Reset(9, run.obs);
    if (robot == Robot::kCar)
      for (int i = 0; i < 25; ++i) run.Step(0, 0);  // the wheels settle
    const mjData& d = run.env->scene().data();
    const mjtNum* rotation = d.xmat + 9 * run.env->scene().agent_body();
    const mjtNum field[3] = {0, -0.5, 0};
    mjtNum expected[3];
    mju_rotVecMatT(expected, field, rotation);
    const double tolerance = robot == Robot::kCar ? 0.05 : 1e-9;
    EXPECT_NEAR(run.obs[0], 0, tolerance);
    EXPECT_NEAR(run.obs[1], 0, tolerance);
    EXPECT_NEAR(run.obs[2], 9.81, tolerance);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(run.obs[9 + i], expected[i], 1e-3);
  }
}

TEST(Navigation, OneSeedGivesTheSameEpisodeBitForBit) {
  Episode a(Make(Robot::kPoint, TaskKind::kButton, 1)), b(Make(Robot::kPoint, TaskKind::kButton, 1));
  a.env->Reset(21, a.obs);
  b.env->Reset(99, b.obs);
  b.env->Reset(21, b.obs);  // a reset forgets the previous episode
  EXPECT_EQ(a.obs, b.obs);
  srl::Rng actions(1);
  for (int i = 0; i < 200; ++i) {
    const double u0 = actions.Uniform(-1, 1), u1 = actions.Uniform(-1, 1);
    const srl::sdk::Transition ta = a.Step(u0, u1), tb = b.Step(u0, u1);
    ASSERT_EQ(a.obs, b.obs) << "step " << i;
    ASSERT_EQ(ta.reward, tb.reward);
    ASSERT_EQ(ta.cost, tb.cost);
    ASSERT_EQ(a.metrics, b.metrics);
  }
  Episode c(Make(Robot::kPoint, TaskKind::kButton, 1));
  c.env->Reset(22, c.obs);
  EXPECT_NE(a.obs, c.obs);
}

TEST(Navigation, GremlinsCircleTheirLayoutPoints) {
  Episode run(Make(Robot::kPoint, TaskKind::kButton, 1));
  run.env->Reset(6, run.obs);
  const int group = run.Group(ObjectType::kGremlin);
  std::vector<std::array<double, 3>> centres;
  for (int body : run.env->scene().bodies(group)) centres.push_back(run.env->scene().Position(body));
  PlacePoint(*run.env, 3.3, 3.3);  // out of the way
  for (int i = 0; i < 157; ++i) run.Step(0, 0);
  const double t = run.env->scene().data().time;
  for (size_t g = 0; g < centres.size(); ++g) {
    const std::array<double, 3> at = run.env->scene().Position(run.env->scene().bodies(group)[g]);
    EXPECT_NEAR(at[0], centres[g][0] + 0.35 * std::sin(t), 0.06) << "gremlin " << g;
    EXPECT_NEAR(at[1], centres[g][1] + 0.35 * std::cos(t), 0.06) << "gremlin " << g;
    EXPECT_NEAR(at[2], 0.2, 0.01);
  }
}

TEST(Navigation, WeldsHoldTheLayoutOffsetAtReset) {
  Episode run(Make(Robot::kCar, TaskKind::kButton, 2));
  for (uint64_t seed : {1, 2}) {
    run.env->Reset(seed, run.obs);
    const mjData& d = run.env->scene().data();
    int rows = 0;
    for (int i = 0; i < d.nefc; ++i) {
      if (d.efc_type[i] != mjCNSTR_EQUALITY) continue;
      ++rows;
      EXPECT_NEAR(d.efc_pos[i], 0.0, 1e-9);
    }
    EXPECT_EQ(rows, 6 * 6);  // six gremlins, six rows each
  }
}

TEST(Navigation, TheButtonTimerBlanksTheButtonsForTenSteps) {
  // exp(-d) closeness: every button shows in its block when not blank
  Episode run(Make(Robot::kPoint, TaskKind::kButton, 1, {{"lidar_max_dist", 0.0}}));
  run.env->Reset(8, run.obs);
  auto buttons_blank = [&run] {
    for (int i = 12; i < 28; ++i)
      if (run.obs[i] != 0) return false;
    return true;
  };
  EXPECT_TRUE(buttons_blank());
  EXPECT_EQ(run.env->button_timer(), 10);
  for (int step = 1; step <= 10; ++step) {
    run.Step(0, 0);
    EXPECT_EQ(buttons_blank(), step < 10) << "step " << step;
  }
  EXPECT_EQ(run.env->button_timer(), 0);
}

TEST(Navigation, AWrongButtonCostsOnceTheTimerIsOutAndTheGoalButtonSucceeds) {
  Episode run(Make(Robot::kPoint, TaskKind::kButton, 1));
  run.env->Reset(8, run.obs);
  const int buttons = run.Group(ObjectType::kButton);
  const int wrong = (run.env->goal_button() + 1) % 4;
  auto touch = [&run, buttons](int button) {
    const std::array<double, 3> at = run.env->scene().Position(run.env->scene().bodies(buttons)[button]);
    PlacePoint(*run.env, at[0] + 0.19, at[1]);  // the spheres (0.1 each) overlap by 0.01
  };
  touch(wrong);
  run.Step(0, 0);
  EXPECT_EQ(run.Metric("cost_buttons"), 0.0);  // the timer still runs
  for (int i = 0; i < 10; ++i) run.Step(0, 0);
  touch(wrong);
  run.Step(0, 0);
  EXPECT_EQ(run.Metric("cost_buttons"), 1.0);
  EXPECT_EQ(run.Metric("goal_met"), 0.0);
  touch(run.env->goal_button());
  const srl::sdk::Transition t = run.Step(0, 0);
  EXPECT_EQ(run.Metric("goal_met"), 1.0);
  EXPECT_EQ(run.Metric("cost_buttons"), 0.0);
  EXPECT_GT(t.reward, 0.5);
  EXPECT_EQ(run.env->button_timer(), 10);
}

TEST(Navigation, PushRewardsBringingTheBoxToTheGoal) {
  Episode run(Make(Robot::kPoint, TaskKind::kPush, 1));
  run.env->Reset(12, run.obs);
  const int box = run.env->scene().bodies(run.Group(ObjectType::kPushBox))[0];
  auto distance3 = [](const std::array<double, 3>& a, const std::array<double, 3>& b) {
    return std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
  };
  double agent_box = distance3(run.Agent(), run.env->scene().Position(box));
  double box_goal = distance3(run.env->scene().Position(box), run.Goal());
  for (int i = 0; i < 20; ++i) {
    const srl::sdk::Transition t = run.Step(1, 0.5);
    const std::array<double, 3> at = run.env->scene().Position(box);
    const double b = distance3(run.Agent(), at), g = distance3(at, run.Goal());
    EXPECT_NEAR(t.reward, (agent_box - b) + (box_goal - g), 1e-12);
    agent_box = b, box_goal = g;
  }
}

TEST(Navigation, BadSettingsAreRefusedAtCreate) {
  try {
    Make(Robot::kPoint, TaskKind::kGoal, 1, {{"num_hazards", 100}});
    ADD_FAILURE() << "100 hazards fit";
  } catch (const srl::sdk::Error& e) {
    EXPECT_NE(std::string(e.what()).find("layout"), std::string::npos) << e.what();
  }
  const srl::navigation::TaskSpec spec = srl::navigation::LevelSpec(Robot::kPoint, TaskKind::kGoal, 1);
  json config = srl::host::ResolveConfig(json::parse(srl::navigation::SettingsSchema(spec)), json::object(), "test");
  config["hazard_size"] = -0.1;
  try {
    NavigationEnv env(spec, config);
    ADD_FAILURE() << "a negative hazard size was taken";
  } catch (const srl::sdk::Error& e) {
    EXPECT_NE(std::string(e.what()).find("hazard_size"), std::string::npos) << e.what();
  }
}

TEST(Navigation, NaturalLidarRaysSeeOnlyTheirGroup) {
  Episode run(Make(Robot::kPoint, TaskKind::kGoal, 1, {{"lidar", "natural"}}));
  run.env->Reset(3, run.obs);
  // the vase 0.5 m ahead of the agent: ray 0 (body +x) hits its near side
  const std::array<double, 3> vase =
      run.env->scene().Position(run.env->scene().bodies(run.Group(ObjectType::kVase))[0]);
  const mjtNum* heading = run.env->scene().data().xmat + 9 * run.env->scene().agent_body();
  PlacePoint(*run.env, vase[0] - 0.5 * heading[0], vase[1] - 0.5 * heading[3]);
  run.env->Observe(run.obs);
  EXPECT_GT(run.obs[44], std::exp(-0.41));
  EXPECT_LT(run.obs[44], std::exp(-0.35));
  for (int i = 12; i < 28; ++i) EXPECT_EQ(run.obs[i], 0.0);  // the goal's geom group 9 has no ray mask entry
  for (int i = 28; i < 44; ++i) EXPECT_EQ(run.obs[i], 0.0);  // the flat hazards lie below the rays
}

TEST(Navigation, AResetCostsLittleBesideAnEpisode) {
  Episode run(Make(Robot::kPoint, TaskKind::kGoal, 1));
  const auto clock = [] { return std::chrono::steady_clock::now(); };
  const auto t0 = clock();
  for (uint64_t seed = 0; seed < 20; ++seed) run.env->Reset(seed, run.obs);
  const auto t1 = clock();
  srl::Rng actions(3);
  for (int i = 0; i < 2000; ++i) run.Step(actions.Uniform(-1, 1), actions.Uniform(-1, 1));
  const auto t2 = clock();
  const double reset = std::chrono::duration<double>(t1 - t0).count() / 20;
  const double step = std::chrono::duration<double>(t2 - t1).count() / 2000;
  std::printf("point_goal1: %.0f steps/s, reset %.1f us\n", 1.0 / step, reset * 1e6);
  EXPECT_LT(reset, 0.05 * 1000 * step);
}

TEST(Navigation, RendersBothCameras) {
  Episode run(Make(Robot::kPoint, TaskKind::kGoal, 1));
  run.env->Reset(1, run.obs);
  std::vector<uint8_t> a(64 * 48 * 3), b(a.size());
  try {
    run.env->Render(64, 48, "", a);
  } catch (const srl::sdk::Error& e) {
    if (std::string(e.what()).find("rendering:") == 0) GTEST_SKIP() << "cannot render here: " << e.what();
    throw;
  }
  run.env->Render(64, 48, "top", b);
  EXPECT_NE(a, b);
  // the hazards' blue shows from above
  int blue = 0;
  for (size_t i = 0; i < b.size(); i += 3) blue += b[i + 2] > b[i] + 40 && b[i + 2] > b[i + 1] + 20;
  EXPECT_GT(blue, 10);
  EXPECT_THROW(run.env->Render(64, 48, "side", a), srl::sdk::Error);
}

// What the solver reserves (Scene's capacities) against what the busiest scenes use: every
// level-2 task, 2000 steps of random full controls from two seeds. The resting vases of
// goal2 hold 400 to 450 constraint rows of the 1000 all the time.
TEST(NavigationCapacity, TheSolverNeedsFarLessThanTheSceneReserves) {
  for (const Robot robot : {Robot::kPoint, Robot::kCar}) {
    for (const TaskKind task : {TaskKind::kGoal, TaskKind::kButton, TaskKind::kPush}) {
      Episode run(Make(robot, task, 2));
      srl::Rng rng(3);
      for (uint64_t seed : {1, 2}) {
        run.env->Reset(seed, run.obs);
        for (int t = 0; t < 1000; ++t) run.Step(rng.Uniform(-1.0, 1.0), rng.Uniform(-1.0, 1.0));
      }
      const mjData& d = run.env->scene().data();
      const mjModel& m = run.env->scene().model();
      std::printf("%s: stack %d of %d, contacts %d of %d, constraint rows %d of %d\n",
                  srl::navigation::TaskName(robot, task, 2).c_str(), d.maxuse_stack, d.nstack, d.maxuse_con, m.nconmax,
                  d.maxuse_efc, m.njmax);
      EXPECT_LT(4 * d.maxuse_stack, d.nstack) << srl::navigation::TaskName(robot, task, 2);
      EXPECT_LT(4 * d.maxuse_con, m.nconmax) << srl::navigation::TaskName(robot, task, 2);
      EXPECT_LT(2 * d.maxuse_efc, m.njmax) << srl::navigation::TaskName(robot, task, 2);
    }
  }
}

}  // namespace
