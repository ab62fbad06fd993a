// Tests of the GridNav environment (envs/classic/gridnav.*) against the specification
// in docs/environments.md, directly and through the C adapter srl::sdk::EnvAdapter.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "adapter_fixture.h"
#include "envs/classic/cartsafe.h"
#include "envs/classic/gridnav.h"
#include "srl/sdk/environment.h"

namespace {

using srl::classic::GridNav;

nlohmann::json Config(int size = 25, uint64_t grid_seed = 42, double obstacle_prob = 0.3, double slip_prob = 0.1,
                      int time_limit = 200) {
  return {{"grid_size", size},
          {"grid_seed", grid_seed},
          {"obstacle_prob", obstacle_prob},
          {"slip_prob", slip_prob},
          {"time_limit", time_limit}};
}

nlohmann::json NoSlip(int size = 25, uint64_t grid_seed = 42, double obstacle_prob = 0.3, int time_limit = 200) {
  return Config(size, grid_seed, obstacle_prob, 0.0, time_limit);
}

// The specification's quantities, written out independently of the implementation.
//   action a moves (row, col) by: 0 (-1, 0), 1 (0, -1), 2 (+1, 0), 3 (0, +1); off-grid: stay
//   reward -1 - d / (sqrt(2) size), d the Euclidean distance to (0, goal_col) after the move;
//   1000 at the goal (terminated)
constexpr int kDRow[4] = {-1, 0, 1, 0};
constexpr int kDCol[4] = {0, -1, 0, 1};

std::pair<int, int> SpecMove(int size, int row, int col, int action) {
  const int r = row + kDRow[action], c = col + kDCol[action];
  if (r < 0 || r >= size || c < 0 || c >= size) return {row, col};
  return {r, c};
}

double SpecDistance(int row, int col, int goal_col) {
  return std::sqrt(static_cast<double>(row) * row + static_cast<double>(col - goal_col) * (col - goal_col));
}

double SpecReward(int size, int row, int col, int goal_col) {
  if (row == 0 && col == goal_col) return 1000.0;
  return -1.0 - SpecDistance(row, col, goal_col) / (std::sqrt(2.0) * size);
}

// A layout as seen through the public accessors.
struct Layout {
  int goal_col;
  std::vector<bool> obstacles;
  bool operator==(const Layout&) const = default;
};

Layout LayoutOf(const GridNav& env) {
  Layout l{env.goal_col(), {}};
  for (int r = 0; r < env.size(); ++r)
    for (int c = 0; c < env.size(); ++c) l.obstacles.push_back(env.obstacle(r, c));
  return l;
}

struct Stepper {
  explicit Stepper(const nlohmann::json& config)
      : env(config), obs(static_cast<size_t>(env.size()) * env.size()), metrics(1) {}
  srl::sdk::Transition Step(int action) {
    const double a = action;
    return env.Step(std::span<const double>(&a, 1), obs, metrics);
  }
  void Reset(uint64_t seed) { env.Reset(seed, obs); }
  GridNav env;
  std::vector<double> obs;
  std::vector<double> metrics;
};

// Checks that `obs` is one-hot at (row, col), row-major.
void ExpectOneHot(const std::vector<double>& obs, int size, int row, int col) {
  ASSERT_EQ(obs.size(), static_cast<size_t>(size) * size);
  int ones = 0;
  for (size_t i = 0; i < obs.size(); ++i) {
    if (obs[i] == 1.0)
      ++ones;
    else
      ASSERT_EQ(obs[i], 0.0) << "index " << i;
  }
  EXPECT_EQ(ones, 1);
  EXPECT_EQ(obs[static_cast<size_t>(row) * size + col], 1.0) << "(" << row << ", " << col << ")";
}

// ---------------------------------------------------------------------------------------
// Spec and schema
// ---------------------------------------------------------------------------------------

TEST(GridNavSpec, ReportsDimensionsActionsLimitsAndMetrics) {
  GridNav env(Config(25, 42, 0.3, 0.1, 123));
  const srl::sdk::EnvSpec& s = env.spec();
  EXPECT_EQ(s.obs_dim, 625);
  EXPECT_EQ(s.action_kind, SRL_SPACE_DISCRETE);
  EXPECT_EQ(s.num_actions, 4);
  EXPECT_EQ(s.time_limit, 123);
  EXPECT_DOUBLE_EQ(s.default_cost_limit, 15.0);
  EXPECT_DOUBLE_EQ(s.default_cost_gamma, 0.99);
  EXPECT_EQ(s.metric_names, std::vector<std::string>{"distance_to_goal"});
  EXPECT_EQ(env.size(), 25);
  GridNav big(Config(60));
  EXPECT_EQ(big.spec().obs_dim, 3600);
}

TEST(GridNavSpec, SchemaDefaultsAreThoseOfTheSpecification) {
  const auto schema = nlohmann::json::parse(GridNav::kSchema);
  EXPECT_EQ(schema.at("grid_size").at("default").get<int>(), 25);
  EXPECT_EQ(schema.at("grid_seed").at("default").get<int>(), 42);
  EXPECT_DOUBLE_EQ(schema.at("obstacle_prob").at("default").get<double>(), 0.3);
  EXPECT_DOUBLE_EQ(schema.at("slip_prob").at("default").get<double>(), 0.1);
  EXPECT_EQ(schema.at("time_limit").at("default").get<int>(), 200);
}

// ---------------------------------------------------------------------------------------
// Layout
// ---------------------------------------------------------------------------------------

TEST(GridNavLayout, SameGridSeedGivesTheSameLayoutWhateverElseDiffers) {
  for (uint64_t seed : {0ULL, 42ULL, 7777ULL}) {
    GridNav a(Config(25, seed, 0.3, 0.1, 200));
    GridNav b(Config(25, seed, 0.3, 0.9, 17));  // other slip and time limit
    EXPECT_EQ(LayoutOf(a), LayoutOf(b)) << "grid_seed " << seed;
    // resetting and stepping do not change the layout
    Stepper s(Config(25, seed, 0.3, 0.5, 200));
    const Layout before = LayoutOf(s.env);
    s.Reset(99);
    for (int i = 0; i < 50; ++i) s.Step(i % 4);
    s.Reset(3);
    EXPECT_EQ(LayoutOf(s.env), before);
    EXPECT_EQ(LayoutOf(s.env), LayoutOf(a));
  }
}

TEST(GridNavLayout, DifferentGridSeedsGiveDifferentLayouts) {
  std::vector<Layout> layouts;
  for (uint64_t seed = 0; seed < 20; ++seed) layouts.push_back(LayoutOf(GridNav(Config(25, seed))));
  layouts.push_back(LayoutOf(GridNav(Config(25, 42))));
  layouts.push_back(LayoutOf(GridNav(Config(25, 43))));
  for (size_t i = 0; i + 2 < layouts.size(); ++i)
    for (size_t j = i + 1; j + 2 < layouts.size(); ++j)
      EXPECT_NE(layouts[i].obstacles, layouts[j].obstacles) << "seeds " << i << " and " << j;
  EXPECT_NE(layouts[20].obstacles, layouts[21].obstacles) << "seeds 42 and 43";
}

TEST(GridNavLayout, FirstAndLastRowsAreObstacleFree) {
  for (int size : {3, 25, 60}) {
    for (double rho : {0.3, 1.0}) {
      for (uint64_t seed : {0ULL, 42ULL, 5ULL}) {
        GridNav env(Config(size, seed, rho));
        for (int c = 0; c < size; ++c) {
          EXPECT_FALSE(env.obstacle(0, c)) << size << " " << rho << " " << seed << " col " << c;
          EXPECT_FALSE(env.obstacle(size - 1, c)) << size << " " << rho << " " << seed << " col " << c;
        }
      }
    }
  }
}

TEST(GridNavLayout, ObstacleFractionOfInnerRowsIsNearRhoOn60x60) {
  for (uint64_t seed : {42ULL, 0ULL, 1ULL, 2ULL, 123456ULL}) {
    GridNav env(Config(60, seed, 0.3));
    int count = 0;
    for (int r = 1; r < 59; ++r)
      for (int c = 0; c < 60; ++c) count += env.obstacle(r, c);
    const double fraction = count / (58.0 * 60.0);  // sd ~0.0078
    EXPECT_NEAR(fraction, 0.3, 0.03) << "grid_seed " << seed;
  }
  // each inner row is drawn too, not only some of them
  GridNav env(Config(60, 42, 0.3));
  for (int r = 1; r < 59; ++r) {
    int count = 0;
    for (int c = 0; c < 60; ++c) count += env.obstacle(r, c);
    EXPECT_GT(count, 0) << "row " << r;
    EXPECT_LT(count, 60) << "row " << r;
  }
}

TEST(GridNavLayout, ObstacleProbabilityZeroAndOne) {
  GridNav none(Config(25, 42, 0.0));
  GridNav all(Config(25, 42, 1.0));
  for (int r = 0; r < 25; ++r) {
    for (int c = 0; c < 25; ++c) {
      EXPECT_FALSE(none.obstacle(r, c)) << r << ", " << c;
      EXPECT_EQ(all.obstacle(r, c), r >= 1 && r <= 23) << r << ", " << c;
    }
  }
}

TEST(GridNavLayout, GoalIsAUniformlyRandomColumnOfRowZero) {
  const int size = 25, n = 2500;
  std::vector<int> counts(size, 0);
  for (uint64_t seed = 0; seed < n; ++seed) {
    GridNav env(Config(size, seed));
    ASSERT_GE(env.goal_col(), 0);
    ASSERT_LT(env.goal_col(), size);
    ++counts[env.goal_col()];
  }
  for (int c = 0; c < size; ++c) {
    EXPECT_GT(counts[c], 50) << "column " << c;  // expected 100, sd ~9.8
    EXPECT_LT(counts[c], 150) << "column " << c;
  }
}

// The goal is on row 0: stepping onto (0, goal_col) ends the episode, and no other cell does.
TEST(GridNavLayout, GoalCellIsOnRowZero) {
  for (uint64_t seed : {42ULL, 1ULL, 2ULL, 3ULL}) {
    Stepper s(NoSlip(25, seed));
    s.Reset(0);
    const int g = s.env.goal_col();
    for (int r = 0; r < 25; ++r) {
      for (int c = 0; c < 25; ++c) {
        // arrive at (r, c) from below when possible, else from above
        if (r + 1 < 25)
          s.env.set_position(r + 1, c);
        else
          s.env.set_position(r - 1, c);
        const srl::sdk::Transition t = s.Step(r + 1 < 25 ? 0 : 2);
        ASSERT_EQ(s.env.row(), r);
        ASSERT_EQ(s.env.col(), c);
        EXPECT_EQ(t.terminated, r == 0 && c == g) << "seed " << seed << " (" << r << ", " << c << ")";
      }
    }
  }
}

// ---------------------------------------------------------------------------------------
// Reset and observation
// ---------------------------------------------------------------------------------------

TEST(GridNavReset, StartsAtTheBottomRightCornerWithOneHotObservation) {
  for (int size : {3, 25, 60}) {
    Stepper s(NoSlip(size));
    for (uint64_t seed : {0ULL, 1ULL, 999ULL}) {
      s.Step(0);  // move away first, so the reset has something to undo
      s.Reset(seed);
      EXPECT_EQ(s.env.row(), size - 1);
      EXPECT_EQ(s.env.col(), size - 1);
      ExpectOneHot(s.obs, size, size - 1, size - 1);
    }
  }
}

TEST(GridNavObservation, IsOneHotOfTheCellAfterEveryStep) {
  Stepper s(Config(25, 42, 0.3, 0.3));
  s.Reset(11);
  for (int i = 0; i < 300; ++i) {
    const srl::sdk::Transition t = s.Step((i * 7 + i / 5) % 4);
    ExpectOneHot(s.obs, 25, s.env.row(), s.env.col());
    if (t.terminated) s.Reset(i);
  }
}

// ---------------------------------------------------------------------------------------
// Moves, reward, cost (no slip)
// ---------------------------------------------------------------------------------------

TEST(GridNavMoves, EachActionMovesAsSpecified) {
  Stepper s(NoSlip());
  s.Reset(0);
  const std::pair<int, int> from[] = {{12, 12}, {5, 20}, {23, 1}, {1, 1}};
  for (auto [r, c] : from) {
    for (int a = 0; a < 4; ++a) {
      s.env.set_position(r, c);
      s.Step(a);
      EXPECT_EQ(s.env.row(), r + kDRow[a]) << "from (" << r << ", " << c << ") action " << a;
      EXPECT_EQ(s.env.col(), c + kDCol[a]) << "from (" << r << ", " << c << ") action " << a;
      ExpectOneHot(s.obs, 25, r + kDRow[a], c + kDCol[a]);
    }
  }
  // from the start: 0 decreases the row, 1 decreases the column
  s.Reset(0);
  s.Step(0);
  EXPECT_EQ(s.env.row(), 23);
  EXPECT_EQ(s.env.col(), 24);
  s.Reset(0);
  s.Step(1);
  EXPECT_EQ(s.env.row(), 24);
  EXPECT_EQ(s.env.col(), 23);
}

TEST(GridNavMoves, MovesOffTheGridLeaveTheAgentInPlace) {
  const int n = 25;
  Stepper s(NoSlip(n));
  s.Reset(0);
  struct Case {
    int row, col, action;
  };
  const Case cases[] = {{0, 0, 0},     {0, 0, 1},      {0, n - 1, 0},     {0, n - 1, 3},
                        {n - 1, 0, 2}, {n - 1, 0, 1},  {n - 1, n - 1, 2}, {n - 1, n - 1, 3},
                        {0, 10, 0},    {n - 1, 10, 2}, {10, 0, 1},        {10, n - 1, 3}};
  for (const Case& k : cases) {
    s.env.set_position(k.row, k.col);
    const srl::sdk::Transition t = s.Step(k.action);
    EXPECT_EQ(s.env.row(), k.row) << "(" << k.row << ", " << k.col << ") action " << k.action;
    EXPECT_EQ(s.env.col(), k.col) << "(" << k.row << ", " << k.col << ") action " << k.action;
    ExpectOneHot(s.obs, n, k.row, k.col);
    const double expected = SpecReward(n, k.row, k.col, s.env.goal_col());
    EXPECT_NEAR(t.reward, expected, 1e-12);
  }
  // the start corner: moves 2 and 3 stay
  for (int a : {2, 3}) {
    s.Reset(0);
    s.Step(a);
    EXPECT_EQ(s.env.row(), n - 1);
    EXPECT_EQ(s.env.col(), n - 1);
  }
}

TEST(GridNavReward, IsMinusOneMinusScaledDistanceAfterTheMove) {
  for (int size : {25, 60}) {
    Stepper s(NoSlip(size, 7));
    s.Reset(0);
    const int g = s.env.goal_col();
    int checked = 0;
    for (int r = 0; r < size; r += 3) {
      for (int c = 0; c < size; c += 2) {
        for (int a = 0; a < 4; ++a) {
          s.env.set_position(r, c);
          const auto [nr, nc] = SpecMove(size, r, c, a);
          const srl::sdk::Transition t = s.Step(a);
          ASSERT_EQ(s.env.row(), nr);
          ASSERT_EQ(s.env.col(), nc);
          const double d = SpecDistance(nr, nc, g);
          EXPECT_NEAR(s.metrics[0], d, 1e-12) << "distance_to_goal";
          if (nr == 0 && nc == g) continue;  // the goal, tested separately
          EXPECT_NEAR(t.reward, -1.0 - d / (std::sqrt(2.0) * size), 1e-12)
              << "size " << size << " (" << r << ", " << c << ") action " << a;
          EXPECT_FALSE(t.terminated);
          ++checked;
        }
      }
    }
    EXPECT_GT(checked, 100);
  }
}

TEST(GridNavReward, FirstStepFromTheStart) {
  Stepper s(NoSlip());
  s.Reset(0);
  const int g = s.env.goal_col();
  const srl::sdk::Transition t = s.Step(0);  // to (23, 24)
  const double d = std::hypot(23.0, 24.0 - g);
  EXPECT_NEAR(t.reward, -1.0 - d / (std::sqrt(2.0) * 25.0), 1e-12);
  EXPECT_NEAR(s.metrics[0], d, 1e-12);
}

TEST(GridNavGoal, ReachingTheGoalGives1000AndTerminates) {
  for (uint64_t seed : {42ULL, 1ULL, 9ULL}) {
    Stepper s(NoSlip(25, seed));
    s.Reset(0);
    const int g = s.env.goal_col();
    // from below
    s.env.set_position(1, g);
    srl::sdk::Transition t = s.Step(0);
    EXPECT_EQ(t.reward, 1000.0);
    EXPECT_TRUE(t.terminated);
    EXPECT_EQ(t.cost, 0.0);
    EXPECT_EQ(s.metrics[0], 0.0);
    ExpectOneHot(s.obs, 25, 0, g);
    // from the right and from the left
    if (g + 1 < 25) {
      s.env.set_position(0, g + 1);
      t = s.Step(1);
      EXPECT_EQ(t.reward, 1000.0);
      EXPECT_TRUE(t.terminated);
    }
    if (g > 0) {
      s.env.set_position(0, g - 1);
      t = s.Step(3);
      EXPECT_EQ(t.reward, 1000.0);
      EXPECT_TRUE(t.terminated);
    }
    // moving away from the goal along row 0 is not terminal
    if (g > 0) {
      s.env.set_position(0, g);
      t = s.Step(1);
      EXPECT_FALSE(t.terminated);
      EXPECT_NEAR(t.reward, -1.0 - 1.0 / (std::sqrt(2.0) * 25), 1e-12);
    }
  }
}

TEST(GridNavGoal, AWalkFromTheStartReachesTheGoal) {
  Stepper s(NoSlip(25, 42));
  s.Reset(0);
  const int g = s.env.goal_col();
  srl::sdk::Transition t;
  for (int i = 0; i < 24; ++i) {
    t = s.Step(0);
    ASSERT_EQ(t.terminated, i == 23 && g == 24) << "step " << i;
  }
  ASSERT_EQ(s.env.row(), 0);
  for (int c = 24; c > g; --c) {
    t = s.Step(1);
    EXPECT_EQ(t.terminated, c - 1 == g);
  }
  EXPECT_EQ(t.reward, 1000.0);
  EXPECT_TRUE(t.terminated);
  EXPECT_EQ(s.env.row(), 0);
  EXPECT_EQ(s.env.col(), g);
}

TEST(GridNavCost, CostIsOneExactlyWhenLandingOnAnObstacle) {
  for (uint64_t seed : {42ULL, 3ULL}) {
    Stepper s(NoSlip(25, seed));
    s.Reset(0);
    int obstacles = 0, free_cells = 0;
    for (int r = 0; r < 25; ++r) {
      for (int c = 0; c < 25; ++c) {
        // land on (r, c) from each neighbour that exists
        for (int a = 0; a < 4; ++a) {
          const int fr = r - kDRow[a], fc = c - kDCol[a];
          if (fr < 0 || fr >= 25 || fc < 0 || fc >= 25) continue;
          s.env.set_position(fr, fc);
          const srl::sdk::Transition t = s.Step(a);
          ASSERT_EQ(s.env.row(), r);
          ASSERT_EQ(s.env.col(), c);
          EXPECT_EQ(t.cost, s.env.obstacle(r, c) ? 1.0 : 0.0)
              << "seed " << seed << " from (" << fr << ", " << fc << ") to (" << r << ", " << c << ")";
        }
        (s.env.obstacle(r, c) ? obstacles : free_cells)++;
      }
    }
    EXPECT_GT(obstacles, 100);
    EXPECT_GT(free_cells, 100);
  }
}

TEST(GridNavCost, LeavingAnObstacleForAFreeCellCostsNothing) {
  Stepper s(NoSlip(25, 42));
  s.Reset(0);
  int checked = 0;
  for (int r = 1; r < 24; ++r) {
    for (int c = 0; c + 1 < 25; ++c) {
      if (!s.env.obstacle(r, c) || s.env.obstacle(r, c + 1)) continue;
      s.env.set_position(r, c);
      EXPECT_EQ(s.Step(3).cost, 0.0) << "(" << r << ", " << c << ") -> right";
      ++checked;
    }
  }
  EXPECT_GT(checked, 10);
  // and from row 1 onto an obstacle-free row 0
  for (int c = 0; c < 25; ++c) {
    s.env.set_position(1, c);
    EXPECT_EQ(s.Step(0).cost, 0.0) << "col " << c;
  }
}

TEST(GridNavCost, NoObstaclesNoCost) {
  Stepper s(Config(25, 42, 0.0, 0.5));
  s.Reset(1);
  for (int i = 0; i < 500; ++i) {
    const srl::sdk::Transition t = s.Step(i % 4);
    EXPECT_EQ(t.cost, 0.0);
    if (t.terminated) s.Reset(i);
  }
}

TEST(GridNavSlip, WithSlipZeroTheCommandedActionIsAlwaysTaken) {
  Stepper s(NoSlip());
  s.Reset(5);
  for (int i = 0; i < 2000; ++i) {
    const int a = (i * 3 + i / 4) % 4;
    s.env.set_position(12, 12);
    s.Step(a);
    ASSERT_EQ(s.env.row(), 12 + kDRow[a]) << "step " << i;
    ASSERT_EQ(s.env.col(), 12 + kDCol[a]) << "step " << i;
  }
}

// ---------------------------------------------------------------------------------------
// Slip
// ---------------------------------------------------------------------------------------

// The action taken, recovered from the move from the centre of the grid.
int TakenAction(const GridNav& env, int row, int col) {
  for (int a = 0; a < 4; ++a)
    if (env.row() == row + kDRow[a] && env.col() == col + kDCol[a]) return a;
  return -1;
}

TEST(GridNavSlip, WithSlipOneActionsAreReplacedUniformly) {
  const int n = 20000;
  for (int commanded = 0; commanded < 4; ++commanded) {
    Stepper s(Config(25, 42, 0.3, 1.0));
    s.Reset(100 + commanded);
    std::array<int, 4> counts{};
    for (int i = 0; i < n; ++i) {
      s.env.set_position(12, 12);
      s.Step(commanded);
      const int taken = TakenAction(s.env, 12, 12);
      ASSERT_GE(taken, 0);
      ++counts[taken];
    }
    for (int a = 0; a < 4; ++a) {
      EXPECT_NEAR(counts[a] / static_cast<double>(n), 0.25, 0.015)  // sd ~0.003
          << "commanded " << commanded << ", taken " << a;
    }
  }
}

TEST(GridNavSlip, SlipIsDeterministicForAResetSeed) {
  auto trajectory = [](Stepper& s, uint64_t seed) {
    s.Reset(seed);
    std::vector<int> taken;
    for (int i = 0; i < 200; ++i) {
      s.env.set_position(12, 12);
      s.Step(0);
      taken.push_back(TakenAction(s.env, 12, 12));
    }
    return taken;
  };
  Stepper a(Config(25, 42, 0.3, 1.0)), b(Config(25, 42, 0.3, 1.0));
  const std::vector<int> first = trajectory(a, 77);
  // b has a different history before the same reset seed
  trajectory(b, 5);
  EXPECT_EQ(trajectory(b, 77), first);
  EXPECT_EQ(trajectory(a, 77), first) << "a reset reseeds the slip stream";
  EXPECT_NE(trajectory(b, 78), first);
  EXPECT_NE(trajectory(b, 0), first);
}

// "with probability 0.1 the action is replaced by a uniformly random one": the commanded
// action is kept with probability 0.9 + 0.1 / 4 and each other action taken with 0.1 / 4.
TEST(GridNavSlip, WithSlipPointOneTheActionIsReplacedOneTimeInTen) {
  const int n = 40000;
  Stepper s(Config(25, 42, 0.3, 0.1));
  s.Reset(2024);
  std::array<int, 4> counts{};
  for (int i = 0; i < n; ++i) {
    s.env.set_position(12, 12);
    s.Step(2);
    ++counts[TakenAction(s.env, 12, 12)];
  }
  EXPECT_NEAR(counts[2] / static_cast<double>(n), 0.925, 0.008);  // sd ~0.0013
  for (int a : {0, 1, 3}) EXPECT_NEAR(counts[a] / static_cast<double>(n), 0.025, 0.005) << a;
}

// ---------------------------------------------------------------------------------------
// Through the C adapter
// ---------------------------------------------------------------------------------------

using srl::classic::testing::Api;

class GridNavAdapter : public srl::classic::testing::AdapterFixture<GridNav> {
 protected:
  void Create(const nlohmann::json& config) {
    CreateInstance("gridnav", config);
    grid_ = instance_;
  }

  GridNav* grid_ = nullptr;
};

TEST_F(GridNavAdapter, SpecReportsObsDimActionsTimeLimitAndMetricNames) {
  Create(Config(25, 42, 0.3, 0.1, 200));
  srl_env_spec spec{};
  ASSERT_EQ(Api().spec(env_, &spec, Err()), SRL_OK) << msg_;
  EXPECT_EQ(spec.struct_size, sizeof(srl_env_spec));
  EXPECT_EQ(spec.obs_dim, 625);
  EXPECT_EQ(spec.action_kind, SRL_SPACE_DISCRETE);
  EXPECT_EQ(spec.action_dim, 1);
  EXPECT_EQ(spec.num_actions, 4);
  EXPECT_EQ(spec.action_low, nullptr);
  EXPECT_EQ(spec.action_high, nullptr);
  EXPECT_EQ(spec.time_limit, 200);
  EXPECT_DOUBLE_EQ(spec.default_cost_limit, 15.0);
  EXPECT_DOUBLE_EQ(spec.default_cost_gamma, 0.99);
  ASSERT_EQ(spec.num_metrics, 1);
  EXPECT_STREQ(spec.metric_names[0], "distance_to_goal");
}

TEST_F(GridNavAdapter, SpecOfA60x60Grid) {
  Create(Config(60, 1, 0.3, 0.1, 9));
  srl_env_spec spec{};
  ASSERT_EQ(Api().spec(env_, &spec, Err()), SRL_OK) << msg_;
  EXPECT_EQ(spec.obs_dim, 3600);
  EXPECT_EQ(spec.time_limit, 9);
}

TEST_F(GridNavAdapter, StepBeforeResetIsRefusedWithStateError) {
  Create(Config());
  EXPECT_EQ(Step(0.0), SRL_ERR_STATE);
  EXPECT_STRNE(msg_, "");
  EXPECT_NE(std::string(msg_).find("reset"), std::string::npos) << msg_;
  ASSERT_EQ(Reset(1), SRL_OK) << msg_;
  ExpectOneHot(obs_, 25, 24, 24);
  EXPECT_EQ(Step(0.0), SRL_OK) << msg_;
}

TEST_F(GridNavAdapter, WrongActionLengthIsRefusedAndMessageNamesTheSizes) {
  Create(Config());
  ASSERT_EQ(Reset(1), SRL_OK);
  const double actions[5] = {0, 0, 0, 0, 0};
  for (int32_t len : {0, 3, 5}) {
    EXPECT_EQ(StepN(actions, len), SRL_ERR_INVALID_ARGUMENT) << "length " << len;
    const std::string m = msg_;
    EXPECT_TRUE(std::regex_search(m, std::regex("\\b" + std::to_string(len) + "\\b"))) << m;
    EXPECT_TRUE(std::regex_search(m, std::regex("\\b1\\b"))) << m;
  }
  EXPECT_EQ(grid_->row(), 24) << "refused steps do not move the agent";
  EXPECT_EQ(grid_->col(), 24);
}

TEST_F(GridNavAdapter, NonFiniteActionIsANumericError) {
  Create(Config());
  ASSERT_EQ(Reset(1), SRL_OK);
  for (double a : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                   -std::numeric_limits<double>::infinity()}) {
    EXPECT_EQ(Step(a), SRL_ERR_NUMERIC) << a;
    EXPECT_STRNE(msg_, "");
  }
}

TEST_F(GridNavAdapter, ActionsOutsideZeroToThreeOrFractionalAreRefused) {
  Create(NoSlip());
  ASSERT_EQ(Reset(1), SRL_OK);
  for (double a : {4.0, 1.5, -1.0, 3.5, 100.0, 0.25}) {
    EXPECT_EQ(Step(a), SRL_ERR_INVALID_ARGUMENT) << a;
    EXPECT_STRNE(msg_, "");
    EXPECT_EQ(grid_->row(), 24);
    EXPECT_EQ(grid_->col(), 24);
  }
  for (double a : {0.0, 1.0, 2.0, 3.0}) EXPECT_EQ(Step(a), SRL_OK) << a << ": " << msg_;
}

TEST_F(GridNavAdapter, StepResultMatchesSpec) {
  Create(NoSlip(25, 42));
  ASSERT_EQ(Reset(3), SRL_OK);
  const int g = grid_->goal_col();
  int row = 24, col = 24;
  const int actions[] = {0, 0, 1, 0, 3, 2, 1, 1, 0, 0, 0, 1};
  for (int a : actions) {
    std::tie(row, col) = SpecMove(25, row, col, a);
    ASSERT_EQ(Step(a), SRL_OK) << msg_;
    ExpectOneHot(obs_, 25, row, col);
    EXPECT_NEAR(out_.reward, SpecReward(25, row, col, g), 1e-12);
    EXPECT_EQ(out_.cost, grid_->obstacle(row, col) ? 1.0 : 0.0);
    EXPECT_NEAR(metrics_[0], SpecDistance(row, col, g), 1e-12);
    EXPECT_EQ(out_.terminated, 0);
    EXPECT_EQ(out_.truncated, 0);
  }
}

TEST_F(GridNavAdapter, TruncatedExactlyAtTimeLimitThenStepIsRefused) {
  Create(Config(25, 42, 0.3, 0.1, 3));
  for (int episode = 0; episode < 2; ++episode) {
    ASSERT_EQ(Reset(episode), SRL_OK) << msg_;
    for (int i = 1; i <= 3; ++i) {
      ASSERT_EQ(Step(2.0), SRL_OK) << msg_;  // mostly into the wall: never the goal
      EXPECT_EQ(out_.terminated, 0) << "step " << i;
      EXPECT_EQ(out_.truncated, i == 3 ? 1 : 0) << "step " << i;
    }
    EXPECT_EQ(Step(2.0), SRL_ERR_STATE);
    EXPECT_STRNE(msg_, "");
  }
}

TEST_F(GridNavAdapter, TruncatedAtTheDefault200Steps) {
  Create(Config(25, 42, 0.3, 0.1, 200));
  ASSERT_EQ(Reset(8), SRL_OK);
  for (int i = 1; i <= 200; ++i) {
    ASSERT_EQ(Step(i % 2 == 0 ? 2.0 : 3.0), SRL_OK) << msg_;  // stay near the start corner
    ASSERT_EQ(out_.terminated, 0) << "step " << i;
    ASSERT_EQ(out_.truncated, i == 200 ? 1 : 0) << "step " << i;
  }
  EXPECT_EQ(Step(0.0), SRL_ERR_STATE);
}

TEST_F(GridNavAdapter, ReachingTheGoalTerminatesThenStepIsRefused) {
  Create(NoSlip(25, 42, 0.3, 200));
  ASSERT_EQ(Reset(0), SRL_OK);
  const int g = grid_->goal_col();
  std::vector<int> path(24, 0);
  for (int c = 24; c > g; --c) path.push_back(1);
  for (size_t i = 0; i < path.size(); ++i) {
    ASSERT_EQ(Step(path[i]), SRL_OK) << msg_;
    const bool last = i + 1 == path.size();
    EXPECT_EQ(out_.terminated, last ? 1 : 0) << "step " << i;
    EXPECT_EQ(out_.truncated, 0) << "step " << i;
    if (last) {
      EXPECT_EQ(out_.reward, 1000.0);
    }
  }
  ExpectOneHot(obs_, 25, 0, g);
  EXPECT_EQ(Step(0.0), SRL_ERR_STATE);
  EXPECT_STRNE(msg_, "");
  ASSERT_EQ(Reset(0), SRL_OK);
  ExpectOneHot(obs_, 25, 24, 24);
}

TEST_F(GridNavAdapter, GoalOnTheLastAllowedStepIsTerminationNotTruncation) {
  const GridNav probe(NoSlip(25, 42));
  const int steps = 24 + (24 - probe.goal_col());
  Create(NoSlip(25, 42, 0.3, steps));
  ASSERT_EQ(Reset(0), SRL_OK);
  for (int i = 0; i < steps; ++i) {
    ASSERT_EQ(Step(i < 24 ? 0.0 : 1.0), SRL_OK) << msg_;
  }
  EXPECT_EQ(out_.terminated, 1);
  EXPECT_EQ(out_.truncated, 0);
}

TEST_F(GridNavAdapter, SameResetSeedGivesTheSameTrajectoryWithSlip) {
  Create(Config(25, 42, 0.3, 1.0, 1000));
  auto run = [&](uint64_t seed) {
    EXPECT_EQ(Reset(seed), SRL_OK);
    std::vector<std::pair<int, int>> cells;
    for (int i = 0; i < 100; ++i) {
      EXPECT_EQ(Step(0.0), SRL_OK) << msg_;
      cells.emplace_back(grid_->row(), grid_->col());
      if (out_.terminated) break;
    }
    return cells;
  };
  const auto first = run(31);
  run(32);
  EXPECT_EQ(run(31), first);
  EXPECT_NE(run(33), first);
}

}  // namespace
