// A leader's scan without its teammates: the beams that end on another moving robot's body are
// not walls (the navigation's map) nor the edges of a gap (the formation's adaptation). A robot
// stopped by a fault (or a lost real robot) stays in the scan: it is a fixed body in the way,
// to be mapped and driven round like any obstacle. For the local planner, a teammate pressed
// against the world stays in the scan too (mask_yielding_teammates).
#include <cmath>

#include "sim/stages/stages.hpp"

namespace fleetform::sim {
namespace {

constexpr double kTeammateMargin_m = 0.1;  // a beam ending this close to a robot's body: a teammate

/// The scan of robot i into out, NaN for the beams that end on a robot j with masked(j).
template <class Masked>
void mask_robots(const Model& m, const Data& d, std::size_t i, std::span<double> out,
                 const Masked& masked) {
  const std::size_t begin = m.scan_offset[i], n = m.scan_offset[i + 1] - begin;
  const model::RobotState& s = d.robots[i].state;
  const double max_range = m.robots[i].lidar->range_m;
  for (std::size_t k = 0; k < n; ++k) {
    const double range = d.scans[begin + k];
    out[k] = range;
    if (!(range < max_range)) continue;
    const double a = s.theta + m.scan_angles[begin + k];
    const Vec2 end(s.x + range * std::cos(a), s.y + range * std::sin(a));
    for (std::size_t j = 0; j < d.robots.size(); ++j) {
      const double radius = world_body_radius_m(m, d, j);
      if (j == i || radius <= 0.0 || d.robots[j].halted) continue;
      const model::RobotState& o = d.robots[j].state;
      if ((end - Vec2(o.x, o.y)).norm() <= radius + kTeammateMargin_m) {
        if (masked(j)) out[k] = std::nan("");
        break;
      }
    }
  }
}

}  // namespace

void mask_teammates(const Model& m, const Data& d, std::size_t i, std::span<double> out) {
  mask_robots(m, d, i, out, [](std::size_t) { return true; });
}

void mask_yielding_teammates(const Model& m, const Data& d, std::size_t i, double pinned_gap_m,
                             std::span<double> out) {
  mask_robots(m, d, i, out, [&](std::size_t j) {
    const model::RobotState& o = d.robots[j].state;
    return m.world.signed_distance(Vec2(o.x, o.y)) - world_body_radius_m(m, d, j) >= pinned_gap_m;
  });
}

}  // namespace fleetform::sim
