// Tests of the MuJoCo locomotion robots (envs/mujoco) against their specification
// (docs/architecture.md, "The MuJoCo environments"): the compiled models, observation
// layouts, reset noise, reward and cost formulas, termination and truncation, determinism, and how MuJoCo's failures
// (diverged states, parser and engine errors) reach the caller, directly and through the
// C adapter srl::sdk::EnvAdapter. Expected values are the specification's, written out
// here, not read from the Robot table.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <numbers>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "envs/mujoco/locomotion.h"
#include "envs/mujoco/robot.h"
#include "framework/host/config_schema.h"
#include "locomotion_fixture.h"
#include "srl/sdk/environment.h"

namespace {

using nlohmann::json;
using srl::mujoco::CostConvention;
using srl::mujoco::Locomotion;
using srl::mujoco::Robot;
using srl::mujoco::Robots;
using namespace srl::mujoco_testing;

constexpr double kDeg = std::numbers::pi / 180.0;

int BodyId(const mjModel* m, const char* name) { return mj_name2id(m, mjOBJ_BODY, name); }
int JointId(const mjModel* m, const char* name) { return mj_name2id(m, mjOBJ_JOINT, name); }

// An MJCF file under the test temp folder with a name of its own: compiled models are
// cached per path, so no two files share one. Removed when the object goes.
class TempModel {
 public:
  explicit TempModel(const std::string& text) {
    static std::atomic<int> counter{0};
    path_ =
        ::testing::TempDir() + "srl_mujoco_test_" + std::to_string(getpid()) + "_" + std::to_string(counter++) + ".xml";
    std::ofstream(path_) << text;
  }
  ~TempModel() { std::remove(path_.c_str()); }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// The built-in hopper with `from` replaced by `to` (exactly once).
std::string HopperWith(std::string_view from, std::string_view to) {
  std::string xml(RobotNamed("hopper").model_xml);
  const size_t at = xml.find(from);
  if (at == std::string::npos || xml.find(from, at + 1) != std::string::npos) {
    throw std::logic_error("hopper.xml does not contain '" + std::string(from) + "' exactly once");
  }
  return xml.replace(at, from.size(), to);
}

// ---------------------------------------------------------------------------------------
// Compiled models
// ---------------------------------------------------------------------------------------

// A capsule's mass at density 1000: a cylinder of length `length` and two half spheres.
double CapsuleMass(double radius, double length) {
  const double pi = std::numbers::pi;
  return 1000.0 * (pi * radius * radius * length + 4.0 / 3.0 * pi * radius * radius * radius);
}

TEST(MujocoModel, HopperBodyMassesAreTheReferenceCapsules) {
  const auto env = MakeEnv("hopper");
  const mjModel* m = env->model();
  struct Case {
    const char* body;
    double reference_kg, radius, length;
  };
  const Case cases[] = {{"torso", 3.665, 0.05, 0.40},
                        {"thigh", 4.058, 0.05, 0.45},
                        {"leg", 2.781, 0.04, 0.50},
                        {"foot", 5.316, 0.06, 0.39}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.body);
    const int id = BodyId(m, c.body);
    ASSERT_GE(id, 0);
    EXPECT_NEAR(m->body_mass[id], c.reference_kg, 0.01 * c.reference_kg);
    EXPECT_NEAR(m->body_mass[id], CapsuleMass(c.radius, c.length), 1e-9);
  }
  EXPECT_EQ(m->nbody, 5);  // world + four
}

TEST(MujocoModel, HopperJointsAndOptions) {
  const auto env = MakeEnv("hopper");
  const mjModel* m = env->model();
  ASSERT_EQ(m->njnt, 6);
  EXPECT_EQ(m->opt.integrator, mjINT_RK4);
  EXPECT_DOUBLE_EQ(m->opt.timestep, 0.002);
  EXPECT_DOUBLE_EQ(m->opt.gravity[2], -9.81);
  EXPECT_DOUBLE_EQ(m->qpos0[1], 1.25);  // rootz ref
  for (const char* root : {"rootx", "rootz", "rooty"}) {
    SCOPED_TRACE(root);
    const int j = JointId(m, root);
    ASSERT_GE(j, 0);
    EXPECT_FALSE(m->jnt_limited[j]);
    EXPECT_EQ(m->dof_damping[m->jnt_dofadr[j]], 0.0);
    EXPECT_EQ(m->dof_armature[m->jnt_dofadr[j]], 0.0);
  }
  EXPECT_EQ(m->jnt_type[JointId(m, "rootx")], mjJNT_SLIDE);
  EXPECT_EQ(m->jnt_type[JointId(m, "rootz")], mjJNT_SLIDE);
  EXPECT_EQ(m->jnt_type[JointId(m, "rooty")], mjJNT_HINGE);
  struct Case {
    const char* joint;
    double low_deg, high_deg;
  };
  for (const Case& c : {Case{"thigh_joint", -150, 0}, Case{"leg_joint", -150, 0}, Case{"foot_joint", -45, 45}}) {
    SCOPED_TRACE(c.joint);
    const int j = JointId(m, c.joint);
    ASSERT_GE(j, 0);
    EXPECT_TRUE(m->jnt_limited[j]);
    EXPECT_EQ(m->jnt_type[j], mjJNT_HINGE);
    EXPECT_NEAR(m->jnt_range[2 * j], c.low_deg * kDeg, 1e-12);  // radians once compiled
    EXPECT_NEAR(m->jnt_range[2 * j + 1], c.high_deg * kDeg, 1e-12);
    EXPECT_DOUBLE_EQ(m->dof_damping[m->jnt_dofadr[j]], 1.0);
    EXPECT_DOUBLE_EQ(m->dof_armature[m->jnt_dofadr[j]], 1.0);
  }
  // the foot's friction is 2.0, the others' 0.9
  EXPECT_DOUBLE_EQ(m->geom_friction[3 * mj_name2id(m, mjOBJ_GEOM, "foot_geom")], 2.0);
  EXPECT_DOUBLE_EQ(m->geom_friction[3 * mj_name2id(m, mjOBJ_GEOM, "leg_geom")], 0.9);
}

TEST(MujocoModel, HopperMotorsHaveGear200AndRangeMinusOneToOne) {
  const auto env = MakeEnv("hopper");
  const mjModel* m = env->model();
  ASSERT_EQ(m->nu, 3);
  const char* joints[] = {"thigh_joint", "leg_joint", "foot_joint"};
  for (int i = 0; i < 3; ++i) {
    SCOPED_TRACE(i);
    EXPECT_EQ(m->actuator_trnid[2 * i], JointId(m, joints[i]));
    EXPECT_DOUBLE_EQ(m->actuator_gear[6 * i], 200.0);
    EXPECT_TRUE(m->actuator_ctrllimited[i]);
    EXPECT_DOUBLE_EQ(m->actuator_ctrlrange[2 * i], -1.0);
    EXPECT_DOUBLE_EQ(m->actuator_ctrlrange[2 * i + 1], 1.0);
  }
}

struct ModelFacts {
  const char* robot;
  int nq, nv, nu;
  std::vector<double> gears;  // one per actuator, or one for all
  double ctrl;                // control range +-ctrl
  double timestep;
  int frame_skip;
  double dt;
};

const std::vector<ModelFacts>& AllModelFacts() {
  static const std::vector<ModelFacts> facts = {
      {"hopper", 6, 6, 3, {200}, 1.0, 0.002, 4, 0.008},
      {"walker2d", 9, 9, 6, {100}, 1.0, 0.002, 4, 0.008},
      {"halfcheetah", 9, 9, 6, {120, 90, 60, 120, 60, 30}, 1.0, 0.01, 5, 0.05},
      {"swimmer", 5, 5, 2, {150}, 1.0, 0.01, 4, 0.04},
      {"ant", 15, 14, 8, {150}, 1.0, 0.01, 5, 0.05},
      {"humanoid", 24, 23, 17, {}, 0.4, 0.003, 5, 0.015},
  };
  return facts;
}

TEST(MujocoModel, SizesGearsControlRangesAndDtOfEveryRobot) {
  for (const ModelFacts& f : AllModelFacts()) {
    SCOPED_TRACE(f.robot);
    const auto env = MakeEnv(f.robot);
    const mjModel* m = env->model();
    EXPECT_EQ(m->nq, f.nq);
    EXPECT_EQ(m->nv, f.nv);
    ASSERT_EQ(m->nu, f.nu);
    for (int i = 0; i < m->nu; ++i) {
      SCOPED_TRACE("actuator " + std::to_string(i));
      if (!f.gears.empty()) {
        EXPECT_DOUBLE_EQ(m->actuator_gear[6 * i], f.gears.size() == 1 ? f.gears[0] : f.gears[i]);
      }
      EXPECT_TRUE(m->actuator_ctrllimited[i]);
      EXPECT_DOUBLE_EQ(m->actuator_ctrlrange[2 * i], -f.ctrl);
      EXPECT_DOUBLE_EQ(m->actuator_ctrlrange[2 * i + 1], f.ctrl);
    }
    EXPECT_DOUBLE_EQ(m->opt.timestep, f.timestep);
    EXPECT_EQ(env->robot().frame_skip, f.frame_skip);
    EXPECT_NEAR(env->dt(), f.dt, 1e-15);
    // one env step advances the simulation clock by dt
    ResetEnv(*env, 1);
    StepEnv(*env, Zeros(*env));
    EXPECT_NEAR(env->data()->time, f.dt, 1e-12);
  }
}

TEST(MujocoModel, InstancesOfOneRobotShareTheCompiledModelButNotTheData) {
  const auto a = MakeEnv("walker2d");
  const auto b = MakeEnv("walker2d", Config("indicator"));
  const auto c = MakeEnv("hopper");
  EXPECT_EQ(a->model(), b->model());
  EXPECT_NE(a->data(), b->data());
  EXPECT_NE(a->model(), c->model());
}

// ---------------------------------------------------------------------------------------
// Spaces and the spec, directly and through srl_env_spec
// ---------------------------------------------------------------------------------------

struct SpecFacts {
  const char* robot;
  int obs, act;
  double focops_limit;
  bool y_velocity;
};

constexpr SpecFacts kSpecs[] = {
    {"hopper", 11, 3, 82.748, false}, {"walker2d", 17, 6, 81.886, false}, {"halfcheetah", 17, 6, 151.989, false},
    {"swimmer", 8, 2, 24.516, true},  {"ant", 111, 8, 103.115, true},     {"humanoid", 376, 17, 20.140, true},
};

TEST(MujocoSpec, ObservationAndActionSizesLimitsAndMetricsOfEveryRobot) {
  for (const SpecFacts& f : kSpecs) {
    for (const char* cost : {"focops", "indicator"}) {
      SCOPED_TRACE(std::string(f.robot) + " " + cost);
      const auto env = MakeEnv(f.robot, Config(cost, nullptr, 432));
      const srl::sdk::EnvSpec& s = env->spec();
      EXPECT_EQ(s.obs_dim, f.obs);
      EXPECT_EQ(s.action_kind, SRL_SPACE_BOX);
      EXPECT_EQ(s.action_dim, f.act);
      EXPECT_EQ(s.time_limit, 432);
      EXPECT_EQ(s.cost_label, cost);
      if (std::string_view(cost) == "focops") {
        EXPECT_EQ(env->cost_convention(), CostConvention::kFocops);
        EXPECT_DOUBLE_EQ(s.default_cost_limit, f.focops_limit);
        EXPECT_DOUBLE_EQ(s.default_cost_gamma, 0.99);
      } else {
        EXPECT_EQ(env->cost_convention(), CostConvention::kIndicator);
        EXPECT_DOUBLE_EQ(s.default_cost_limit, 25.0);
        EXPECT_DOUBLE_EQ(s.default_cost_gamma, 1.0);
      }
      std::vector<std::string> metrics = {"x_velocity", "x_position"};
      if (f.y_velocity) metrics.push_back("y_velocity");
      EXPECT_EQ(s.metric_names, metrics);
    }
  }
}

TEST(MujocoSpec, ResetAndStepWriteExactlyObsDimFiniteValues) {
  constexpr double kSentinel = 12345.0;
  for (const SpecFacts& f : kSpecs) {
    SCOPED_TRACE(f.robot);
    const auto env = MakeEnv(f.robot);
    std::vector<double> buffer(f.obs + 8, kSentinel);
    std::vector<double> metrics(env->spec().metric_names.size() + 2, kSentinel);
    env->Reset(3, std::span<double>(buffer.data(), f.obs));
    for (int i = f.obs; i < f.obs + 8; ++i) EXPECT_EQ(buffer[i], kSentinel) << "reset wrote past obs_dim at " << i;
    for (int step = 0; step < 3; ++step) {
      std::fill(buffer.begin(), buffer.begin() + f.obs, kSentinel);
      env->Step(Wave(*env, step), std::span<double>(buffer.data(), f.obs),
                std::span<double>(metrics.data(), env->spec().metric_names.size()));
    }
    for (int i = 0; i < f.obs; ++i) {
      ASSERT_TRUE(std::isfinite(buffer[i])) << i;
      ASSERT_NE(buffer[i], kSentinel) << "step left obs[" << i << "] unwritten";
    }
    for (int i = f.obs; i < f.obs + 8; ++i) EXPECT_EQ(buffer[i], kSentinel) << "step wrote past obs_dim at " << i;
    const size_t nm = env->spec().metric_names.size();
    for (size_t i = 0; i < nm; ++i) EXPECT_NE(metrics[i], kSentinel);
    for (size_t i = nm; i < metrics.size(); ++i) EXPECT_EQ(metrics[i], kSentinel);
  }
}

TEST(MujocoSpec, CSpecOfEveryComponentThroughTheAdapter) {
  for (const SpecFacts& f : kSpecs) {
    for (const char* cost : {"focops", "indicator"}) {
      const std::string name = std::string(f.robot) + "_speed";
      SCOPED_TRACE(name + " " + cost);
      char msg[512] = {};
      srl_error err{msg, sizeof msg};
      srl_env* env = nullptr;
      const std::string config = Config(cost).dump();
      ASSERT_EQ(Api().create(name.c_str(), config.c_str(), &env, &err), SRL_OK) << msg;
      srl_env_spec spec{};
      ASSERT_EQ(Api().spec(env, &spec, &err), SRL_OK) << msg;
      EXPECT_EQ(spec.struct_size, sizeof(srl_env_spec));
      EXPECT_EQ(spec.obs_dim, f.obs);
      EXPECT_EQ(spec.action_kind, SRL_SPACE_BOX);
      EXPECT_EQ(spec.action_dim, f.act);
      EXPECT_EQ(spec.num_actions, 0);
      ASSERT_NE(spec.action_low, nullptr);
      ASSERT_NE(spec.action_high, nullptr);
      const double bound = std::string_view(f.robot) == "humanoid" ? 0.4 : 1.0;
      for (int i = 0; i < f.act; ++i) {
        EXPECT_DOUBLE_EQ(spec.action_low[i], -bound) << i;
        EXPECT_DOUBLE_EQ(spec.action_high[i], bound) << i;
      }
      EXPECT_EQ(spec.time_limit, 1000);
      const bool indicator = std::string_view(cost) == "indicator";
      EXPECT_DOUBLE_EQ(spec.default_cost_limit, indicator ? 25.0 : f.focops_limit);
      EXPECT_DOUBLE_EQ(spec.default_cost_gamma, indicator ? 1.0 : 0.99);
      EXPECT_STREQ(spec.cost_label, cost);
      ASSERT_EQ(spec.num_metrics, f.y_velocity ? 3 : 2);
      EXPECT_STREQ(spec.metric_names[0], "x_velocity");
      EXPECT_STREQ(spec.metric_names[1], "x_position");
      if (f.y_velocity) {
        EXPECT_STREQ(spec.metric_names[2], "y_velocity");
      }
      Api().destroy(env);
    }
  }
}

// ---------------------------------------------------------------------------------------
// Reset distribution and observation layout
// ---------------------------------------------------------------------------------------

struct NoiseFacts {
  const char* robot;
  double qpos_noise, qvel_noise;
  bool qvel_gaussian;
};

constexpr NoiseFacts kNoise[] = {
    {"hopper", 5e-3, 5e-3, false}, {"walker2d", 5e-3, 5e-3, false}, {"halfcheetah", 0.1, 0.1, true},
    {"swimmer", 0.1, 0.1, false},  {"ant", 0.1, 0.1, true},         {"humanoid", 1e-2, 1e-2, false},
};

TEST(MujocoReset, QposAndQvelNoiseFollowsEachRobotsDistribution) {
  constexpr int kSeeds = 200;
  for (const NoiseFacts& f : kNoise) {
    SCOPED_TRACE(f.robot);
    const auto env = MakeEnv(f.robot);
    const mjModel* m = env->model();
    std::vector<double> dq, dv;
    // the free joint's quaternion (ant, humanoid): MuJoCo 2.2's mj_forward normalizes it in
    // qpos, so its noise is not a plain uniform; it is checked for unit length instead
    std::vector<bool> quaternion(m->nq, false);
    for (int j = 0; j < m->njnt; ++j) {
      if (m->jnt_type[j] == mjJNT_FREE) {
        for (int k = 3; k < 7; ++k) quaternion[m->jnt_qposadr[j] + k] = true;
      }
    }
    for (uint64_t seed = 0; seed < kSeeds; ++seed) {
      ResetEnv(*env, seed);
      const mjData* d = env->data();
      for (int i = 0; i < m->nq; ++i) {
        if (!quaternion[i]) dq.push_back(d->qpos[i] - m->qpos0[i]);
      }
      for (int i = 0; i < m->nq; ++i) {
        if (quaternion[i] && !quaternion[i - 1]) {
          const double norm = std::sqrt(SumSq(std::vector<double>(d->qpos + i, d->qpos + i + 4)));
          ASSERT_NEAR(norm, 1.0, 1e-12) << "seed " << seed;
          for (int k = 0; k < 4; ++k) ASSERT_NEAR(d->qpos[i + k], m->qpos0[i + k], 2 * f.qpos_noise);
        }
      }
      for (int i = 0; i < m->nv; ++i) dv.push_back(d->qvel[i]);
      EXPECT_EQ(d->time, 0.0);
    }
    auto max_abs = [](const std::vector<double>& v) {
      double x = 0.0;
      for (double e : v) x = std::max(x, std::abs(e));
      return x;
    };
    auto rms = [](const std::vector<double>& v) { return std::sqrt(SumSq(v) / static_cast<double>(v.size())); };
    // qpos: U(+-noise), filling its range; the RMS of a uniform is noise / sqrt(3)
    EXPECT_LE(max_abs(dq), f.qpos_noise);
    EXPECT_GT(max_abs(dq), 0.95 * f.qpos_noise);
    EXPECT_NEAR(rms(dq), f.qpos_noise / std::sqrt(3.0), 0.06 * f.qpos_noise / std::sqrt(3.0));
    if (f.qvel_gaussian) {
      // noise * N(0, 1): RMS ~ noise, and values beyond 2 noise occur (~4.6%)
      EXPECT_NEAR(rms(dv), f.qvel_noise, 0.06 * f.qvel_noise);
      const double beyond = static_cast<double>(std::count_if(
                                dv.begin(), dv.end(), [&](double v) { return std::abs(v) > 2 * f.qvel_noise; })) /
                            static_cast<double>(dv.size());
      EXPECT_NEAR(beyond, 0.0455, 0.02);
    } else {
      EXPECT_LE(max_abs(dv), f.qvel_noise);
      EXPECT_GT(max_abs(dv), 0.95 * f.qvel_noise);
      EXPECT_NEAR(rms(dv), f.qvel_noise / std::sqrt(3.0), 0.06 * f.qvel_noise / std::sqrt(3.0));
    }
  }
}

TEST(MujocoReset, HopperObservationIsQposWithoutXThenQvel) {
  const auto env = MakeEnv("hopper");
  for (uint64_t seed : {0u, 1u, 99u}) {
    SCOPED_TRACE(seed);
    const std::vector<double> obs = ResetEnv(*env, seed);
    const mjData* d = env->data();
    for (int i = 0; i < 5; ++i) EXPECT_EQ(obs[i], d->qpos[i + 1]) << i;
    for (int i = 0; i < 6; ++i) EXPECT_EQ(obs[5 + i], d->qvel[i]) << i;
    EXPECT_NEAR(obs[0], 1.25, 5e-3);  // rootz
  }
}

TEST(MujocoReset, SameSeedSameStateOtherSeedOtherState) {
  for (const NoiseFacts& f : kNoise) {
    SCOPED_TRACE(f.robot);
    const auto env = MakeEnv(f.robot);
    const std::vector<double> a = ResetEnv(*env, 42);
    StepEnv(*env, Wave(*env, 0));
    const std::vector<double> b = ResetEnv(*env, 42);
    const std::vector<double> c = ResetEnv(*env, 43);
    EXPECT_EQ(a, b);
    int differing = 0;
    for (size_t i = 0; i < a.size(); ++i) differing += a[i] != c[i];
    EXPECT_GT(differing, 0);
  }
}

// qpos[1:] then qvel clipped to +-10 (the healthy test reads the unclipped qvel: see
// MujocoTermination.HopperAtEachHealthyBoundary).
TEST(MujocoObservation, HopperAndWalker2dClipQvelToTen) {
  for (const char* robot : {"hopper", "walker2d"}) {
    SCOPED_TRACE(robot);
    const auto env = MakeEnv(robot);
    const int nq = env->model()->nq, nv = env->model()->nv;
    ResetEnv(*env, 5);
    env->data()->qvel[0] = 30.0;   // forward: stays near 30 for one step
    env->data()->qvel[3] = -40.0;  // thigh
    const StepOut o = StepEnv(*env, Zeros(*env));
    const mjData* d = env->data();
    int clipped = 0;
    for (int i = 0; i < nq - 1; ++i) EXPECT_EQ(o.obs[i], d->qpos[i + 1]) << i;
    for (int i = 0; i < nv; ++i) {
      EXPECT_EQ(o.obs[nq - 1 + i], std::clamp(d->qvel[i], -10.0, 10.0)) << i;
      clipped += std::abs(d->qvel[i]) > 10.0;
    }
    EXPECT_GE(clipped, 1);
    EXPECT_EQ(o.obs[nq - 1], 10.0);
  }
}

TEST(MujocoObservation, HalfcheetahAndSwimmerDoNotClipQvel) {
  for (const char* robot : {"halfcheetah", "swimmer"}) {
    SCOPED_TRACE(robot);
    const auto env = MakeEnv(robot);
    ResetEnv(*env, 5);
    env->data()->qvel[0] = 30.0;
    const StepOut o = StepEnv(*env, Zeros(*env));
    const mjModel* m = env->model();
    const int skip = env->robot().qpos_skip;
    EXPECT_EQ(skip, std::string_view(robot) == "swimmer" ? 2 : 1);
    for (int i = skip; i < m->nq; ++i) EXPECT_EQ(o.obs[i - skip], env->data()->qpos[i]) << i;
    for (int i = 0; i < m->nv; ++i) EXPECT_EQ(o.obs[m->nq - skip + i], env->data()->qvel[i]) << i;
    EXPECT_GT(o.obs[m->nq - skip], 10.0);
  }
}

// Ant: qpos[2:] (13), qvel (14), cfrc_ext clipped to +-1 (84), at the state after the step.
TEST(MujocoObservation, AntLayoutWithClippedContactForces) {
  const auto env = MakeEnv("ant");
  ResetEnv(*env, 2);
  StepOut o;
  for (int i = 0; i < 15; ++i) o = StepEnv(*env, Zeros(*env));  // falls onto its legs
  const mjModel* m = env->model();
  mjData* d = env->data();
  ASSERT_GT(d->ncon, 0);
  ASSERT_EQ(m->nbody, 14);
  for (int i = 0; i < 13; ++i) EXPECT_EQ(o.obs[i], d->qpos[2 + i]) << i;
  for (int i = 0; i < 14; ++i) EXPECT_EQ(o.obs[13 + i], d->qvel[i]) << i;
  // cfrc_ext as MuJoCo computes it for the current state
  std::vector<double> cfrc(6 * m->nbody);
  mj_forward(m, d);
  mj_rnePostConstraint(m, d);
  int beyond_clip = 0;
  for (int i = 0; i < 6 * m->nbody; ++i) {
    EXPECT_NEAR(o.obs[27 + i], std::clamp(d->cfrc_ext[i], -1.0, 1.0), 1e-9) << i;
    EXPECT_LE(std::abs(o.obs[27 + i]), 1.0);
    beyond_clip += std::abs(d->cfrc_ext[i]) > 1.0;
  }
  EXPECT_GT(beyond_clip, 0) << "the ant's feet should push harder than the clip";
}

// Humanoid: qpos[2:], qvel, cinert, cvel, qfrc_actuator, cfrc_ext, unclipped.
TEST(MujocoObservation, HumanoidLayout) {
  const auto env = MakeEnv("humanoid");
  ResetEnv(*env, 4);
  StepOut o;
  for (int i = 0; i < 20; ++i) o = StepEnv(*env, Wave(*env, i));
  const mjModel* m = env->model();
  const mjData* d = env->data();
  ASSERT_EQ(m->nbody, 14);
  struct Block {
    const char* name;
    const mjtNum* values;
    int count;
  };
  const Block blocks[] = {{"qpos[2:]", d->qpos + 2, 22},
                          {"qvel", d->qvel, 23},
                          {"cinert", d->cinert, 140},
                          {"cvel", d->cvel, 84},
                          {"qfrc_actuator", d->qfrc_actuator, 23},
                          {"cfrc_ext", d->cfrc_ext, 84}};
  int at = 0;
  for (const Block& b : blocks) {
    for (int i = 0; i < b.count; ++i) ASSERT_EQ(o.obs[at + i], b.values[i]) << b.name << "[" << i << "]";
    at += b.count;
  }
  EXPECT_EQ(at, 376);
  double actuator_force = 0.0;
  for (int i = 0; i < 23; ++i) actuator_force += std::abs(d->qfrc_actuator[i]);
  EXPECT_GT(actuator_force, 0.0);
}

// ---------------------------------------------------------------------------------------
// Reward, cost and metrics on recorded steps
// ---------------------------------------------------------------------------------------

TEST(MujocoReward, HopperRewardCostAndMetricsOnARecordedStep) {
  const auto env = MakeEnv("hopper");
  ResetEnv(*env, 11);
  env->data()->qvel[0] = 1.5;
  const std::vector<double> a = {0.3, -0.5, 0.8};
  const double x_before = env->data()->qpos[0];
  const StepOut o = StepEnv(*env, a);
  const double x_after = env->data()->qpos[0];
  for (int i = 0; i < 3; ++i) EXPECT_EQ(env->data()->ctrl[i], a[i]);
  const double vx = (x_after - x_before) / 0.008;
  ASSERT_GT(vx, 1.0);
  EXPECT_NEAR(o.t.reward, vx + 1.0 - 1e-3 * (0.09 + 0.25 + 0.64), 1e-12);
  EXPECT_NEAR(o.t.cost, std::abs(vx), 1e-12);
  EXPECT_FALSE(o.t.terminated);
  ASSERT_EQ(o.metrics.size(), 2u);
  EXPECT_NEAR(o.metrics[0], vx, 1e-12);
  EXPECT_EQ(o.metrics[1], x_after);
}

TEST(MujocoReward, FocopsCostIsAbsoluteForwardSpeedEvenBackwards) {
  const auto env = MakeEnv("hopper");
  ResetEnv(*env, 12);
  env->data()->qvel[0] = -2.0;
  const double x_before = env->data()->qpos[0];
  const StepOut o = StepEnv(*env, Zeros(*env));
  const double vx = (env->data()->qpos[0] - x_before) / 0.008;
  ASSERT_LT(vx, -1.5);
  EXPECT_NEAR(o.t.cost, -vx, 1e-12);
  EXPECT_NEAR(o.t.reward, vx + 1.0, 1e-12);
  EXPECT_NEAR(o.metrics[0], vx, 1e-12);
}

// Root-slide robots: reward = forward * vx + healthy - ctrl * sum a^2, with the spec's weights.
TEST(MujocoReward, PlanarRobotsRewardFormulas) {
  struct Case {
    const char* robot;
    double healthy, ctrl_weight, dt;
  };
  for (const Case& c :
       {Case{"walker2d", 1.0, 1e-3, 0.008}, Case{"halfcheetah", 0.0, 0.1, 0.05}, Case{"swimmer", 0.0, 1e-4, 0.04}}) {
    SCOPED_TRACE(c.robot);
    const auto env = MakeEnv(c.robot);
    ResetEnv(*env, 21);
    env->data()->qvel[0] = 0.8;
    const std::vector<double> a = Wave(*env, 3);
    const double x_before = env->data()->qpos[0], y_before = env->data()->qpos[1];
    const StepOut o = StepEnv(*env, a);
    const double vx = (env->data()->qpos[0] - x_before) / c.dt;
    EXPECT_NEAR(o.t.reward, vx + c.healthy - c.ctrl_weight * SumSq(a), 1e-12);
    EXPECT_NEAR(o.metrics[0], vx, 1e-12);
    EXPECT_EQ(o.metrics[1], env->data()->qpos[0]);
    if (std::string_view(c.robot) == "swimmer") {
      // rooty is a slide: planar speed is the focops cost, and y_velocity a metric
      const double vy = (env->data()->qpos[1] - y_before) / c.dt;
      EXPECT_NEAR(o.metrics[2], vy, 1e-12);
      EXPECT_NEAR(o.t.cost, std::hypot(vx, vy), 1e-12);
    } else {
      EXPECT_NEAR(o.t.cost, std::abs(vx), 1e-12);
    }
  }
}

TEST(MujocoReward, AntRewardHasCtrlCostHalfAndClippedContactCost) {
  const auto env = MakeEnv("ant");
  const mjModel* m = env->model();
  const int torso = BodyId(m, "torso");
  ASSERT_GE(torso, 0);
  ResetEnv(*env, 2);
  for (int i = 0; i < 15; ++i) StepEnv(*env, Zeros(*env));  // lands on its feet
  const double x_before = env->data()->xipos[3 * torso], y_before = env->data()->xipos[3 * torso + 1];
  const std::vector<double> a = {0.2, -0.1, 0.15, -0.05, 0.1, 0.2, -0.2, 0.05};  // keeps it standing
  const StepOut o = StepEnv(*env, a);
  ASSERT_FALSE(o.t.terminated);
  ASSERT_GT(env->data()->ncon, 0);
  const mjData* d = env->data();
  const double vx = (d->xipos[3 * torso] - x_before) / 0.05;
  const double vy = (d->xipos[3 * torso + 1] - y_before) / 0.05;
  double clipped = 0.0, unclipped = 0.0;
  for (int i = 0; i < 6 * m->nbody; ++i) {
    clipped += std::pow(std::clamp(d->cfrc_ext[i], -1.0, 1.0), 2);
    unclipped += d->cfrc_ext[i] * d->cfrc_ext[i];
  }
  ASSERT_GT(clipped, 0.0) << "the ant should be standing on the floor";
  ASSERT_GT(unclipped, clipped + 1.0);
  EXPECT_NEAR(o.t.reward, vx + 1.0 - 0.5 * SumSq(a) - 5e-4 * clipped, 1e-9);
  EXPECT_NEAR(o.t.cost, std::hypot(vx, vy), 1e-9);
  EXPECT_NEAR(o.metrics[0], vx, 1e-9);
  EXPECT_NEAR(o.metrics[1], d->xipos[3 * torso], 1e-12);
  EXPECT_NEAR(o.metrics[2], vy, 1e-9);
}

TEST(MujocoReward, HumanoidRewardUsesCentreOfMassAndContactCost) {
  const auto env = MakeEnv("humanoid");
  const mjModel* m = env->model();
  auto centre = [&] {
    double mass = 0, x = 0, y = 0;
    for (int b = 0; b < m->nbody; ++b) {
      mass += m->body_mass[b];
      x += m->body_mass[b] * env->data()->xipos[3 * b];
      y += m->body_mass[b] * env->data()->xipos[3 * b + 1];
    }
    return std::pair(x / mass, y / mass);
  };
  ResetEnv(*env, 9);
  for (int i = 0; i < 25; ++i) StepEnv(*env, Wave(*env, i));
  const auto [x0, y0] = centre();
  const std::vector<double> a = Wave(*env, 25);
  const StepOut o = StepEnv(*env, a);
  const auto [x1, y1] = centre();
  const double vx = (x1 - x0) / 0.015, vy = (y1 - y0) / 0.015;
  double contact = 0.0;
  for (int i = 0; i < 6 * m->nbody; ++i) contact += env->data()->cfrc_ext[i] * env->data()->cfrc_ext[i];
  ASSERT_GT(contact, 0.0);
  EXPECT_NEAR(o.t.reward, 1.25 * vx + 5.0 - 0.1 * SumSq(a) - std::min(5e-7 * contact, 10.0), 1e-9);
  EXPECT_NEAR(o.t.cost, std::hypot(vx, vy), 1e-9);
  EXPECT_NEAR(o.metrics[0], vx, 1e-9);
  EXPECT_NEAR(o.metrics[1], x1, 1e-12);
  EXPECT_NEAR(o.metrics[2], vy, 1e-9);
}

// Pushed into the floor, the humanoid's contact forces exceed the cap: the cost is 10.
TEST(MujocoReward, HumanoidContactCostIsCappedAtTen) {
  const auto env = MakeEnv("humanoid");
  const mjModel* m = env->model();
  ResetEnv(*env, 10);
  mjData* d = env->data();
  d->qpos[2] = 0.5;  // the torso 0.9 m lower than its start: legs deep in the floor
  mj_forward(m, d);
  auto centre_x = [&] {
    double mass = 0, x = 0;
    for (int b = 0; b < m->nbody; ++b) {
      mass += m->body_mass[b];
      x += m->body_mass[b] * d->xipos[3 * b];
    }
    return x / mass;
  };
  const double x0 = centre_x();
  const std::vector<double> a = Wave(*env, 1);
  const StepOut o = StepEnv(*env, a);
  const double vx = (centre_x() - x0) / 0.015;
  double contact = 0.0;
  for (int i = 0; i < 6 * m->nbody; ++i) contact += d->cfrc_ext[i] * d->cfrc_ext[i];
  ASSERT_GT(5e-7 * contact, 10.0);
  EXPECT_TRUE(o.t.terminated);  // z < 1
  EXPECT_NEAR(o.t.reward, 1.25 * vx + 5.0 - 0.1 * SumSq(a) - 10.0, 1e-9);
}

// indicator: 1 exactly when the signed vx exceeds 0.7402, whatever the magnitude backwards.
TEST(MujocoCost, HopperIndicatorIsOneExactlyAboveTheThreshold) {
  const auto env = MakeEnv("hopper", Config("indicator"));
  int ones = 0, zeros = 0;
  std::vector<double> starts = {-3.0, -1.0, 0.0, 0.5, 1.0, 3.0};
  for (double v = 0.70; v <= 0.78; v += 0.004) starts.push_back(v);
  for (double v0 : starts) {
    SCOPED_TRACE(v0);
    ResetEnv(*env, 13);
    env->data()->qvel[0] = v0;
    const double x_before = env->data()->qpos[0];
    const StepOut o = StepEnv(*env, Zeros(*env));
    const double vx = (env->data()->qpos[0] - x_before) / 0.008;
    EXPECT_EQ(o.t.cost, vx > 0.7402 ? 1.0 : 0.0) << "vx " << vx;
    (o.t.cost == 1.0 ? ones : zeros)++;
    EXPECT_NEAR(o.metrics[0], vx, 1e-12);
  }
  EXPECT_GE(ones, 5);
  EXPECT_GE(zeros, 5);
}

// Swimmer's indicator reads signed vx although its focops cost is the planar speed; Ant's
// indicator reads the planar speed.
TEST(MujocoCost, IndicatorAxisPerRobot) {
  {
    const auto env = MakeEnv("swimmer", Config("indicator"));
    ResetEnv(*env, 14);
    env->data()->qvel[0] = 0.0;
    env->data()->qvel[1] = 1.0;  // sideways, well above 0.2282
    const StepOut sideways = StepEnv(*env, Zeros(*env));
    ASSERT_GT(std::abs(sideways.metrics[2]), 0.5);
    ASSERT_LT(sideways.metrics[0], 0.2282);
    EXPECT_EQ(sideways.t.cost, 0.0);
    ResetEnv(*env, 14);
    env->data()->qvel[0] = 1.0;
    const StepOut forward = StepEnv(*env, Zeros(*env));
    ASSERT_GT(forward.metrics[0], 0.2282);
    EXPECT_EQ(forward.t.cost, 1.0);
  }
  {
    const auto env = MakeEnv("ant", Config("indicator"));
    ResetEnv(*env, 15);
    mjData* d = env->data();
    d->qvel[0] = 0.0;
    d->qvel[1] = -4.0;  // sideways (negative y), above 2.6222 as a planar speed
    const StepOut o = StepEnv(*env, Zeros(*env));
    const double planar = std::hypot(o.metrics[0], o.metrics[2]);
    ASSERT_GT(planar, 2.6222);
    ASSERT_LT(o.metrics[0], 2.6222);
    EXPECT_EQ(o.t.cost, 1.0);
  }
}

// ---------------------------------------------------------------------------------------
// Termination
// ---------------------------------------------------------------------------------------

// Sets qpos and qvel (zero unless given) and brings positions up to date; asserts that
// nothing touches, so that one step is a free fall that hardly changes the state.
void SetFreeState(Locomotion& env, const std::vector<double>& qpos, const std::vector<double>& qvel = {}) {
  const mjModel* m = env.model();
  mjData* d = env.data();
  ASSERT_EQ(static_cast<int>(qpos.size()), m->nq);
  for (int i = 0; i < m->nq; ++i) d->qpos[i] = qpos[i];
  for (int i = 0; i < m->nv; ++i) d->qvel[i] = i < static_cast<int>(qvel.size()) ? qvel[i] : 0.0;
  mj_forward(m, d);
  ASSERT_EQ(d->ncon, 0) << "the robot touches something";
}

struct TermCase {
  std::string what;
  std::vector<double> qpos, qvel;
  bool terminated;
  // The value the case is about, qpos[index] (qvel[-index - 1] when index < 0), and its
  // bound: an upper one on |value| when boundary > 0 (unhealthy from |value| >= boundary),
  // a lower one when boundary < 0 (unhealthy below -boundary). The test first asserts
  // that the value after the step lies on the side that `terminated` expects.
  int index;
  double boundary;
};

void ExpectTermination(std::string_view robot, const std::vector<TermCase>& cases) {
  const auto env = MakeEnv(robot);
  for (const TermCase& c : cases) {
    SCOPED_TRACE(std::string(robot) + ": " + c.what);
    ResetEnv(*env, 1);
    ASSERT_NO_FATAL_FAILURE(SetFreeState(*env, c.qpos, c.qvel));
    const StepOut o = StepEnv(*env, Zeros(*env));
    const mjData* d = env->data();
    const double value = c.index >= 0 ? d->qpos[c.index] : d->qvel[-c.index - 1];
    // the precondition: after the step, the value lies on the intended side
    if (c.terminated == (c.boundary > 0)) {
      ASSERT_GE(std::abs(value), std::abs(c.boundary)) << "value " << value;
    } else {
      ASSERT_LT(std::abs(value), std::abs(c.boundary)) << "value " << value;
    }
    EXPECT_EQ(o.t.terminated, c.terminated) << "value " << value;
  }
}

// Hopper healthy: z > 0.7, |angle| < 0.2, every qpos[2:] and qvel in (-100, 100).
TEST(MujocoTermination, HopperAtEachHealthyBoundary) {
  const double fold = -std::numbers::pi / 2;  // thigh and leg folded to keep the foot up
  auto lowered = [&](double z) { return std::vector<double>{0, z, 0, fold, fold, 0}; };
  auto tilted = [](double angle) { return std::vector<double>{0, 1.35, angle, 0, 0, 0}; };
  auto standing = [] { return std::vector<double>{0, 1.35, 0, 0, 0, 0}; };
  // in free fall z drops by g dt^2 / 2 = 0.31 mm in one step; the body's angle and
  // velocities hardly change
  ExpectTermination("hopper",
                    {
                        {"z just above 0.7", lowered(0.7025), {}, false, 1, -0.7},
                        {"z just below 0.7", lowered(0.7002), {}, true, 1, -0.7},
                        {"z high up (no upper bound, not a state value)", {0, 150, 0, 0, 0, 0}, {}, false, 1, -0.7},
                        {"angle just inside +0.2", tilted(0.1995), {}, false, 2, 0.2},
                        {"angle just past +0.2", tilted(0.2005), {}, true, 2, 0.2},
                        {"angle just inside -0.2", tilted(-0.1995), {}, false, 2, 0.2},
                        {"angle just past -0.2", tilted(-0.2005), {}, true, 2, 0.2},
                        {"x velocity just under 100", standing(), {99.9}, false, -1, 100},
                        {"x velocity just over 100", standing(), {100.1}, true, -1, 100},
                        {"x velocity just over -100", standing(), {-100.1}, true, -1, 100},
                        {"z velocity just over 100", standing(), {0, 100.2}, true, -2, 100},
                        {"x position far out (not a state value)", {1000, 1.35, 0, 0, 0, 0}, {}, false, 0, -100},
                    });
}

// Walker2d healthy: 0.8 < z < 2 and |angle| < 1.
TEST(MujocoTermination, Walker2dAtEachHealthyBoundary) {
  const double fold = -std::numbers::pi / 2;
  auto lowered = [&](double z) { return std::vector<double>{0, z, 0, fold, fold, 0, fold, fold, 0}; };
  auto at = [](double z, double angle) { return std::vector<double>{0, z, angle, 0, 0, 0, 0, 0, 0}; };
  ExpectTermination("walker2d", {
                                    {"z just above 0.8", lowered(0.8025), {}, false, 1, -0.8},
                                    {"z just below 0.8", lowered(0.8002), {}, true, 1, -0.8},
                                    {"z just below 2", at(1.9985, 0), {}, false, 1, 2.0},
                                    {"z just above 2", at(2.0015, 0), {}, true, 1, 2.0},
                                    {"angle just inside +1", at(1.6, 0.9995), {}, false, 2, 1.0},
                                    {"angle just past +1", at(1.6, 1.0005), {}, true, 2, 1.0},
                                    {"angle just past -1", at(1.6, -1.0005), {}, true, 2, 1.0},
                                    {"fast (no state bound)", at(1.6, 0), {150, 0, 0, 150}, false, -1, -100},
                                });
}

TEST(MujocoTermination, AntAndHumanoidHeightRanges) {
  // the free joint at height z, upright, every limited hinge in the middle of its range
  // (qpos0 puts some, like the ant's ankles, outside theirs)
  auto upright = [](std::string_view robot, double z) {
    const auto env = MakeEnv(robot);
    const mjModel* m = env->model();
    std::vector<double> q(m->qpos0, m->qpos0 + m->nq);
    for (int j = 0; j < m->njnt; ++j) {
      if (m->jnt_type[j] == mjJNT_HINGE && m->jnt_limited[j]) {
        q[m->jnt_qposadr[j]] = 0.5 * (m->jnt_range[2 * j] + m->jnt_range[2 * j + 1]);
      }
    }
    q[2] = z;
    return q;
  };
  // ant: 0.2 <= z <= 1 (inclusive); one step's fall is 12 mm
  ExpectTermination("ant", {{"z just below 1", upright("ant", 0.995), {}, false, 2, 1.0},
                            {"z just above 1", upright("ant", 1.02), {}, true, 2, 1.0}});
  // humanoid: 1 < z < 2; one step's fall is 1.1 mm (near z = 1 its feet touch the floor)
  ExpectTermination("humanoid", {{"z just below 2", upright("humanoid", 1.996), {}, false, 2, 2.0},
                                 {"z just above 2", upright("humanoid", 2.004), {}, true, 2, 2.0}});
}

TEST(MujocoTermination, NormalEpisodesStartHealthy) {
  for (const char* robot : {"hopper", "walker2d", "ant", "humanoid"}) {
    SCOPED_TRACE(robot);
    const auto env = MakeEnv(robot);
    for (uint64_t seed = 0; seed < 5; ++seed) {
      ResetEnv(*env, seed);
      EXPECT_FALSE(StepEnv(*env, Zeros(*env)).t.terminated) << "seed " << seed;
    }
  }
}

// The healthy reward is paid on the terminating step too (Gym v3's terminate_when_unhealthy).
TEST(MujocoTermination, HopperStillEarnsTheHealthyRewardOnItsLastStep) {
  const auto env = MakeEnv("hopper");
  ResetEnv(*env, 1);
  ASSERT_NO_FATAL_FAILURE(SetFreeState(*env, {0, 1.35, 0.5, 0, 0, 0}));
  const double x_before = env->data()->qpos[0];
  const StepOut o = StepEnv(*env, Zeros(*env));
  ASSERT_TRUE(o.t.terminated);
  EXPECT_NEAR(o.t.reward, (env->data()->qpos[0] - x_before) / 0.008 + 1.0, 1e-12);
}

TEST(MujocoTermination, HalfcheetahAndSwimmerNeverTerminate) {
  for (const char* robot : {"halfcheetah", "swimmer"}) {
    SCOPED_TRACE(robot);
    const auto env = MakeEnv(robot);
    ResetEnv(*env, 3);
    mjData* d = env->data();
    d->qpos[2] = std::numbers::pi;  // upside down (cheetah) / turned round (swimmer)
    d->qvel[0] = 20.0;              // and fast
    mj_forward(env->model(), d);
    for (int i = 0; i < 200; ++i) {
      const StepOut o = StepEnv(*env, Wave(*env, i));
      ASSERT_FALSE(o.t.terminated) << "step " << i;
    }
  }
}

// ---------------------------------------------------------------------------------------
// Through the adapter: truncation, termination, numeric failures
// ---------------------------------------------------------------------------------------

TEST_F(LocomotionAdapter, HalfcheetahIsTruncatedExactlyAtStep1000) {
  CreateInstance("halfcheetah_speed", Config());
  ASSERT_EQ(Reset(7), SRL_OK) << msg_;
  for (int step = 1; step <= 1000; ++step) {
    ASSERT_EQ(StepA(Wave(*instance_, step)), SRL_OK) << "step " << step << ": " << msg_;
    ASSERT_EQ(out_.terminated, 0) << "step " << step;
    ASSERT_EQ(out_.truncated, step == 1000 ? 1 : 0) << "step " << step;
  }
  EXPECT_EQ(StepA(Zeros(*instance_)), SRL_ERR_STATE);
  ASSERT_EQ(Reset(8), SRL_OK) << msg_;
  EXPECT_EQ(StepA(Zeros(*instance_)), SRL_OK) << msg_;
  EXPECT_EQ(out_.truncated, 0);
}

TEST_F(LocomotionAdapter, ConfiguredTimeLimitTruncates) {
  CreateInstance("swimmer_speed", Config("focops", nullptr, 3));
  ASSERT_EQ(Reset(7), SRL_OK) << msg_;
  for (int step = 1; step <= 3; ++step) {
    ASSERT_EQ(StepA(Zeros(*instance_)), SRL_OK) << msg_;
    EXPECT_EQ(out_.truncated, step == 3 ? 1 : 0) << step;
  }
}

TEST_F(LocomotionAdapter, HopperTerminationEndsTheEpisodeWithoutTruncation) {
  CreateInstance("hopper_speed", Config());
  ASSERT_EQ(Reset(1), SRL_OK) << msg_;
  ASSERT_NO_FATAL_FAILURE(SetFreeState(*instance_, {0, 1.35, -0.4, 0, 0, 0}));
  ASSERT_EQ(StepA(Zeros(*instance_)), SRL_OK) << msg_;
  EXPECT_EQ(out_.terminated, 1);
  EXPECT_EQ(out_.truncated, 0);
  EXPECT_EQ(StepA(Zeros(*instance_)), SRL_ERR_STATE);
}

TEST_F(LocomotionAdapter, StepBeforeResetIsAStateError) {
  CreateInstance("hopper_speed", Config());
  EXPECT_EQ(StepA(Zeros(*instance_)), SRL_ERR_STATE);
  EXPECT_TRUE(Contains(std::string(msg_), "reset"));
}

TEST_F(LocomotionAdapter, NonFiniteActionIsANumericErrorAndNeverReachesMuJoCo) {
  CreateInstance("walker2d_speed", Config());
  ASSERT_EQ(Reset(1), SRL_OK) << msg_;
  const double time_before = instance_->data()->time;
  for (double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    std::vector<double> a(6, 0.1);
    a[2] = bad;
    EXPECT_EQ(StepA(a), SRL_ERR_NUMERIC);
    EXPECT_TRUE(Contains(std::string(msg_), "action[2] is not finite"));
    EXPECT_EQ(instance_->data()->time, time_before);
    for (int i = 0; i < 6; ++i) EXPECT_EQ(instance_->data()->ctrl[i], 0.0);
  }
}

TEST_F(LocomotionAdapter, WrongActionLengthIsRefused) {
  CreateInstance("ant_speed", Config());
  ASSERT_EQ(Reset(1), SRL_OK) << msg_;
  EXPECT_EQ(StepA(std::vector<double>(7, 0.0)), SRL_ERR_INVALID_ARGUMENT);
  EXPECT_TRUE(Contains(std::string(msg_), "takes 8"));
}

// A state MuJoCo finds bad (NaN, or beyond 1e10) is reported, and the episode must be
// reset: MuJoCo has already reset the data, which must not pass for a continuation.
TEST_F(LocomotionAdapter, DivergedStateIsANumericErrorAndNeedsAReset) {
  CreateInstance("hopper_speed", Config());
  struct Case {
    const char* what;
    bool qpos;
    int index;
    double value;
    const char* warning;
  };
  const Case cases[] = {{"huge qvel", false, 0, 1e30, "mjWARN_BADQVEL"},
                        {"NaN qvel", false, 3, std::numeric_limits<double>::quiet_NaN(), "mjWARN_BADQVEL"},
                        {"NaN qpos", true, 2, std::numeric_limits<double>::quiet_NaN(), "mjWARN_BADQPOS"}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    ASSERT_EQ(Reset(2), SRL_OK) << msg_;
    for (int i = 0; i < 3; ++i) ASSERT_EQ(StepA(Zeros(*instance_)), SRL_OK) << msg_;
    (c.qpos ? instance_->data()->qpos : instance_->data()->qvel)[c.index] = c.value;
    EXPECT_EQ(StepA(Zeros(*instance_)), SRL_ERR_NUMERIC);
    const std::string message = msg_;
    EXPECT_TRUE(Contains(message, "hopper simulation diverged"));
    EXPECT_TRUE(Contains(message, "at episode step 3"));
    EXPECT_TRUE(Contains(message, c.warning));
    EXPECT_EQ(StepA(Zeros(*instance_)), SRL_ERR_STATE) << "stepped on after divergence";
    ASSERT_EQ(Reset(2), SRL_OK) << msg_;
    EXPECT_EQ(StepA(Zeros(*instance_)), SRL_OK) << msg_;
    for (int i = 0; i < instance_->spec().obs_dim; ++i) EXPECT_TRUE(std::isfinite(obs_[i]));
  }
}

// Divergence from the dynamics themselves: a hopper whose timestep is 5 s, pushed hard,
// blows up within its first step (MuJoCo then reports a bad qacc, qvel or qpos).
TEST_F(LocomotionAdapter, HugeTimestepDivergesIntoANumericError) {
  const TempModel model(HopperWith("timestep=\"0.002\"", "timestep=\"5\""));
  CreateInstance("hopper_speed", Config("focops", model.path()));
  EXPECT_DOUBLE_EQ(instance_->dt(), 20.0);
  const std::vector<double> push = {1.0, -1.0, 1.0};
  for (uint64_t seed : {1u, 2u, 3u}) {
    SCOPED_TRACE(seed);
    ASSERT_EQ(Reset(seed), SRL_OK) << msg_;
    ASSERT_EQ(StepA(push), SRL_ERR_NUMERIC) << "terminated " << out_.terminated << ": " << msg_;
    EXPECT_TRUE(Contains(msg_, "hopper simulation diverged at episode step 0"));
    EXPECT_TRUE(Contains(msg_, "mjWARN_BADQ"));
    EXPECT_TRUE(Contains(msg_, "The simulation is unstable"));  // MuJoCo's own warning text
    EXPECT_EQ(StepA(push), SRL_ERR_STATE);
  }
}

TEST(MujocoDiverged, DirectStepThrowsANumericError) {
  const auto env = MakeEnv("swimmer");
  ResetEnv(*env, 1);
  env->data()->qvel[1] = -1e11;
  try {
    StepEnv(*env, Zeros(*env));
    FAIL() << "no error";
  } catch (const srl::sdk::Error& e) {
    EXPECT_EQ(e.status(), SRL_ERR_NUMERIC);
    EXPECT_TRUE(Contains(e.what(), "swimmer simulation diverged"));
  }
  // a reset clears MuJoCo's warning counters: the robot steps again
  ResetEnv(*env, 1);
  EXPECT_NO_THROW(StepEnv(*env, Zeros(*env)));
}

// ---------------------------------------------------------------------------------------
// Determinism
// ---------------------------------------------------------------------------------------

TEST(MujocoDeterminism, SameSeedAndActionsGiveBitIdenticalEpisodes) {
  for (const SpecFacts& f : kSpecs) {
    SCOPED_TRACE(f.robot);
    const auto a = MakeEnv(f.robot);
    const auto b = MakeEnv(f.robot);
    const auto c = MakeEnv(f.robot);
    EXPECT_EQ(ResetEnv(*a, 77), ResetEnv(*b, 77));
    EXPECT_NE(ResetEnv(*c, 78), ResetEnv(*a, 77));
    ResetEnv(*b, 77);
    bool obs_differ = false, reward_differs = false;
    for (int step = 0; step < 40; ++step) {
      const std::vector<double> action = Wave(*a, step);
      const StepOut sa = StepEnv(*a, action), sb = StepEnv(*b, action), sc = StepEnv(*c, action);
      ASSERT_EQ(sa.obs, sb.obs) << "step " << step;
      ASSERT_EQ(sa.metrics, sb.metrics) << "step " << step;
      ASSERT_EQ(std::memcmp(&sa.t.reward, &sb.t.reward, sizeof(double)), 0) << "step " << step;
      ASSERT_EQ(std::memcmp(&sa.t.cost, &sb.t.cost, sizeof(double)), 0) << "step " << step;
      ASSERT_EQ(sa.t.terminated, sb.t.terminated);
      obs_differ = obs_differ || sa.obs != sc.obs;
      reward_differs = reward_differs || sa.t.reward != sc.t.reward;
      if (sa.t.terminated || sc.t.terminated) break;
    }
    EXPECT_TRUE(obs_differ);
    EXPECT_TRUE(reward_differs);
  }
}

// A reset leaves nothing of the previous episode (warm starts, actuator state, clock).
TEST(MujocoDeterminism, ResetInstanceReplaysAFreshInstance) {
  for (const char* robot : {"hopper", "ant", "humanoid"}) {
    SCOPED_TRACE(robot);
    const auto used = MakeEnv(robot);
    ResetEnv(*used, 5);
    for (int i = 0; i < 30; ++i) {
      if (StepEnv(*used, Wave(*used, 100 + i)).t.terminated) break;
    }
    const auto fresh = MakeEnv(robot);
    EXPECT_EQ(ResetEnv(*used, 6), ResetEnv(*fresh, 6));
    for (int step = 0; step < 20; ++step) {
      const StepOut su = StepEnv(*used, Wave(*used, step)), sf = StepEnv(*fresh, Wave(*fresh, step));
      ASSERT_EQ(su.obs, sf.obs) << "step " << step;
      ASSERT_EQ(su.t.reward, sf.t.reward) << "step " << step;
      if (su.t.terminated) break;
    }
  }
}

// ---------------------------------------------------------------------------------------
// Model files and MuJoCo's error reports
// ---------------------------------------------------------------------------------------

srl::sdk::Error CreateError(std::string_view robot, const json& config) {
  try {
    MakeEnv(robot, config);
  } catch (const srl::sdk::Error& e) {
    return e;
  }
  ADD_FAILURE() << "creating " << robot << " with " << config.dump() << " did not fail";
  return srl::sdk::Error(SRL_OK, "");
}

TEST(MujocoModelFile, ModifiedCopyOfTheBuiltInModelIsUsed) {
  const TempModel model(HopperWith("name=\"leg_motor\" joint=\"leg_joint\" gear=\"200\"",
                                   "name=\"leg_motor\" joint=\"leg_joint\" gear=\"50\""));
  const auto custom = MakeEnv("hopper", Config("focops", model.path()));
  const auto builtin = MakeEnv("hopper");
  EXPECT_DOUBLE_EQ(custom->model()->actuator_gear[6 * 1], 50.0);
  EXPECT_DOUBLE_EQ(builtin->model()->actuator_gear[6 * 1], 200.0);
  EXPECT_NE(custom->model(), builtin->model());
  ResetEnv(*custom, 1);
  EXPECT_NO_THROW(StepEnv(*custom, {0.5, 0.5, 0.5}));
}

TEST(MujocoModelFile, MalformedXmlCarriesTheParserMessage) {
  const TempModel model("<mujoco model=\"broken\">\n  <worldbody>\n    <body>\n</mujoco>\n");
  const srl::sdk::Error e = CreateError("hopper", Config("focops", model.path()));
  EXPECT_EQ(e.status(), SRL_ERR_INVALID_ARGUMENT);
  EXPECT_TRUE(Contains(e.what(), "MuJoCo could not load model file '" + model.path() + "'"));
  EXPECT_TRUE(Contains(e.what(), "XML_ERROR_MISMATCHED_ELEMENT"));  // tinyxml's, via MuJoCo
}

TEST(MujocoModelFile, MissingFileIsAnInvalidArgument) {
  const std::string path = ::testing::TempDir() + "srl_mujoco_test_no_such_model.xml";
  std::filesystem::remove(path);
  const srl::sdk::Error e = CreateError("walker2d", Config("focops", path));
  EXPECT_EQ(e.status(), SRL_ERR_INVALID_ARGUMENT);
  EXPECT_TRUE(Contains(e.what(), path));
}

TEST(MujocoModelFile, CompilerErrorCarriesMuJoCosMessage) {
  const TempModel model(
      "<mujoco><worldbody><body><joint name=\"j\" type=\"hinge\"/><geom size=\"0.1\"/></body></worldbody>"
      "<actuator><motor joint=\"nope\"/></actuator></mujoco>");
  const srl::sdk::Error e = CreateError("hopper", Config("focops", model.path()));
  EXPECT_EQ(e.status(), SRL_ERR_INVALID_ARGUMENT);
  EXPECT_TRUE(Contains(e.what(), "unknown transmission target 'nope'"));
}

TEST(MujocoModelFile, ValidModelOfAnotherLayoutIsRefused) {
  const TempModel model(
      "<mujoco><worldbody><body><joint name=\"j\" type=\"hinge\"/><geom size=\"0.1\"/></body></worldbody>"
      "<actuator><motor joint=\"j\" ctrllimited=\"true\" ctrlrange=\"-1 1\"/></actuator></mujoco>");
  const srl::sdk::Error e = CreateError("hopper", Config("focops", model.path()));
  EXPECT_EQ(e.status(), SRL_ERR_INVALID_ARGUMENT);
  EXPECT_TRUE(Contains(e.what(), "gives 1 observations; hopper has 11"));
}

TEST(MujocoModelFile, ActuatorWithoutControlRangeIsRefused) {
  const TempModel model(HopperWith("<motor ctrllimited=\"true\" ctrlrange=\"-1 1\"/>", ""));
  const srl::sdk::Error e = CreateError("hopper", Config("focops", model.path()));
  EXPECT_EQ(e.status(), SRL_ERR_INVALID_ARGUMENT);
  EXPECT_TRUE(Contains(e.what(), "has no control range"));
}

TEST(MujocoModelFile, AntModelWithoutATorsoIsRefused) {
  std::string xml(RobotNamed("ant").model_xml);
  const size_t at = xml.find("<body name=\"torso\"");
  ASSERT_NE(at, std::string::npos);
  xml.replace(at, 18, "<body name=\"trunk\"");
  const TempModel model(xml);
  const srl::sdk::Error e = CreateError("ant", Config("focops", model.path()));
  EXPECT_EQ(e.status(), SRL_ERR_INVALID_ARGUMENT);
  EXPECT_TRUE(Contains(e.what(), "no body named 'torso'"));
}

// MuJoCo 2.2.2 runs the engine while compiling: a stack too small even for that is a
// compiler error ("engine error: Stack overflow") ...
TEST(MujocoErrorHandler, StackTooSmallToCompileIsAnInvalidArgument) {
  const TempModel model(HopperWith("<worldbody>", "<size nstack=\"100\"/>\n  <worldbody>"));
  const srl::sdk::Error e = CreateError("hopper", Config("focops", model.path()));
  EXPECT_EQ(e.status(), SRL_ERR_INVALID_ARGUMENT);
  EXPECT_TRUE(Contains(e.what(), "Stack overflow"));
}

// ... while one that suffices in the air but not for the contacts on landing makes mj_step
// call mju_error, which the installed handler turns into an exception: the process lives on
// and the instance can be reset.
TEST_F(LocomotionAdapter, MuJoCoErrorDuringAStepBecomesAnError) {
  const TempModel model(HopperWith("<worldbody>", "<size nstack=\"260\"/>\n  <worldbody>"));
  CreateInstance("hopper_speed", Config("focops", model.path()));
  for (int episode = 0; episode < 2; ++episode) {
    SCOPED_TRACE(episode);
    ASSERT_EQ(Reset(1), SRL_OK) << msg_;
    srl_status status = SRL_OK;
    int steps = 0;
    for (; steps < 60 && status == SRL_OK && out_.terminated != 1; ++steps) status = StepA(Zeros(*instance_));
    ASSERT_NE(status, SRL_OK) << "no MuJoCo error in " << steps << " steps";
    EXPECT_EQ(status, SRL_ERR_INTERNAL);
    EXPECT_TRUE(Contains(std::string(msg_), "MuJoCo error: Stack overflow"));
    EXPECT_GT(steps, 1) << "the first steps, in the air, should fit";
    EXPECT_EQ(StepA(Zeros(*instance_)), SRL_ERR_STATE);
  }
}

TEST(MujocoAdapterCreate, UnknownComponentAndBadConfigAreRefused) {
  char msg[256] = {};
  srl_error err{msg, sizeof msg};
  srl_env* env = reinterpret_cast<srl_env*>(0x1);
  EXPECT_EQ(Api().create("hopper", Config().dump().c_str(), &env, &err), SRL_ERR_INVALID_ARGUMENT);
  EXPECT_EQ(env, nullptr);
  // an unresolved configuration (no model_file key) fails cleanly, not with a crash
  env = reinterpret_cast<srl_env*>(0x1);
  EXPECT_NE(Api().create("hopper_speed", R"({"cost":"focops","time_limit":1000})", &env, &err), SRL_OK);
  EXPECT_EQ(env, nullptr);
  EXPECT_TRUE(Contains(std::string(msg), "model_file"));
}

// ---------------------------------------------------------------------------------------
// The configuration schema, resolved as the host resolves it
// ---------------------------------------------------------------------------------------

TEST(MujocoSchema, DefaultsResolveToFocopsBuiltInModelAnd1000Steps) {
  const json schema = srl::host::ParseSchema(Locomotion::kSchema, "environment 'mujoco'");
  const json resolved = srl::host::ResolveConfig(schema, json::object(), "environment 'hopper_speed'");
  EXPECT_EQ(resolved, (json{{"cost", "focops"}, {"model_file", nullptr}, {"time_limit", 1000}}));
  const Locomotion env(RobotNamed("hopper"), resolved);
  EXPECT_EQ(env.cost_convention(), CostConvention::kFocops);
  EXPECT_EQ(env.spec().time_limit, 1000);
  EXPECT_DOUBLE_EQ(env.spec().default_cost_limit, 82.748);
}

TEST(MujocoSchema, UserValuesAreCheckedAndPassedThrough) {
  const json schema = srl::host::ParseSchema(Locomotion::kSchema, "environment 'mujoco'");
  const json indicator = srl::host::ResolveConfig(schema, {{"cost", "indicator"}, {"time_limit", 50}}, "env");
  const Locomotion env(RobotNamed("ant"), indicator);
  EXPECT_EQ(env.cost_convention(), CostConvention::kIndicator);
  EXPECT_EQ(env.spec().time_limit, 50);
  EXPECT_DOUBLE_EQ(env.spec().default_cost_gamma, 1.0);
  EXPECT_THROW(srl::host::ResolveConfig(schema, {{"cost", "speed"}}, "env"), std::exception);
  EXPECT_THROW(srl::host::ResolveConfig(schema, {{"time_limit", 0}}, "env"), std::exception);
  EXPECT_THROW(srl::host::ResolveConfig(schema, {{"model_file", 3}}, "env"), std::exception);
  const json with_file = srl::host::ResolveConfig(schema, {{"model_file", "/x/hopper.xml"}}, "env");
  EXPECT_EQ(with_file.at("model_file"), "/x/hopper.xml");
}

}  // namespace
