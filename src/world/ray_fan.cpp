#include "fleetform/world/ray_fan.hpp"

#include <algorithm>

#include "fleetform/world/primitives.hpp"

namespace fleetform::world {

void FanScratch::reserve(std::size_t beams, std::size_t primitives) {
  directions.reserve(beams);
  candidates.reserve(primitives);
  if (stamp.size() < primitives) stamp.resize(primitives, 0u);
}

std::uint32_t FanScratch::next_epoch(std::size_t primitives) {
  if (stamp.size() < primitives) stamp.resize(primitives, 0u);
  if (++epoch == 0) {  // wrapped after 2^32 passes: forget every old stamp
    std::fill(stamp.begin(), stamp.end(), 0u);
    epoch = 1;
  }
  candidates.clear();
  candidates.reserve(primitives);  // no-op once reserved
  return epoch;
}

void prepare_directions(const RayFan& fan, FanScratch& scratch) {
  scratch.directions.resize(static_cast<std::size_t>(fan.beams));
  for (int k = 0; k < fan.beams; ++k) {
    const double a = fan.first_angle_rad + k * fan.increment_rad;
    scratch.directions[static_cast<std::size_t>(k)] = Vec2(std::cos(a), std::sin(a));
  }
}

bool disc_arc(const Vec2& o, const Vec2& c, double r, double max_range_m, double& start_rad,
              double& width_rad) {
  const Vec2 v = c - o;
  const double dist = v.norm();
  if (dist - r > max_range_m) return false;
  if (dist <= r) {
    start_rad = 0.0;
    width_rad = 2.0 * kPi;
    return true;
  }
  // The tangents from o: half-angle asin(r / dist) either side of the centre direction.
  const double half = std::asin(std::min(1.0, r / dist));
  start_rad = std::atan2(v.y(), v.x()) - half;
  width_rad = 2.0 * half;
  return true;
}

bool capsule_arc(const Vec2& o, const Vec2& a, const Vec2& b, double r, double max_range_m,
                 double& start_rad, double& width_rad) {
  const double gap = (o - closest_on_segment(o, a, b)).norm();
  if (gap - r > max_range_m) return false;
  const Vec2 va = a - o, vb = b - o;
  const double cross = va.x() * vb.y() - va.y() * vb.x();
  const double ang_a = std::atan2(va.y(), va.x());
  // The arc between the two end directions that the segment sweeps: the one not containing the
  // opposite of the segment, i.e. of the angle between va and vb, signed by the cross product.
  double between = std::atan2(cross, va.dot(vb));  // in (-pi, pi]
  if (gap == 0.0) {  // o on the segment itself (r = 0): every direction touches it
    start_rad = 0.0;
    width_rad = 2.0 * kPi;
    return true;
  }
  start_rad = between >= 0.0 ? ang_a : ang_a + between;
  width_rad = std::abs(between);
  if (r > 0.0) {
    // The round sides and ends: every point of the capsule is within r of the segment, which is
    // at least `gap` away, so its direction is within asin(r / gap) of the segment's arc.
    const double widen = r >= gap ? kPi : std::asin(r / gap);
    start_rad -= widen;
    width_rad += 2.0 * widen;
  }
  return true;
}

}  // namespace fleetform::world
