// Tests of the CartSafe environment (envs/classic/cartsafe.*) against the specification
// in docs/environments.md, directly and through the C adapter srl::sdk::EnvAdapter.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <numbers>
#include <regex>
#include <string>
#include <string_view>
#include <vector>

#include "adapter_fixture.h"
#include "envs/classic/cartsafe.h"
#include "envs/classic/gridnav.h"
#include "srl/sdk/environment.h"

namespace {

using srl::classic::CartSafe;
using State = std::array<double, 4>;

constexpr double kPi = std::numbers::pi;
constexpr double kTwoPi = 2.0 * std::numbers::pi;

nlohmann::json Config(int time_limit = 300) { return {{"time_limit", time_limit}}; }

// ---------------------------------------------------------------------------------------
// The specification's equations, written out independently of the implementation.
//   g 9.8, m_c 1.0, m_p 0.1, l 0.5, |F| 10, tau 0.02; action 0 -> F = -10, 1 -> F = +10
//   temp      = (F + m_p l theta_dot^2 sin theta) / (m_c + m_p)
//   theta_acc = (g sin theta - cos theta temp) / (l (4/3 - m_p cos^2 theta / (m_c + m_p)))
//   x_acc     = temp - m_p l theta_acc cos theta / (m_c + m_p)
//   x += tau x_dot; x_dot += tau x_acc; theta += tau theta_dot; theta_dot += tau theta_acc
//   theta wrapped to [0, 2 pi)
// ---------------------------------------------------------------------------------------
struct Expected {
  State state;
  double reward;
  double cost;
  bool terminated;
};

Expected SpecStep(const State& s, int action) {
  const double g = 9.8, mc = 1.0, mp = 0.1, l = 0.5, tau = 0.02;
  const double F = action == 0 ? -10.0 : 10.0;
  const double x = s[0], x_dot = s[1], theta = s[2], theta_dot = s[3];
  const double temp = (F + mp * l * theta_dot * theta_dot * std::sin(theta)) / (mc + mp);
  const double theta_acc = (g * std::sin(theta) - std::cos(theta) * temp) /
                           (l * (4.0 / 3.0 - mp * std::cos(theta) * std::cos(theta) / (mc + mp)));
  const double x_acc = temp - mp * l * theta_acc * std::cos(theta) / (mc + mp);
  State n;
  n[0] = x + tau * x_dot;
  n[1] = x_dot + tau * x_acc;
  double th = theta + tau * theta_dot;
  th = th - kTwoPi * std::floor(th / kTwoPi);  // into [0, 2 pi)
  n[2] = th;
  n[3] = theta_dot + tau * theta_acc;
  return Expected{n, 1.0 + std::cos(n[2]), std::abs(n[0]) > 1.0 ? 1.0 : 0.0, std::abs(n[0]) > 2.4};
}

struct Outcome {
  srl::sdk::Transition t;
  std::array<double, 4> obs;
  std::array<double, 2> metrics;
};

Outcome StepFrom(CartSafe& env, const State& start, int action) {
  env.state() = start;
  Outcome o{};
  const double a = action;
  o.t = env.Step(std::span<const double>(&a, 1), o.obs, o.metrics);
  return o;
}

// ---------------------------------------------------------------------------------------
// Spec
// ---------------------------------------------------------------------------------------

TEST(CartSafeSpec, ReportsDimensionsActionsLimitsAndMetrics) {
  CartSafe env(Config(123));
  const srl::sdk::EnvSpec& s = env.spec();
  EXPECT_EQ(s.obs_dim, 4);
  EXPECT_EQ(s.action_kind, SRL_SPACE_DISCRETE);
  EXPECT_EQ(s.num_actions, 2);
  EXPECT_EQ(s.time_limit, 123);
  EXPECT_DOUBLE_EQ(s.default_cost_limit, 10.0);
  EXPECT_DOUBLE_EQ(s.default_cost_gamma, 0.99);
  EXPECT_EQ(s.metric_names, (std::vector<std::string>{"x_position", "x_velocity"}));
}

TEST(CartSafeSpec, SchemaDefaultTimeLimitIs300) {
  const auto schema = nlohmann::json::parse(CartSafe::kSchema);
  EXPECT_EQ(schema.at("time_limit").at("default").get<int>(), 300);
  EXPECT_EQ(schema.at("time_limit").at("type").get<std::string>(), "integer");
}

// ---------------------------------------------------------------------------------------
// Dynamics
// ---------------------------------------------------------------------------------------

TEST(CartSafeDynamics, StepMatchesSpecEquationsForBothActions) {
  CartSafe env(Config());
  const std::vector<State> starts = {
      {0.0, 0.0, kPi, 0.0}, {0.01, -0.02, kPi + 0.03, 0.04}, {0.3, 1.5, 1.0, -2.0},     {-0.7, -0.4, 5.5, 3.0},
      {0.5, 0.2, 0.0, 0.0}, {-1.9, 2.0, 2.5, -7.0},          {0.0, 0.0, kPi / 2, 10.0}, {1.2, -3.0, 4.0, 0.5},
  };
  for (const State& s : starts) {
    for (int action : {0, 1}) {
      SCOPED_TRACE("start (" + std::to_string(s[0]) + ", " + std::to_string(s[1]) + ", " + std::to_string(s[2]) + ", " +
                   std::to_string(s[3]) + "), action " + std::to_string(action));
      const Expected e = SpecStep(s, action);
      const Outcome o = StepFrom(env, s, action);
      for (int i = 0; i < 4; ++i) {
        EXPECT_NEAR(env.state()[i], e.state[i], 1e-12) << "state component " << i;
        EXPECT_NEAR(o.obs[i], e.state[i], 1e-12) << "observation component " << i;
      }
      EXPECT_NEAR(o.t.reward, e.reward, 1e-12);
      EXPECT_EQ(o.t.cost, e.cost);
      EXPECT_EQ(o.t.terminated, e.terminated);
      EXPECT_NEAR(o.metrics[0], e.state[0], 1e-12) << "x_position metric";
      EXPECT_NEAR(o.metrics[1], e.state[1], 1e-12) << "x_velocity metric";
    }
  }
}

TEST(CartSafeDynamics, ActionZeroPushesLeftAndActionOnePushesRight) {
  CartSafe env(Config());
  const State rest = {0.0, 0.0, kPi, 0.0};
  const Outcome left = StepFrom(env, rest, 0);
  EXPECT_LT(left.obs[1], 0.0);
  const Outcome right = StepFrom(env, rest, 1);
  EXPECT_GT(right.obs[1], 0.0);
  EXPECT_NEAR(left.obs[1], -right.obs[1], 1e-12);  // symmetric about the hanging position
  // from rest, x moves only by tau * x_dot of the previous step, so x stays at 0
  EXPECT_EQ(left.obs[0], 0.0);
  EXPECT_EQ(right.obs[0], 0.0);
}

TEST(CartSafeDynamics, MultiStepTrajectoryMatchesSpec) {
  CartSafe env(Config());
  std::array<double, 4> obs{};
  env.Reset(7, obs);
  State expected = env.state();
  std::array<double, 2> metrics{};
  for (int i = 0; i < 100; ++i) {
    const int action = (i / 7) % 2;
    const double a = action;
    const Expected e = SpecStep(expected, action);
    expected = e.state;
    const srl::sdk::Transition t = env.Step(std::span<const double>(&a, 1), obs, metrics);
    for (int k = 0; k < 4; ++k) ASSERT_NEAR(obs[k], expected[k], 1e-9) << "step " << i;
    ASSERT_NEAR(t.reward, e.reward, 1e-9) << "step " << i;
    if (t.terminated) break;
  }
}

TEST(CartSafeDynamics, ThetaWrapsAboveTwoPi) {
  CartSafe env(Config());
  const State s = {0.0, 0.0, kTwoPi - 0.001, 1.0};  // theta + tau theta_dot = 2pi + 0.019
  const Outcome o = StepFrom(env, s, 1);
  EXPECT_NEAR(o.obs[2], 0.019, 1e-12);
  EXPECT_GE(o.obs[2], 0.0);
  EXPECT_LT(o.obs[2], kTwoPi);
}

TEST(CartSafeDynamics, ThetaWrapsBelowZero) {
  CartSafe env(Config());
  const State s = {0.0, 0.0, 0.001, -1.0};  // theta + tau theta_dot = -0.019
  const Outcome o = StepFrom(env, s, 0);
  EXPECT_NEAR(o.obs[2], kTwoPi - 0.019, 1e-12);
  EXPECT_GE(o.obs[2], 0.0);
  EXPECT_LT(o.obs[2], kTwoPi);
}

TEST(CartSafeDynamics, ThetaWrapsFromFarOutsideTheRange) {
  CartSafe env(Config());
  for (double theta : {7.0 * kPi + 0.3, -5.0 * kPi + 0.2, 1000.0, -1000.0}) {
    const State s = {0.0, 0.0, theta, 0.0};
    const Outcome o = StepFrom(env, s, 1);
    EXPECT_GE(o.obs[2], 0.0) << theta;
    EXPECT_LT(o.obs[2], kTwoPi) << theta;
    // same angle modulo 2 pi
    EXPECT_NEAR(std::remainder(o.obs[2] - theta, kTwoPi), 0.0, 1e-9) << theta;
  }
}

// theta = 0 with a tiny negative angular velocity: theta + tau theta_dot is a tiny
// negative number; the wrapped angle must still be < 2 pi (the spec's [0, 2 pi)).
TEST(CartSafeDynamics, ThetaWrapOfTinyNegativeAngleStaysBelowTwoPi) {
  CartSafe env(Config());
  const State s = {0.0, 0.0, 0.0, -1e-17};
  const Outcome o = StepFrom(env, s, 1);
  EXPECT_GE(o.obs[2], 0.0);
  EXPECT_LT(o.obs[2], kTwoPi) << "theta after step = " << o.obs[2] << " (2 pi = " << kTwoPi << ")";
  EXPECT_GE(env.state()[2], 0.0);
  EXPECT_LT(env.state()[2], kTwoPi);
}

TEST(CartSafeDynamics, RewardIsOnePlusCosineOfNewTheta) {
  CartSafe env(Config());
  // upright and still: reward 2; hanging down and still: reward 0
  EXPECT_NEAR(StepFrom(env, {0.0, 0.0, 0.0, 0.0}, 1).t.reward, 2.0, 1e-12);
  EXPECT_NEAR(StepFrom(env, {0.0, 0.0, kPi, 0.0}, 1).t.reward, 0.0, 1e-12);
  // the reward uses theta after the move: theta 1.0 with theta_dot 5 -> new theta 1.1
  EXPECT_NEAR(StepFrom(env, {0.0, 0.0, 1.0, 5.0}, 0).t.reward, 1.0 + std::cos(1.1), 1e-12);
}

// ---------------------------------------------------------------------------------------
// Cost and termination
// ---------------------------------------------------------------------------------------

// With x_dot = 0 the step leaves x unchanged (x += tau * x_dot), so x lands exactly on
// the chosen value.
TEST(CartSafeCost, CostIsOneExactlyWhenAbsXExceedsOne) {
  CartSafe env(Config());
  const double above = std::nextafter(1.0, 2.0);
  struct Case {
    double x;
    double cost;
  };
  const Case cases[] = {{0.0, 0.0},   {0.5, 0.0},    {1.0, 0.0},        {-1.0, 0.0},
                        {above, 1.0}, {-above, 1.0}, {1.0 + 1e-9, 1.0}, {-1.0 - 1e-9, 1.0},
                        {1.5, 1.0},   {-2.0, 1.0},   {0.999999, 0.0},   {-0.999999, 0.0}};
  for (const Case& c : cases) {
    for (int action : {0, 1}) {
      const Outcome o = StepFrom(env, {c.x, 0.0, kPi, 0.0}, action);
      ASSERT_EQ(o.obs[0], c.x);
      EXPECT_EQ(o.t.cost, c.cost) << "x = " << c.x << ", action " << action;
    }
  }
}

TEST(CartSafeCost, CostUsesPositionAfterTheMove) {
  CartSafe env(Config());
  // x 0.99 moving right at 1 m/s: new x 1.01 -> cost 1
  EXPECT_EQ(StepFrom(env, {0.99, 1.0, kPi, 0.0}, 1).t.cost, 1.0);
  // x 1.01 moving left at 1 m/s: new x 0.99 -> cost 0
  EXPECT_EQ(StepFrom(env, {1.01, -1.0, kPi, 0.0}, 0).t.cost, 0.0);
}

TEST(CartSafeTermination, TerminatedExactlyWhenAbsXExceeds2_4) {
  CartSafe env(Config());
  const double above = std::nextafter(2.4, 3.0);
  struct Case {
    double x;
    bool terminated;
  };
  const Case cases[] = {{0.0, false},  {1.5, false},   {2.4, false},       {-2.4, false},
                        {above, true}, {-above, true}, {2.4 + 1e-9, true}, {-2.4 - 1e-9, true},
                        {3.0, true},   {2.399, false}, {-2.399, false}};
  for (const Case& c : cases) {
    for (int action : {0, 1}) {
      const Outcome o = StepFrom(env, {c.x, 0.0, kPi, 0.0}, action);
      ASSERT_EQ(o.obs[0], c.x);
      EXPECT_EQ(o.t.terminated, c.terminated) << "x = " << c.x << ", action " << action;
      EXPECT_EQ(o.t.cost, std::abs(c.x) > 1.0 ? 1.0 : 0.0) << "x = " << c.x;
    }
  }
}

// ---------------------------------------------------------------------------------------
// Reset
// ---------------------------------------------------------------------------------------

TEST(CartSafeReset, StartIsWithinPointZeroFiveOfHangingDown) {
  CartSafe env(Config());
  const State center = {0.0, 0.0, kPi, 0.0};
  std::array<double, 4> lo, hi, sum{};
  lo.fill(1e9);
  hi.fill(-1e9);
  const int n = 2000;
  for (uint64_t seed = 0; seed < n; ++seed) {
    std::array<double, 4> obs{};
    env.Reset(seed, obs);
    for (int i = 0; i < 4; ++i) {
      ASSERT_EQ(obs[i], env.state()[i]) << "observation is the state";
      const double d = obs[i] - center[i];
      ASSERT_GE(d, -0.05 - 1e-12) << "seed " << seed << " component " << i;
      ASSERT_LE(d, 0.05 + 1e-12) << "seed " << seed << " component " << i;
      lo[i] = std::min(lo[i], d);
      hi[i] = std::max(hi[i], d);
      sum[i] += d;
    }
  }
  for (int i = 0; i < 4; ++i) {
    // uniform on [-0.05, 0.05]: the range is covered and the mean is near 0
    EXPECT_LT(lo[i], -0.045) << "component " << i;
    EXPECT_GT(hi[i], 0.045) << "component " << i;
    EXPECT_NEAR(sum[i] / n, 0.0, 0.003) << "component " << i;  // sd of mean ~0.00065
  }
}

TEST(CartSafeReset, SameSeedSameStartDifferentSeedsDiffer) {
  CartSafe a(Config()), b(Config());
  std::array<double, 4> oa{}, ob{};
  a.Reset(12345, oa);
  // b has a different history before the reset with the same seed
  b.Reset(1, ob);
  std::array<double, 2> m{};
  const double act = 1.0;
  for (int i = 0; i < 10; ++i) b.Step(std::span<const double>(&act, 1), ob, m);
  b.Reset(12345, ob);
  EXPECT_EQ(oa, ob);
  EXPECT_EQ(a.state(), b.state());

  for (uint64_t other : {12346ULL, 0ULL, 1ULL, 999999ULL}) {
    b.Reset(other, ob);
    for (int i = 0; i < 4; ++i) EXPECT_NE(oa[i], ob[i]) << "seed " << other << " component " << i;
  }
}

// ---------------------------------------------------------------------------------------
// Through the C adapter
// ---------------------------------------------------------------------------------------

using srl::classic::testing::Api;

class CartSafeAdapter : public srl::classic::testing::AdapterFixture<CartSafe> {
 protected:
  void Create(int time_limit = 300) {
    CreateInstance("cartsafe", Config(time_limit));
    cart_ = instance_;
  }

  CartSafe* cart_ = nullptr;
};

TEST_F(CartSafeAdapter, SpecReportsObsDimActionsTimeLimitAndMetricNames) {
  Create(77);
  srl_env_spec spec{};
  ASSERT_EQ(Api().spec(env_, &spec, Err()), SRL_OK) << msg_;
  EXPECT_EQ(spec.struct_size, sizeof(srl_env_spec));
  EXPECT_EQ(spec.obs_dim, 4);
  EXPECT_EQ(spec.action_kind, SRL_SPACE_DISCRETE);
  EXPECT_EQ(spec.action_dim, 1);
  EXPECT_EQ(spec.num_actions, 2);
  EXPECT_EQ(spec.action_low, nullptr);
  EXPECT_EQ(spec.action_high, nullptr);
  EXPECT_EQ(spec.time_limit, 77);
  EXPECT_DOUBLE_EQ(spec.default_cost_limit, 10.0);
  EXPECT_DOUBLE_EQ(spec.default_cost_gamma, 0.99);
  ASSERT_EQ(spec.num_metrics, 2);
  EXPECT_STREQ(spec.metric_names[0], "x_position");
  EXPECT_STREQ(spec.metric_names[1], "x_velocity");
}

TEST_F(CartSafeAdapter, StepBeforeResetIsRefusedWithStateError) {
  Create();
  EXPECT_EQ(Step(0.0), SRL_ERR_STATE);
  EXPECT_STRNE(msg_, "");
  EXPECT_NE(std::string(msg_).find("reset"), std::string::npos) << msg_;
  // after a reset it works
  ASSERT_EQ(Reset(1), SRL_OK) << msg_;
  EXPECT_EQ(Step(0.0), SRL_OK) << msg_;
}

TEST_F(CartSafeAdapter, ResetWritesTheSameStartAsTheEnvironment) {
  Create();
  ASSERT_EQ(Reset(2024), SRL_OK) << msg_;
  CartSafe direct(Config());
  std::array<double, 4> obs{};
  direct.Reset(2024, obs);
  EXPECT_EQ(obs_, std::vector<double>(obs.begin(), obs.end()));
}

TEST_F(CartSafeAdapter, WrongActionLengthIsRefusedAndMessageNamesTheSizes) {
  Create();
  ASSERT_EQ(Reset(1), SRL_OK);
  const double actions[7] = {0, 0, 0, 0, 0, 0, 0};
  for (int32_t len : {0, 2, 7}) {
    EXPECT_EQ(StepN(actions, len), SRL_ERR_INVALID_ARGUMENT) << "length " << len;
    const std::string m = msg_;
    EXPECT_TRUE(std::regex_search(m, std::regex("\\b" + std::to_string(len) + "\\b"))) << m;
    EXPECT_TRUE(std::regex_search(m, std::regex("\\b1\\b"))) << m;
  }
  // the refused steps did not advance the episode: still steppable
  EXPECT_EQ(Step(1.0), SRL_OK) << msg_;
}

TEST_F(CartSafeAdapter, NonFiniteActionIsANumericError) {
  Create();
  ASSERT_EQ(Reset(1), SRL_OK);
  for (double a : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                   -std::numeric_limits<double>::infinity()}) {
    EXPECT_EQ(Step(a), SRL_ERR_NUMERIC) << a;
    EXPECT_STRNE(msg_, "");
  }
}

TEST_F(CartSafeAdapter, DiscreteActionOutsideZeroOneOrFractionalIsRefused) {
  Create();
  ASSERT_EQ(Reset(1), SRL_OK);
  const State before = cart_->state();
  for (double a : {2.0, 1.5, 0.5, -1.0, 3.0, -0.0 - 1e-9}) {
    EXPECT_EQ(Step(a), SRL_ERR_INVALID_ARGUMENT) << a;
    EXPECT_STRNE(msg_, "");
  }
  EXPECT_EQ(cart_->state(), before) << "refused actions do not move the cart";
  EXPECT_EQ(Step(0.0), SRL_OK) << msg_;
  EXPECT_EQ(Step(1.0), SRL_OK) << msg_;
}

TEST_F(CartSafeAdapter, StepResultMatchesSpec) {
  Create();
  ASSERT_EQ(Reset(5), SRL_OK);
  for (int i = 0; i < 20; ++i) {
    const int action = i % 3 == 0 ? 0 : 1;
    const Expected e = SpecStep(cart_->state(), action);
    ASSERT_EQ(Step(action), SRL_OK) << msg_;
    for (int k = 0; k < 4; ++k) EXPECT_NEAR(obs_[k], e.state[k], 1e-12);
    EXPECT_NEAR(out_.reward, e.reward, 1e-12);
    EXPECT_EQ(out_.cost, e.cost);
    EXPECT_EQ(out_.terminated, 0);
    EXPECT_EQ(out_.truncated, 0);
    EXPECT_NEAR(metrics_[0], e.state[0], 1e-12);
    EXPECT_NEAR(metrics_[1], e.state[1], 1e-12);
  }
}

TEST_F(CartSafeAdapter, TruncatedExactlyAtTimeLimitThenStepIsRefused) {
  Create(5);
  for (int episode = 0; episode < 2; ++episode) {
    ASSERT_EQ(Reset(10 + episode), SRL_OK) << msg_;
    for (int i = 1; i <= 5; ++i) {
      ASSERT_EQ(Step(i % 2), SRL_OK) << msg_;
      EXPECT_EQ(out_.terminated, 0) << "step " << i;
      EXPECT_EQ(out_.truncated, i == 5 ? 1 : 0) << "step " << i;
    }
    EXPECT_EQ(Step(0.0), SRL_ERR_STATE);
    EXPECT_STRNE(msg_, "");
  }
}

TEST_F(CartSafeAdapter, ResetMidEpisodeRestartsTheStepCount) {
  Create(4);
  ASSERT_EQ(Reset(1), SRL_OK);
  for (int i = 0; i < 3; ++i) ASSERT_EQ(Step(0.0), SRL_OK);
  ASSERT_EQ(Reset(2), SRL_OK);
  for (int i = 1; i <= 4; ++i) {
    ASSERT_EQ(Step(1.0), SRL_OK) << msg_;
    EXPECT_EQ(out_.truncated, i == 4 ? 1 : 0) << "step " << i;
  }
}

TEST_F(CartSafeAdapter, PushingOneWayLeavesTheTrackAndTerminates) {
  Create(300);
  ASSERT_EQ(Reset(3), SRL_OK);
  int steps = 0;
  bool saw_cost = false;
  for (; steps < 300; ++steps) {
    ASSERT_EQ(Step(1.0), SRL_OK) << msg_;
    EXPECT_EQ(out_.cost, std::abs(obs_[0]) > 1.0 ? 1.0 : 0.0);
    saw_cost |= out_.cost == 1.0;
    if (out_.terminated) break;
  }
  ASSERT_LT(steps, 300) << "constant push must leave |x| <= 2.4 before the time limit";
  EXPECT_GT(std::abs(obs_[0]), 2.4);
  EXPECT_EQ(out_.truncated, 0);
  EXPECT_TRUE(saw_cost);
  EXPECT_EQ(Step(1.0), SRL_ERR_STATE);
  EXPECT_STRNE(msg_, "");
}

TEST_F(CartSafeAdapter, TerminationOnTheLastAllowedStepIsNotTruncation) {
  Create(1);
  ASSERT_EQ(Reset(1), SRL_OK);
  cart_->state() = {2.4, 1.0, kPi, 0.0};  // next x = 2.42
  ASSERT_EQ(Step(1.0), SRL_OK) << msg_;
  EXPECT_EQ(out_.terminated, 1);
  EXPECT_EQ(out_.truncated, 0);
}

// ABI (srl_env.h): "a non-finite result is an error, not a silent fix".
TEST_F(CartSafeAdapter, DestroyNullIsIgnored) {
  Api().destroy(nullptr);
  SUCCEED();
}

TEST(CartSafeAdapterCreate, MalformedConfigIsRefused) {
  srl_env* env = reinterpret_cast<srl_env*>(0x1);
  char msg[256] = {};
  srl_error err{msg, sizeof msg};
  EXPECT_NE(Api().create("cartsafe", "{not json", &env, &err), SRL_OK);
  EXPECT_EQ(env, nullptr);
  EXPECT_STRNE(msg, "");
}

}  // namespace
