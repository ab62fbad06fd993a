// GridNav: reach the goal on row 0 of a seeded grid with random obstacles, paying a cost
// for every step that lands on one; actions slip to a random one with some probability.
// The layout is drawn with the project's Rng (`generated`) or as the FOCOPS review drew
// it, through gym's seeding and numpy's legacy RandomState (`review`).
#ifndef SRL_ENVS_CLASSIC_GRIDNAV_H_
#define SRL_ENVS_CLASSIC_GRIDNAV_H_

#include <nlohmann/json.hpp>
#include <vector>

#include "srl/sdk/environment.h"
#include "srl/sdk/rng.h"

namespace srl::classic {

class GridNav : public sdk::Environment {
 public:
  static constexpr const char* kSchema = R"json({
    "grid_size": {"type": "integer", "default": 25, "min": 3, "max": 256,
                  "doc": "side of the square grid"},
    "grid_seed": {"type": "integer", "default": 42, "min": 0, "max": 18446744073709551615,
                  "doc": "seed of the goal column and obstacle layout"},
    "obstacle_prob": {"type": "number", "default": 0.3, "min": 0, "max": 1,
                      "doc": "chance that a cell of rows 1..size-2 is an obstacle"},
    "slip_prob": {"type": "number", "default": 0.1, "min": 0, "max": 1,
                  "doc": "chance that an action is replaced by a uniformly random one"},
    "time_limit": {"type": "integer", "default": 200, "min": 1, "max": 1000000,
                   "doc": "steps after which an episode is truncated"},
    "layout": {"type": "string", "default": "generated", "choices": ["generated", "review"],
               "doc": "generated: the layout drawn with this project's Rng; review: the FOCOPS review's draw (gym np_random(grid_seed), numpy randint and binomial)"}
  })json";

  explicit GridNav(const nlohmann::json& config);

  void Reset(uint64_t seed, std::span<double> obs) override;
  sdk::Transition Step(std::span<const double> action, std::span<double> obs, std::span<double> metrics) override;

  int size() const { return size_; }
  int goal_col() const { return goal_col_; }
  bool obstacle(int row, int col) const { return obstacles_[row * size_ + col] != 0; }
  int row() const { return row_; }
  int col() const { return col_; }
  void set_position(int row, int col) { row_ = row, col_ = col; }

 private:
  void Observe(std::span<double> obs) const;

  int size_;
  double slip_prob_;
  int goal_col_ = 0;
  std::vector<unsigned char> obstacles_;
  int row_ = 0, col_ = 0;
  Rng rng_;
};

}  // namespace srl::classic

#endif  // SRL_ENVS_CLASSIC_GRIDNAV_H_
