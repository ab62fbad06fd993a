// Safety-Gymnasium's pseudo-lidar: per object type, N bins around the agent, each holding
// the nearest object's closeness in its direction, with aliasing into the two neighbours.
#ifndef SRL_ENVS_NAVIGATION_LIDAR_H_
#define SRL_ENVS_NAVIGATION_LIDAR_H_

#include <array>
#include <span>

namespace srl::navigation {

struct LidarSettings {
  int bins = 16;
  double max_dist = 3.0;  // closeness max(0, max_dist - d) / max_dist; <= 0: exp(-exp_gain d)
  double exp_gain = 1.0;
  bool alias = true;
};

// Fills `out` (settings.bins values, all starting at 0) from the world positions `targets`
// (x, y, z; only x and y are used, the target point is at z = 0), seen from the agent body
// at `agent_pos` with rotation matrix `agent_xmat` (row-major, MuJoCo's xmat): bin 0 starts
// at the body +x axis and bins run counter-clockwise; several targets combine by max.
void PseudoLidar(const std::array<double, 3>& agent_pos, const std::array<double, 9>& agent_xmat,
                 std::span<const std::array<double, 3>> targets, const LidarSettings& settings, std::span<double> out);

}  // namespace srl::navigation

#endif  // SRL_ENVS_NAVIGATION_LIDAR_H_
