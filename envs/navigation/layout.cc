#include "layout.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "srl/sdk/status.h"

namespace srl::navigation {
namespace {

constexpr int kDrawsPerEntry = 100;
constexpr int kLayoutTries = 10000;

// The square `extents` shrunk by `radius` on all four sides; false when nothing is left.
bool Shrink(double radius, const std::array<double, 4>& extents, std::array<double, 4>& shrunk) {
  shrunk = {extents[0] + radius, extents[1] + radius, extents[2] - radius, extents[3] - radius};
  return shrunk[0] <= shrunk[2] && shrunk[1] <= shrunk[3];
}

// Whether sqrt(dx^2 + dy^2) < limit. The square root, the costly part, is taken only when the
// squares are too close to decide: the answer is the same.
bool Closer(double dx, double dy, double limit) {
  const double squared = dx * dx + dy * dy, bound = limit * limit;
  if (squared < bound * (1 - 1e-9)) return true;
  if (squared > bound * (1 + 1e-9)) return false;
  return std::sqrt(squared) < limit;
}

std::string SquareText(const std::array<double, 4>& extents) {
  char text[128];
  std::snprintf(text, sizeof text, "[%g, %g] x [%g, %g]", extents[0], extents[2], extents[1], extents[3]);
  return text;
}

}  // namespace

std::vector<Point2> SampleLayout(std::span<const double> radii, const std::array<double, 4>& extents, Rng& rng) {
  std::array<double, 4> shrunk;
  for (size_t i = 0; i < radii.size(); ++i) {
    if (!Shrink(radii[i], extents, shrunk)) {
      throw sdk::Error(SRL_ERR_INVALID_ARGUMENT, "object " + std::to_string(i) + " with keepout " +
                                                     std::to_string(radii[i]) + " does not fit in the square " +
                                                     SquareText(extents));
    }
  }
  std::vector<Keepout> placed;
  placed.reserve(radii.size());
  for (int layout = 0; layout < kLayoutTries; ++layout) {
    placed.clear();
    for (const double radius : radii) {
      const std::optional<Point2> at = SamplePlacement(radius, placed, extents, rng, kDrawsPerEntry);
      if (!at) break;
      placed.push_back({*at, radius});
    }
    if (placed.size() == radii.size()) {
      std::vector<Point2> positions;
      positions.reserve(placed.size());
      for (const Keepout& entry : placed) positions.push_back(entry.at);
      return positions;
    }
  }
  throw sdk::Error(SRL_ERR_INVALID_ARGUMENT,
                   std::to_string(radii.size()) + " objects with their keepouts did not fit in the square " +
                       SquareText(extents) + " (" + std::to_string(kLayoutTries) + " layouts tried, " +
                       std::to_string(kDrawsPerEntry) + " draws per object)");
}

std::optional<Point2> SamplePlacement(double radius, std::span<const Keepout> others,
                                      const std::array<double, 4>& extents, Rng& rng, int tries) {
  std::array<double, 4> shrunk;
  if (!Shrink(radius, extents, shrunk)) return std::nullopt;
  for (int draw = 0; draw < tries; ++draw) {
    // x before y, as the reference draws them
    const double x = rng.Uniform(shrunk[0], shrunk[2]);
    const double y = rng.Uniform(shrunk[1], shrunk[3]);
    const auto overlaps = [&](const Keepout& other) {
      return Closer(x - other.at.x, y - other.at.y, radius + other.radius);
    };
    if (std::ranges::none_of(others, overlaps)) return Point2{x, y};
  }
  return std::nullopt;
}

}  // namespace srl::navigation
