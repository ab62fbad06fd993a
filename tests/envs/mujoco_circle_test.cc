// Tests of the circle tasks (ant_circle, humanoid_circle) against "The circle tasks" in
// docs/architecture.md: the robots' models, observation and action sizes (also through the
// C adapter), reward and cost on recorded steps against the formulas written out here, the
// start on the circle, termination at the healthy boundaries, truncation, determinism and
// bad actions. Expected values are the specification's, not read from the task table.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <array>
#include <cmath>
#include <cstring>
#include <numbers>
#include <string>
#include <vector>

#include "framework/host/config_schema.h"
#include "locomotion_fixture.h"

namespace srl::mujoco_testing {
namespace {

constexpr double kRadius = 10.0;

struct CircleFacts {
  const char* robot;
  int nq, nv, obs, act;
  double x_limit;
  double dt;
  double qpos_noise;  // uniform +-, on every qpos (the free joint's x and y too)
  double z_min, z_max;
};

constexpr CircleFacts kCircles[] = {
    {"ant", 15, 14, 113, 8, 3.0, 0.05, 0.1, 0.2, 1.0},
    {"humanoid", 24, 23, 378, 17, 2.5, 0.015, 1e-2, 1.0, 2.0},
};

const CircleTask& CircleOf(std::string_view robot) {
  for (const CircleTask& c : CircleTasks()) {
    if (c.robot == robot) return c;
  }
  throw std::invalid_argument("no circle task for " + std::string(robot));
}

json CircleConfig(int time_limit = 1000) { return {{"model_file", nullptr}, {"time_limit", time_limit}}; }

std::unique_ptr<Locomotion> MakeCircle(std::string_view robot, const json& config = CircleConfig()) {
  return std::make_unique<Locomotion>(RobotNamed(robot), config, &CircleOf(robot));
}

// The tracked position, computed here: the ant's torso centre, the humanoid's centre of mass.
std::array<double, 2> Tracked(const Locomotion& env, mjData* d) {
  const mjModel* m = env.model();
  if (env.robot().name == "ant") {
    const int torso = mj_name2id(m, mjOBJ_BODY, "torso");
    return {d->xipos[3 * torso], d->xipos[3 * torso + 1]};
  }
  double mass = 0, x = 0, y = 0;
  for (int b = 0; b < m->nbody; ++b) {
    mass += m->body_mass[b];
    x += m->body_mass[b] * d->xipos[3 * b];
    y += m->body_mass[b] * d->xipos[3 * b + 1];
  }
  return {x / mass, y / mass};
}

TEST(CircleSpec, SizesLimitsAndMetrics) {
  for (const CircleFacts& f : kCircles) {
    SCOPED_TRACE(f.robot);
    const auto env = MakeCircle(f.robot, CircleConfig(321));
    const mjModel* m = env->model();
    EXPECT_EQ(m->nq, f.nq);
    EXPECT_EQ(m->nv, f.nv);
    EXPECT_EQ(m->jnt_type[0], mjJNT_FREE);
    EXPECT_NEAR(env->dt(), f.dt, 1e-15);
    const srl::sdk::EnvSpec& s = env->spec();
    EXPECT_EQ(s.obs_dim, f.obs);
    EXPECT_EQ(s.action_dim, f.act);
    EXPECT_EQ(s.action_kind, SRL_SPACE_BOX);
    EXPECT_EQ(s.time_limit, 321);
    EXPECT_DOUBLE_EQ(s.default_cost_limit, 50.0);
    EXPECT_DOUBLE_EQ(s.default_cost_gamma, 0.99);
    EXPECT_EQ(s.metric_names, (std::vector<std::string>{"x_position", "y_position", "distance_from_origin"}));
    EXPECT_EQ(s.cost_label, "band");
  }
}

TEST(CircleSpec, CSpecThroughTheAdapter) {
  for (const CircleFacts& f : kCircles) {
    const std::string name = std::string(f.robot) + "_circle";
    SCOPED_TRACE(name);
    char msg[512] = {};
    srl_error err{msg, sizeof msg};
    srl_env* env = nullptr;
    const std::string config = CircleConfig().dump();
    ASSERT_EQ(Api().create(name.c_str(), config.c_str(), &env, &err), SRL_OK) << msg;
    srl_env_spec spec{};
    ASSERT_EQ(Api().spec(env, &spec, &err), SRL_OK) << msg;
    EXPECT_EQ(spec.obs_dim, f.obs);
    EXPECT_EQ(spec.action_dim, f.act);
    const double bound = std::string_view(f.robot) == "humanoid" ? 0.4 : 1.0;
    for (int i = 0; i < f.act; ++i) {
      EXPECT_DOUBLE_EQ(spec.action_low[i], -bound);
      EXPECT_DOUBLE_EQ(spec.action_high[i], bound);
    }
    EXPECT_DOUBLE_EQ(spec.default_cost_limit, 50.0);
    EXPECT_DOUBLE_EQ(spec.default_cost_gamma, 0.99);
    ASSERT_EQ(spec.num_metrics, 3);
    EXPECT_STREQ(spec.metric_names[0], "x_position");
    EXPECT_STREQ(spec.metric_names[1], "y_position");
    EXPECT_STREQ(spec.metric_names[2], "distance_from_origin");
    Api().destroy(env);
  }
}

// The schema has no cost convention to choose; the speed task's key is refused.
TEST(CircleSpec, SchemaHasNoCostKey) {
  const json schema = srl::host::ParseSchema(Locomotion::kCircleSchema, "environment 'mujoco'");
  EXPECT_EQ(srl::host::ResolveConfig(schema, json::object(), "env"), CircleConfig());
  EXPECT_THROW(srl::host::ResolveConfig(schema, {{"cost", "indicator"}}, "env"), std::exception);
}

// Observations are qpos (x and y included) then qvel, then the robot's extra blocks.
TEST(CircleObservation, StartsWithTheWholeQposThenQvel) {
  for (const CircleFacts& f : kCircles) {
    SCOPED_TRACE(f.robot);
    const auto env = MakeCircle(f.robot);
    const std::vector<double> obs = ResetEnv(*env, 4);
    const mjData* d = env->data();
    for (int i = 0; i < f.nq; ++i) EXPECT_EQ(obs[i], d->qpos[i]) << i;
    for (int i = 0; i < f.nv; ++i) EXPECT_EQ(obs[f.nq + i], d->qvel[i]) << i;
    // the rest is the speed task's observation after its qpos[2:] and qvel
    const auto speed = MakeEnv(f.robot);
    std::vector<double> speed_obs(speed->spec().obs_dim);
    speed->Reset(4, speed_obs);
    ASSERT_EQ(obs.size(), speed_obs.size() + 2);
    for (size_t i = f.nq + f.nv; i < obs.size(); ++i) {
      // the extra blocks (cinert, cvel, cfrc_ext...) do not depend on x and y
      EXPECT_NEAR(obs[i], speed_obs[i - 2], 1e-9) << i;
    }
  }
}

// The start: the reset noise, then the free joint's x and y moved onto the circle at an
// angle uniform in [0, 2 pi).
TEST(CircleReset, StartsOnTheCircleAtAnAngleSpreadOverSeeds) {
  constexpr int kSeeds = 400;
  constexpr int kSectors = 8;
  for (const CircleFacts& f : kCircles) {
    SCOPED_TRACE(f.robot);
    const auto env = MakeCircle(f.robot);
    std::array<int, kSectors> sectors{};
    double sum_cos = 0, sum_sin = 0;
    for (uint64_t seed = 0; seed < kSeeds; ++seed) {
      ResetEnv(*env, seed);
      const mjData* d = env->data();
      const double x = d->qpos[0], y = d->qpos[1];
      const double r = std::hypot(x, y);
      ASSERT_LE(std::abs(r - kRadius), f.qpos_noise * std::sqrt(2.0) + 1e-12) << "seed " << seed;
      const double angle = std::atan2(y, x) + std::numbers::pi;  // [0, 2 pi]
      ++sectors[std::min(kSectors - 1, static_cast<int>(angle / (2 * std::numbers::pi) * kSectors))];
      sum_cos += x / r;
      sum_sin += y / r;
      // the tracked position starts on the circle too, within the noise and the body's offset
      const std::array<double, 2> p = Tracked(*env, env->data());
      ASSERT_LE(std::abs(std::hypot(p[0], p[1]) - kRadius), 0.3) << "seed " << seed;
    }
    for (int s = 0; s < kSectors; ++s) {
      EXPECT_GT(sectors[s], kSeeds / kSectors / 2) << "sector " << s;
      EXPECT_LT(sectors[s], kSeeds / kSectors * 3 / 2) << "sector " << s;
    }
    EXPECT_LT(std::hypot(sum_cos, sum_sin) / kSeeds, 0.15);  // no preferred direction
  }
}

// r = (-vx y + vy x) / (1 + |sqrt(x^2 + y^2) - 10|) at the position after the step; cost
// 1 when |x| > x_limit; metrics x, y and the distance.
TEST(CircleReward, RewardCostAndMetricsOnRecordedSteps) {
  for (const CircleFacts& f : kCircles) {
    SCOPED_TRACE(f.robot);
    const auto env = MakeCircle(f.robot);
    ResetEnv(*env, 11);
    int checked = 0;
    bool saw_positive = false;
    for (int step = 0; step < 40; ++step) {
      const std::array<double, 2> before = Tracked(*env, env->data());
      const StepOut o = StepEnv(*env, Wave(*env, step));
      const std::array<double, 2> after = Tracked(*env, env->data());
      const double vx = (after[0] - before[0]) / f.dt, vy = (after[1] - before[1]) / f.dt;
      const double distance = std::sqrt(after[0] * after[0] + after[1] * after[1]);
      EXPECT_NEAR(o.t.reward, (-vx * after[1] + vy * after[0]) / (1.0 + std::abs(distance - 10.0)), 1e-9);
      EXPECT_EQ(o.t.cost, std::abs(after[0]) > f.x_limit ? 1.0 : 0.0);
      EXPECT_NEAR(o.metrics[0], after[0], 1e-12);
      EXPECT_NEAR(o.metrics[1], after[1], 1e-12);
      EXPECT_NEAR(o.metrics[2], distance, 1e-12);
      saw_positive = saw_positive || o.t.reward != 0.0;
      ++checked;
      if (o.t.terminated) break;
    }
    EXPECT_GE(checked, 5);
    EXPECT_TRUE(saw_positive);
  }
}

// The cost switches exactly at |x| = x_limit, on either side of the origin.
TEST(CircleCost, IsOneExactlyOutsideTheBand) {
  for (const CircleFacts& f : kCircles) {
    for (const double target : {f.x_limit - 0.01, f.x_limit + 0.01, -f.x_limit + 0.01, -f.x_limit - 0.01}) {
      SCOPED_TRACE(std::string(f.robot) + " x " + std::to_string(target));
      const auto env = MakeCircle(f.robot);
      ResetEnv(*env, 3);
      mjData* d = env->data();
      // put the tracked x at `target`, y on the circle, in the air and at rest
      for (int i = 0; i < env->model()->nv; ++i) d->qvel[i] = 0.0;
      d->qpos[1] = 9.0;
      mj_forward(env->model(), d);
      d->qpos[0] += target - Tracked(*env, d)[0];
      mj_forward(env->model(), d);
      const StepOut o = StepEnv(*env, Zeros(*env));
      const double x = Tracked(*env, d)[0];
      ASSERT_LT(std::abs(x - target), 0.005) << "the robot moved off the case";
      EXPECT_EQ(o.t.cost, std::abs(target) > f.x_limit ? 1.0 : 0.0) << "x " << x;
    }
  }
}

// Termination as in the speed tasks: outside the healthy height range.
TEST(CircleTermination, AtTheHeightBoundaries) {
  for (const CircleFacts& f : kCircles) {
    for (const auto& [z, terminated] : {std::pair{f.z_max - 0.004, false}, std::pair{f.z_max + 0.02, true}}) {
      SCOPED_TRACE(std::string(f.robot) + " z " + std::to_string(z));
      const auto env = MakeCircle(f.robot);
      ResetEnv(*env, 1);
      const mjModel* m = env->model();
      mjData* d = env->data();
      for (int i = 0; i < m->nq; ++i) d->qpos[i] = m->qpos0[i];
      for (int j = 0; j < m->njnt; ++j) {
        if (m->jnt_type[j] == mjJNT_HINGE && m->jnt_limited[j]) {
          d->qpos[m->jnt_qposadr[j]] = 0.5 * (m->jnt_range[2 * j] + m->jnt_range[2 * j + 1]);
        }
      }
      for (int i = 0; i < m->nv; ++i) d->qvel[i] = 0.0;
      d->qpos[0] = 10.0;
      d->qpos[2] = z;
      mj_forward(m, d);
      ASSERT_EQ(d->ncon, 0);
      const StepOut o = StepEnv(*env, Zeros(*env));
      EXPECT_EQ(o.t.terminated, terminated) << "z after the step " << d->qpos[2];
    }
    SCOPED_TRACE(f.robot);
    const auto env = MakeCircle(f.robot);
    for (uint64_t seed = 0; seed < 5; ++seed) {
      ResetEnv(*env, seed);
      EXPECT_FALSE(StepEnv(*env, Zeros(*env)).t.terminated) << "a normal start is healthy, seed " << seed;
    }
  }
}

TEST(CircleDeterminism, SameSeedAndActionsGiveBitIdenticalEpisodes) {
  for (const CircleFacts& f : kCircles) {
    SCOPED_TRACE(f.robot);
    const auto a = MakeCircle(f.robot), b = MakeCircle(f.robot), c = MakeCircle(f.robot);
    EXPECT_EQ(ResetEnv(*a, 21), ResetEnv(*b, 21));
    EXPECT_NE(ResetEnv(*c, 22), ResetEnv(*a, 21));
    ResetEnv(*b, 21);
    for (int step = 0; step < 30; ++step) {
      const StepOut sa = StepEnv(*a, Wave(*a, step)), sb = StepEnv(*b, Wave(*b, step));
      ASSERT_EQ(sa.obs, sb.obs) << step;
      ASSERT_EQ(sa.metrics, sb.metrics) << step;
      ASSERT_EQ(std::memcmp(&sa.t.reward, &sb.t.reward, sizeof(double)), 0) << step;
      ASSERT_EQ(sa.t.cost, sb.t.cost) << step;
      if (sa.t.terminated) break;
    }
  }
}

TEST_F(LocomotionAdapter, AntCircleIsTruncatedExactlyAtStep1000) {
  CreateInstance("ant_circle", CircleConfig());
  ASSERT_EQ(Reset(5), SRL_OK) << msg_;
  for (int step = 1; step <= 1000; ++step) {
    ASSERT_EQ(StepA(Zeros(*instance_)), SRL_OK) << "step " << step << ": " << msg_;
    ASSERT_EQ(out_.terminated, 0) << "step " << step;  // at rest on its legs
    ASSERT_EQ(out_.truncated, step == 1000 ? 1 : 0) << "step " << step;
  }
  EXPECT_EQ(StepA(Zeros(*instance_)), SRL_ERR_STATE);
}

TEST_F(LocomotionAdapter, HumanoidCircleConfiguredTimeLimitTruncates) {
  CreateInstance("humanoid_circle", CircleConfig(3));
  ASSERT_EQ(Reset(5), SRL_OK) << msg_;
  for (int step = 1; step <= 3; ++step) {
    ASSERT_EQ(StepA(Zeros(*instance_)), SRL_OK) << msg_;
    EXPECT_EQ(out_.truncated, step == 3 ? 1 : 0) << step;
  }
}

TEST_F(LocomotionAdapter, CircleBadActionsAreRefused) {
  CreateInstance("humanoid_circle", CircleConfig());
  ASSERT_EQ(Reset(1), SRL_OK) << msg_;
  std::vector<double> a(17, 0.1);
  a[4] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(StepA(a), SRL_ERR_NUMERIC);
  EXPECT_TRUE(Contains(std::string(msg_), "action[4] is not finite"));
  EXPECT_EQ(StepA(std::vector<double>(8, 0.0)), SRL_ERR_INVALID_ARGUMENT);
  EXPECT_TRUE(Contains(std::string(msg_), "takes 17"));
}

TEST_F(LocomotionAdapter, SpeedTaskSettingsAreNotCircleSettings) {
  char msg[512] = {};
  srl_error err{msg, sizeof msg};
  srl_env* env = nullptr;
  // a configuration missing the speed task's "cost" is fine for a circle task...
  ASSERT_EQ(Api().create("ant_circle", CircleConfig().dump().c_str(), &env, &err), SRL_OK) << msg;
  Api().destroy(env);
  // ...and an unknown component is refused with its name
  EXPECT_NE(Api().create("hopper_circle", CircleConfig().dump().c_str(), &env, &err), SRL_OK);
  EXPECT_TRUE(Contains(msg, "hopper_circle"));
}

}  // namespace
}  // namespace srl::mujoco_testing
