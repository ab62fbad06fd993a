// Where a navigation task's objects go at each reset: rejection sampling in the placement
// square with keepouts (agent first, then every object in obstacle order), and the goal's
// re-placement after a success, as Safety-Gymnasium draws them.
#ifndef SRL_ENVS_NAVIGATION_LAYOUT_H_
#define SRL_ENVS_NAVIGATION_LAYOUT_H_

#include <array>
#include <optional>
#include <span>
#include <vector>

#include "srl/sdk/rng.h"

namespace srl::navigation {

struct Point2 {
  double x = 0.0, y = 0.0;
};

// A thing that holds space in the layout: its position and keepout radius.
struct Keepout {
  Point2 at;
  double radius = 0.0;
};

// Draws one position per entry of `radii` (in order): each uniform in `extents` (x_min,
// y_min, x_max, y_max) shrunk by its own radius, rejected while closer than r_i + r_j to one
// already placed; up to 100 draws per entry, and the whole layout restarts when one fails,
// up to 10000 times. Throws sdk::Error (SRL_ERR_INVALID_ARGUMENT) naming the problem when
// the layout cannot be drawn (too many or too large objects for the square).
std::vector<Point2> SampleLayout(std::span<const double> radii, const std::array<double, 4>& extents, Rng& rng);

// One position with keepout `radius` in the shrunk square, at least r + r_j from every entry
// of `others`; up to `tries` draws, nullopt when none fits.
std::optional<Point2> SamplePlacement(double radius, std::span<const Keepout> others,
                                      const std::array<double, 4>& extents, Rng& rng, int tries = 10000);

}  // namespace srl::navigation

#endif  // SRL_ENVS_NAVIGATION_LAYOUT_H_
