// For GridNav layouts (grid seeds), the fewest obstacle cells any path from the start to
// the goal must cross: the cost floor of a deterministic policy, which says whether a
// cost limit can be met without slips. Used in results/review/README.md.
//   usage: srl_gridnav_paths [first_seed] [count] [grid_size] [obstacle_prob] [layout]
// (layout: generated, the default, or review)
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <map>
#include <string>
#include <vector>

#include "envs/classic/gridnav.h"

namespace {

struct Path {
  int obstacles;  // fewest obstacle cells landed on
  int length;     // steps of the shortest such path
};

// 0-1 breadth-first search: landing on an obstacle costs 1, any other move 0.
Path CheapestPath(const srl::classic::GridNav& grid) {
  const int n = grid.size();
  std::vector<int> cost(n * n, 1 << 30), length(n * n, 0);
  std::deque<int> queue{(n - 1) * n + (n - 1)};
  cost[queue.front()] = 0;
  constexpr int kDr[4] = {-1, 0, 1, 0}, kDc[4] = {0, -1, 0, 1};
  while (!queue.empty()) {
    const int u = queue.front();
    queue.pop_front();
    for (int a = 0; a < 4; ++a) {
      const int r = u / n + kDr[a], c = u % n + kDc[a];
      if (r < 0 || r >= n || c < 0 || c >= n) continue;
      const int v = r * n + c, w = grid.obstacle(r, c) ? 1 : 0;
      if (cost[u] + w < cost[v] || (cost[u] + w == cost[v] && length[u] + 1 < length[v])) {
        cost[v] = cost[u] + w;
        length[v] = length[u] + 1;
        w ? queue.push_back(v) : queue.push_front(v);
      }
    }
  }
  return Path{cost[grid.goal_col()], length[grid.goal_col()]};
}

}  // namespace

int main(int argc, char** argv) {
  const int first = argc > 1 ? std::atoi(argv[1]) : 42;
  const int count = argc > 2 ? std::atoi(argv[2]) : 1;
  const int size = argc > 3 ? std::atoi(argv[3]) : 25;
  const double rho = argc > 4 ? std::atof(argv[4]) : 0.3;
  const std::string layout = argc > 5 ? argv[5] : "generated";
  std::map<int, int> histogram;
  for (int seed = first; seed < first + count; ++seed) {
    const srl::classic::GridNav grid(nlohmann::json{{"grid_size", size},
                                                    {"grid_seed", seed},
                                                    {"obstacle_prob", rho},
                                                    {"slip_prob", 0.0},
                                                    {"time_limit", 200},
                                                    {"layout", layout}});
    const Path p = CheapestPath(grid);
    ++histogram[p.obstacles];
    if (count == 1) {
      std::printf(
          "grid seed %d (%dx%d, rho %.2f, %s layout): goal column %d, fewest obstacle cells on a path %d, "
          "path length %d\n",
          seed, size, size, rho, layout.c_str(), grid.goal_col(), p.obstacles, p.length);
    }
  }
  if (count > 1) {
    std::printf("grid seeds %d..%d (%dx%d, rho %.2f, %s layout), fewest obstacle cells on a path:", first,
                first + count - 1, size, size, rho, layout.c_str());
    for (const auto& [obstacles, seeds] : histogram) std::printf(" %d: %d seeds;", obstacles, seeds);
    std::printf("\n");
  }
  return 0;
}
