#include "gridnav.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "gym_seeding.h"
#include "numpy_legacy_random.h"

namespace srl::classic {
namespace {

// (row, col) offsets of actions 0 down, 1 left, 2 up, 3 right.
constexpr int kMoves[4][2] = {{-1, 0}, {0, -1}, {1, 0}, {0, 1}};
constexpr double kGoalReward = 1000.0;

sdk::EnvSpec MakeSpec(const nlohmann::json& config) {
  const int size = config.at("grid_size").get<int>();
  sdk::EnvSpec spec;
  spec.obs_dim = size * size;
  spec.obs_kind = SRL_OBS_ONE_HOT;
  spec.action_kind = SRL_SPACE_DISCRETE;
  spec.num_actions = 4;
  spec.time_limit = config.at("time_limit").get<int>();
  spec.default_cost_limit = 15.0;
  spec.default_cost_gamma = 0.99;
  spec.metric_names = {"distance_to_goal"};
  return spec;
}

// The FOCOPS review's layout, drawn as its environment drew it. The seed goes through gym's
// seeding.np_random: reduced modulo 2^64, written in decimal, hashed with SHA-512; the
// first 8 digest bytes, read little-endian, split into 32-bit words (least significant
// first) seed numpy's legacy RandomState by init_by_array. From that stream come the goal
// column, randint(0, size), then one binomial(1, rho) per cell of rows 1..size-2, row by
// row and left to right, 1 meaning an obstacle.
void DrawReviewLayout(uint64_t seed, int size, double rho, int& goal_col, std::vector<unsigned char>& obstacles) {
  const std::vector<uint32_t> key = GymNpRandomKey(seed);
  NumpyLegacyRandom random(key);
  goal_col = static_cast<int>(random.RandInt(0, size));
  for (int r = 1; r < size - 1; ++r) {
    for (int c = 0; c < size; ++c) obstacles[r * size + c] = random.Binomial(1, rho) == 1;
  }
}

}  // namespace

GridNav::GridNav(const nlohmann::json& config)
    : sdk::Environment(MakeSpec(config)),
      size_(config.at("grid_size").get<int>()),
      slip_prob_(config.at("slip_prob").get<double>()),
      obstacles_(static_cast<size_t>(size_) * size_, 0) {
  const uint64_t grid_seed = config.at("grid_seed").get<uint64_t>();
  const double rho = config.at("obstacle_prob").get<double>();
  // absent from configurations written before the key existed: the generated layout
  const std::string layout_name = config.value("layout", std::string("generated"));
  if (layout_name == "review") {
    DrawReviewLayout(grid_seed, size_, rho, goal_col_, obstacles_);
    return;
  }
  if (layout_name != "generated")
    throw sdk::Error(SRL_ERR_INVALID_ARGUMENT, "gridnav: layout '" + layout_name + "' is not one of generated, review");
  // the generated layout: goal column first, then obstacles row by row
  Rng layout(grid_seed);
  goal_col_ = static_cast<int>(layout.Below(size_));
  for (int r = 1; r < size_ - 1; ++r) {
    for (int c = 0; c < size_; ++c) obstacles_[r * size_ + c] = layout.Uniform() < rho;
  }
}

void GridNav::Observe(std::span<double> obs) const {
  std::fill(obs.begin(), obs.end(), 0.0);
  obs[row_ * size_ + col_] = 1.0;
}

void GridNav::Reset(uint64_t seed, std::span<double> obs) {
  rng_ = Rng(seed);
  row_ = size_ - 1;
  col_ = size_ - 1;
  Observe(obs);
}

sdk::Transition GridNav::Step(std::span<const double> action, std::span<double> obs, std::span<double> metrics) {
  int a = static_cast<int>(action[0]);
  if (rng_.Uniform() < slip_prob_) a = static_cast<int>(rng_.Below(4));
  // moves off the grid leave the agent in place
  const int row = row_ + kMoves[a][0], col = col_ + kMoves[a][1];
  if (row >= 0 && row < size_ && col >= 0 && col < size_) row_ = row, col_ = col;
  Observe(obs);

  const double distance = std::hypot(row_ - 0.0, col_ - static_cast<double>(goal_col_));
  metrics[0] = distance;
  const bool at_goal = row_ == 0 && col_ == goal_col_;
  const double max_distance = std::sqrt(2.0) * size_;
  return sdk::Transition{.reward = at_goal ? kGoalReward : -1.0 - distance / max_distance,
                         .cost = obstacle(row_, col_) ? 1.0 : 0.0,
                         .terminated = at_goal};
}

}  // namespace srl::classic
