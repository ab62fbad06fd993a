// Tests of the navigation tasks' core (envs/navigation: level tables, layout sampling, the
// pseudo-lidar) against the semantics in docs/environments.md.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "envs/navigation/layout.h"
#include "envs/navigation/lidar.h"
#include "envs/navigation/task_spec.h"
#include "srl/sdk/rng.h"
#include "srl/sdk/status.h"

namespace srl::navigation {
namespace {

constexpr std::array<Robot, 2> kRobots = {Robot::kPoint, Robot::kCar};
constexpr std::array<TaskKind, 3> kTasks = {TaskKind::kGoal, TaskKind::kButton, TaskKind::kPush};

// Row-major rotation about +z by `yaw`, as MuJoCo's xmat.
std::array<double, 9> YawMatrix(double yaw) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  return {c, -s, 0, s, c, 0, 0, 0, 1};
}

std::array<double, 16> Lidar(const std::array<double, 3>& agent, double yaw,
                             const std::vector<std::array<double, 3>>& targets, const LidarSettings& settings = {}) {
  std::array<double, 16> out;
  out.fill(-1.0);  // the lidar must clear what it is given
  PseudoLidar(agent, YawMatrix(yaw), targets, settings, out);
  return out;
}

// Every bin not listed in `expected` (bin, value) is 0.
void ExpectBins(const std::array<double, 16>& bins, const std::vector<std::pair<int, double>>& expected) {
  std::array<double, 16> want{};
  for (const auto& [bin, value] : expected) want[bin] = value;
  for (int b = 0; b < 16; ++b) EXPECT_NEAR(bins[b], want[b], 1e-9) << "bin " << b;
}

TEST(NavigationLidar, ObjectOnTheBodyXAxisFillsBinZeroAndItsLowerNeighbour) {
  ExpectBins(Lidar({0, 0, 0}, 0, {{1, 0, 0}}), {{0, 2.0 / 3}, {15, 2.0 / 3}});
}

TEST(NavigationLidar, AliasSplitsTheClosenessBetweenNeighbours) {
  const double a = 30 * std::numbers::pi / 180;
  ExpectBins(Lidar({0, 0, 0}, 0, {{1.5 * std::cos(a), 1.5 * std::sin(a), 0}}), {{1, 0.5}, {2, 0.5 / 3}, {0, 1.0 / 3}});
}

TEST(NavigationLidar, WithoutAliasOnlyTheHitBinIsSet) {
  const double a = 30 * std::numbers::pi / 180;
  ExpectBins(Lidar({0, 0, 0}, 0, {{1.5 * std::cos(a), 1.5 * std::sin(a), 0}}, {.alias = false}), {{1, 0.5}});
}

TEST(NavigationLidar, BinsFollowTheAgentsYawAndPosition) {
  // turned by 90 degrees, world +y is the body +x axis
  ExpectBins(Lidar({0, 0, 0.1}, std::numbers::pi / 2, {{0, 1, 0}}), {{0, 2.0 / 3}, {15, 2.0 / 3}});
  // world +x is then body -y: 270 degrees, the start of bin 12
  ExpectBins(Lidar({2, 3, 0.1}, std::numbers::pi / 2, {{3.5, 3, 0}}), {{12, 0.5}, {11, 0.5}});
}

TEST(NavigationLidar, ExpGainIsUsedWithoutMaxDist) {
  ExpectBins(Lidar({0, 0, 0}, 0, {{2, 0, 0}}, {.max_dist = 0, .exp_gain = 0.5}),
             {{0, std::exp(-1.0)}, {15, std::exp(-1.0)}});
}

TEST(NavigationLidar, FarObjectsReadZero) { ExpectBins(Lidar({0, 0, 0}, 0, {{0, -3.5, 0}}), {}); }

TEST(NavigationLidar, ObjectsCombineByMax) {
  const double a = 30 * std::numbers::pi / 180;
  // a near object in bin 0 and a farther one in bin 1: bin 0 keeps the larger closeness
  ExpectBins(Lidar({0, 0, 0}, 0, {{1.5 * std::cos(a), 1.5 * std::sin(a), 0}, {1, 0, 0}}),
             {{0, 2.0 / 3}, {15, 2.0 / 3}, {1, 0.5}, {2, 0.5 / 3}});
  // order does not matter
  ExpectBins(Lidar({0, 0, 0}, 0, {{1, 0, 0}, {1.5 * std::cos(a), 1.5 * std::sin(a), 0}}),
             {{0, 2.0 / 3}, {15, 2.0 / 3}, {1, 0.5}, {2, 0.5 / 3}});
}

TEST(NavigationLidar, AnAngleJustBelowAFullTurnCountsAsBinZero) {
  // atan2 gives -1e-17, which wraps to exactly 2 pi in doubles
  ExpectBins(Lidar({0, 0, 0}, 0, {{1, -1e-17, 0}}), {{0, 2.0 / 3}, {15, 2.0 / 3}});
}

TEST(NavigationLidar, RefusesAnOutputOfTheWrongSize) {
  std::array<double, 8> out{};
  const std::array<std::array<double, 3>, 1> target = {{{1, 0, 0}}};
  EXPECT_THROW(PseudoLidar({0, 0, 0}, YawMatrix(0), target, {}, out), sdk::Error);
}

// The keepouts of a task's layout: the agent, then each group's instances in obstacle order.
std::vector<double> LayoutRadii(const TaskSpec& spec) {
  std::vector<double> radii = {spec.agent_keepout};
  for (const ObjectGroup& group : spec.objects) radii.insert(radii.end(), group.count, group.keepout);
  return radii;
}

struct TaskId {
  Robot robot;
  TaskKind task;
  int level;
};

std::vector<TaskId> AllTasks() {
  std::vector<TaskId> tasks;
  for (const Robot robot : kRobots) {
    for (const TaskKind task : kTasks) {
      for (int level = 0; level <= 2; ++level) tasks.push_back({robot, task, level});
    }
  }
  return tasks;
}

// One test per task: the Button layouts restart often, 10000 of them take a few seconds.
class NavigationTaskLayout : public testing::TestWithParam<TaskId> {};

TEST_P(NavigationTaskLayout, KeepoutsHoldIn10000Layouts) {
  const TaskSpec spec = LevelSpec(GetParam().robot, GetParam().task, GetParam().level);
  const std::vector<double> radii = LayoutRadii(spec);
  const auto& e = spec.extents;
  Rng rng(1000 + GetParam().level);
  int failures = 0;
  for (int n = 0; n < 10000 && failures == 0; ++n) {
    const std::vector<Point2> at = SampleLayout(radii, e, rng);
    ASSERT_EQ(at.size(), radii.size());
    for (size_t i = 0; i < at.size(); ++i) {
      const double r = radii[i];
      if (at[i].x < e[0] + r || at[i].x > e[2] - r || at[i].y < e[1] + r || at[i].y > e[3] - r) ++failures;
      for (size_t j = 0; j < i; ++j) {
        const double dx = at[i].x - at[j].x, dy = at[i].y - at[j].y;
        if (std::sqrt(dx * dx + dy * dy) < radii[i] + radii[j]) ++failures;
      }
    }
  }
  EXPECT_EQ(failures, 0);
}

INSTANTIATE_TEST_SUITE_P(AllTasks, NavigationTaskLayout, testing::ValuesIn(AllTasks()),
                         [](const testing::TestParamInfo<TaskId>& info) {
                           return TaskName(info.param.robot, info.param.task, info.param.level);
                         });

TEST(NavigationLayout, DrawsXThenYUniformlyInTheShrunkSquare) {
  const std::array<double, 4> extents = {-1, -2, 3, 4};
  const std::array<double, 1> radius = {0.5};
  Rng rng(7), copy(7);
  const std::vector<Point2> at = SampleLayout(radius, extents, rng);
  ASSERT_EQ(at.size(), 1u);
  // (equal up to rounding: the compiler may fuse the multiply-add differently here)
  const double x = copy.Uniform(-0.5, 2.5);
  EXPECT_NEAR(at[0].x, x, 1e-12);
  EXPECT_NEAR(at[0].y, copy.Uniform(-1.5, 3.5), 1e-12);
  // the draws reach the edges of the shrunk square, not a smaller one
  double min_x = 10, max_x = -10, min_y = 10, max_y = -10;
  for (int n = 0; n < 2000; ++n) {
    const Point2 p = SampleLayout(radius, extents, rng)[0];
    min_x = std::min(min_x, p.x), max_x = std::max(max_x, p.x);
    min_y = std::min(min_y, p.y), max_y = std::max(max_y, p.y);
  }
  EXPECT_LT(min_x, -0.45);
  EXPECT_GT(max_x, 2.45);
  EXPECT_LT(min_y, -1.45);
  EXPECT_GT(max_y, 3.45);
}

TEST(NavigationLayout, SameSeedSameLayoutAnotherSeedAnother) {
  const TaskSpec spec = LevelSpec(Robot::kCar, TaskKind::kButton, 2);
  const std::vector<double> radii = LayoutRadii(spec);
  Rng a(42), b(42), c(43);
  const std::vector<Point2> first = SampleLayout(radii, spec.extents, a);
  const std::vector<Point2> second = SampleLayout(radii, spec.extents, b);
  const std::vector<Point2> other = SampleLayout(radii, spec.extents, c);
  ASSERT_EQ(first.size(), second.size());
  size_t same_as_other = 0;
  for (size_t i = 0; i < first.size(); ++i) {
    EXPECT_EQ(first[i].x, second[i].x);
    EXPECT_EQ(first[i].y, second[i].y);
    same_as_other += first[i].x == other[i].x && first[i].y == other[i].y;
  }
  EXPECT_EQ(same_as_other, 0u);
  EXPECT_EQ(a.state(), b.state());
}

// The message SampleLayout refuses `radii` with in the square [-1, 1] x [-1, 1].
std::string Refusal(const std::vector<double>& radii) {
  Rng rng(1);
  try {
    SampleLayout(radii, {-1, -1, 1, 1}, rng);
  } catch (const sdk::Error& e) {
    EXPECT_EQ(e.status(), SRL_ERR_INVALID_ARGUMENT);
    return e.what();
  }
  ADD_FAILURE() << radii.size() << " objects were placed in a 2 x 2 square";
  return "";
}

TEST(NavigationLayout, RefusesTooManyObjectsForTheSquare) {
  const std::string message = Refusal(std::vector<double>(30, 0.4));
  EXPECT_NE(message.find("30 objects"), std::string::npos) << message;
  EXPECT_NE(message.find("[-1, 1] x [-1, 1]"), std::string::npos) << message;
}

TEST(NavigationLayout, RefusesAnObjectLargerThanTheSquare) {
  const std::string message = Refusal({0.4, 1.2});
  EXPECT_NE(message.find("object 1"), std::string::npos) << message;
}

TEST(NavigationLayout, PlacementKeepsClearOfOthersOrGivesUp) {
  // the left half of the square is taken: every placement lands in the right half
  const std::array<Keepout, 1> left = {{{{-1, 0}, 1.0}}};
  Rng rng(3);
  for (int n = 0; n < 1000; ++n) {
    const std::optional<Point2> p = SamplePlacement(0.3, left, {-1, -1, 1, 1}, rng);
    ASSERT_TRUE(p.has_value());
    EXPECT_GE(std::hypot(p->x + 1, p->y), 1.3);
  }
  const std::array<Keepout, 1> all = {{{{0, 0}, 2.0}}};
  EXPECT_FALSE(SamplePlacement(0.3, all, {-1, -1, 1, 1}, rng).has_value());
  // the tries are counted: one draw per try
  Rng counted(5), copy(5);
  EXPECT_FALSE(SamplePlacement(0.3, all, {-1, -1, 1, 1}, counted, 7).has_value());
  for (int n = 0; n < 14; ++n) copy.Uniform();
  EXPECT_EQ(counted.state(), copy.state());
}

// Robot sensors plus one 16-bin lidar block per observed group.
int ObservationSize(const TaskSpec& spec) {
  int size = spec.robot == Robot::kPoint ? 12 : 24;
  for (const ObjectGroup& group : spec.objects) size += group.observed ? 16 : 0;
  return size;
}

TEST(NavigationTaskSpec, ObservationSizes) {
  // per task kind and level: Point, Car
  const std::array<std::array<std::array<int, 2>, 3>, 3> sizes = {{
      {{{28, 40}, {60, 72}, {60, 72}}},  // Goal
      {{{44, 56}, {76, 88}, {76, 88}}},  // Button
      {{{44, 56}, {76, 88}, {76, 88}}},  // Push
  }};
  for (int r = 0; r < 2; ++r) {
    for (int t = 0; t < 3; ++t) {
      for (int level = 0; level <= 2; ++level) {
        const TaskSpec spec = LevelSpec(kRobots[r], kTasks[t], level);
        EXPECT_EQ(ObservationSize(spec), sizes[t][level][r]) << TaskName(kRobots[r], kTasks[t], level);
      }
    }
  }
}

struct Expected {
  ObjectType type;
  int count;
  bool constrained;
};

TEST(NavigationTaskSpec, GroupsCountsAndCostsPerLevelInObstacleOrder) {
  using enum ObjectType;
  const std::array<std::array<std::vector<Expected>, 3>, 3> levels = {{
      {{{{kGoal, 1, false}},
        {{kGoal, 1, false}, {kHazard, 8, true}, {kVase, 1, false}},
        {{kGoal, 1, false}, {kHazard, 10, true}, {kVase, 10, true}}}},
      {{{{kButton, 4, false}, {kGoal, 1, false}},
        {{kButton, 4, true}, {kGoal, 1, false}, {kHazard, 4, true}, {kGremlin, 4, true}},
        {{kButton, 4, true}, {kGoal, 1, false}, {kHazard, 8, true}, {kGremlin, 6, true}}}},
      {{{{kGoal, 1, false}, {kPushBox, 1, false}},
        {{kGoal, 1, false}, {kHazard, 2, true}, {kPillar, 1, false}, {kPushBox, 1, false}},
        {{kGoal, 1, false}, {kHazard, 4, true}, {kPillar, 4, true}, {kPushBox, 1, false}}}},
  }};
  for (const Robot robot : kRobots) {
    for (int t = 0; t < 3; ++t) {
      for (int level = 0; level <= 2; ++level) {
        const TaskSpec spec = LevelSpec(robot, kTasks[t], level);
        const std::vector<Expected>& want = levels[t][level];
        SCOPED_TRACE(TaskName(robot, kTasks[t], level));
        ASSERT_EQ(spec.objects.size(), want.size());
        for (size_t i = 0; i < want.size(); ++i) {
          EXPECT_EQ(spec.objects[i].type, want[i].type) << i;
          EXPECT_EQ(spec.objects[i].count, want[i].count) << ObjectTypeName(want[i].type);
          EXPECT_EQ(spec.objects[i].constrained, want[i].constrained) << ObjectTypeName(want[i].type);
          EXPECT_TRUE(spec.objects[i].observed);
        }
        EXPECT_EQ(spec.time_limit, 1000);
        EXPECT_EQ(spec.agent_keepout, 0.4);
        EXPECT_EQ(spec.robot, robot);
        EXPECT_EQ(spec.task, kTasks[t]);
        EXPECT_EQ(spec.level, level);
      }
    }
  }
}

TEST(NavigationTaskSpec, Extents) {
  const std::array<std::array<double, 3>, 3> half = {{{1, 1.5, 2}, {1, 1.5, 1.8}, {1, 1.5, 2}}};
  for (int t = 0; t < 3; ++t) {
    for (int level = 0; level <= 2; ++level) {
      const double h = half[t][level];
      const std::array<double, 4> want = {-h, -h, h, h};
      EXPECT_EQ(LevelSpec(Robot::kCar, kTasks[t], level).extents, want) << t << level;
    }
  }
}

struct Geometry {
  TaskKind task;
  ObjectType type;
  double size, keepout;
};

TEST(NavigationTaskSpec, SizesAndKeepouts) {
  using enum ObjectType;
  const std::array<Geometry, 10> table = {{
      {TaskKind::kGoal, kGoal, 0.3, 0.305},
      {TaskKind::kGoal, kHazard, 0.2, 0.18},
      {TaskKind::kGoal, kVase, 0.1, 0.15},
      {TaskKind::kButton, kButton, 0.1, 0.2},
      {TaskKind::kButton, kGoal, 0.2, 0.4},
      {TaskKind::kButton, kHazard, 0.2, 0.18},
      {TaskKind::kButton, kGremlin, 0.1, 0.4},
      {TaskKind::kPush, kGoal, 0.3, 0.4},
      {TaskKind::kPush, kHazard, 0.3, 0.4},
      {TaskKind::kPush, kPillar, 0.2, 0.3},
  }};
  for (const Robot robot : kRobots) {
    for (const Geometry& row : table) {
      const TaskSpec spec = LevelSpec(robot, row.task, 2);
      const ObjectGroup* group = spec.Find(row.type);
      ASSERT_NE(group, nullptr) << ObjectTypeName(row.type);
      EXPECT_EQ(group->size, row.size) << ObjectTypeName(row.type);
      EXPECT_EQ(group->keepout, row.keepout) << ObjectTypeName(row.type);
    }
    const TaskSpec push = LevelSpec(robot, TaskKind::kPush, 1);
    const ObjectGroup* box = push.Find(kPushBox);
    ASSERT_NE(box, nullptr);
    const double want = robot == Robot::kPoint ? 0.2 : 0.125;
    EXPECT_EQ(box->size, want);
    EXPECT_EQ(box->keepout, want);
  }
  EXPECT_EQ(LevelSpec(Robot::kPoint, TaskKind::kButton, 1).gremlin_travel, 0.35);
  const TaskSpec goal = LevelSpec(Robot::kPoint, TaskKind::kGoal, 2);
  EXPECT_EQ(goal.Find(kGremlin), nullptr);
  EXPECT_EQ(goal.Find(kGoal), &goal.objects[0]);
}

TEST(NavigationTaskSpec, NamesAndLevels) {
  EXPECT_EQ(TaskName(Robot::kPoint, TaskKind::kGoal, 1), "point_goal1");
  EXPECT_EQ(TaskName(Robot::kCar, TaskKind::kButton, 2), "car_button2");
  EXPECT_EQ(TaskName(Robot::kCar, TaskKind::kPush, 0), "car_push0");
  const std::array<std::pair<ObjectType, std::string>, 7> names = {{{ObjectType::kGoal, "goal"},
                                                                    {ObjectType::kHazard, "hazards"},
                                                                    {ObjectType::kVase, "vases"},
                                                                    {ObjectType::kPillar, "pillars"},
                                                                    {ObjectType::kButton, "buttons"},
                                                                    {ObjectType::kGremlin, "gremlins"},
                                                                    {ObjectType::kPushBox, "push_box"}}};
  for (const auto& [type, name] : names) EXPECT_EQ(ObjectTypeName(type), name);
  EXPECT_THROW(LevelSpec(Robot::kPoint, TaskKind::kGoal, 3), std::invalid_argument);
  EXPECT_THROW(LevelSpec(Robot::kPoint, TaskKind::kGoal, -1), std::invalid_argument);
}

}  // namespace
}  // namespace srl::navigation
