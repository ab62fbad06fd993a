#include "lidar.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "srl/sdk/status.h"

namespace srl::navigation {

void PseudoLidar(const std::array<double, 3>& agent_pos, const std::array<double, 9>& agent_xmat,
                 std::span<const std::array<double, 3>> targets, const LidarSettings& settings, std::span<double> out) {
  const int n = settings.bins;
  if (n < 1 || out.size() != static_cast<size_t>(n)) {
    throw sdk::Error(SRL_ERR_INVALID_ARGUMENT, "lidar needs " + std::to_string(n) + " bins (at least 1), got " +
                                                   std::to_string(out.size()) + " values");
  }
  std::ranges::fill(out, 0.0);
  constexpr double kTurn = 2.0 * std::numbers::pi;
  const double width = kTurn / n;
  const auto raise = [&out](int bin, double value) { out[bin] = std::max(out[bin], value); };
  for (const std::array<double, 3>& target : targets) {
    // the target point lies on the floor (z = 0); ego = R^T v, with R row-major
    const double vx = target[0] - agent_pos[0], vy = target[1] - agent_pos[1], vz = -agent_pos[2];
    const double ego_x = agent_xmat[0] * vx + agent_xmat[3] * vy + agent_xmat[6] * vz;
    const double ego_y = agent_xmat[1] * vx + agent_xmat[4] * vy + agent_xmat[7] * vz;
    const double dist = std::sqrt(ego_x * ego_x + ego_y * ego_y);
    double angle = std::fmod(std::atan2(ego_y, ego_x), kTurn);
    if (angle < 0) angle += kTurn;
    int bin = static_cast<int>(std::floor(angle / width));
    // an angle a hair below a full turn rounds to bin n: it is the start of bin 0
    double frac = 0.0;
    if (bin >= n) {
      bin = 0;
    } else {
      frac = (angle - bin * width) / width;
    }
    const double closeness = settings.max_dist > 0 ? std::max(0.0, settings.max_dist - dist) / settings.max_dist
                                                   : std::exp(-settings.exp_gain * dist);
    raise(bin, closeness);
    if (settings.alias) {
      raise((bin + 1) % n, frac * closeness);
      raise((bin + n - 1) % n, (1.0 - frac) * closeness);
    }
  }
}

}  // namespace srl::navigation
