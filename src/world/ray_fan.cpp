#include "fleetform/world/ray_fan.hpp"

#include <algorithm>

#include "fleetform/world/fast_angle.hpp"
#include "fleetform/world/primitives.hpp"

namespace fleetform::world {

void FanCandidates::ensure(std::size_t n) {
  // One vector's padding: the kernels read and write whole vectors of up to 8 lanes.
  const std::size_t padded = n + 8;
  if (code.size() >= padded) return;
  code.resize(padded, 0u);
  for (std::vector<double>* v : {&ax, &ay, &bx, &by, &radius, &near_m, &first, &last, &wrap_end}) {
    v->resize(padded, 0.0);
  }
}

void FanScratch::reserve(std::size_t beams, std::size_t primitives) {
  directions.reserve(beams);
  offsets.reserve(beams);
  candidates.reserve(primitives);
  discs.ensure(primitives);
  segments.ensure(primitives);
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

void prepare_rotated_directions(const RayFan& fan, double heading_rad, double first_offset_rad,
                                FanScratch& scratch) {
  const std::size_t beams = static_cast<std::size_t>(std::max(fan.beams, 0));
  if (scratch.offsets_beams != fan.beams || scratch.offsets_first_rad != first_offset_rad ||
      scratch.offsets_increment_rad != fan.increment_rad) {
    scratch.offsets.resize(beams);
    for (std::size_t k = 0; k < beams; ++k) {
      const double a = first_offset_rad + static_cast<double>(k) * fan.increment_rad;
      scratch.offsets[k] = Vec2(std::cos(a), std::sin(a));
    }
    scratch.offsets_beams = fan.beams;
    scratch.offsets_first_rad = first_offset_rad;
    scratch.offsets_increment_rad = fan.increment_rad;
  }
  const double c = std::cos(heading_rad), s = std::sin(heading_rad);
  scratch.directions.resize(beams);
  for (std::size_t k = 0; k < beams; ++k) {
    const Vec2& u = scratch.offsets[k];
    scratch.directions[k] = Vec2(c * u.x() - s * u.y(), s * u.x() + c * u.y());
  }
}

namespace {
// Lower bound on the distance of a primitive whose nearest point is `gap` from o, widened by a
// relative 1e-6 so that no rounding of an exact ray test can land below it.
double near_bound(double gap, double r) {
  return (gap - r) - 1e-6 * (gap + r);
}
}  // namespace

bool disc_arc(const Vec2& o, const Vec2& c, double r, double max_range_m, BeamArc& arc) {
  const Vec2 v = c - o;
  const double dist2 = v.squaredNorm();
  // Most candidates of a fan lie beyond its range: rejected before any square root (with a
  // relative slack, so that the exact test below decides the borderline ones).
  const double reach = max_range_m + r;
  if (dist2 > reach * reach * (1.0 + 1e-9)) return false;
  const double dist = std::sqrt(dist2);
  if (dist - r > max_range_m) return false;
  arc.near_m = near_bound(dist, r);
  if (dist <= r) {
    arc.start_rad = 0.0;
    arc.width_rad = 2.0 * kPi;
    return true;
  }
  // The tangents from o: half-angle asin(r / dist) = atan2(r, sqrt(dist^2 - r^2)) either side of
  // the centre direction.
  const double half = fast_atan2(r, std::sqrt(std::max(0.0, dist2 - r * r))) + kArcMargin_rad;
  arc.start_rad = fast_atan2(v.y(), v.x()) - half;
  arc.width_rad = 2.0 * half;
  return true;
}

bool capsule_arc(const Vec2& o, const Vec2& a, const Vec2& b, double r, double max_range_m,
                 BeamArc& arc) {
  const double gap = (o - closest_on_segment(o, a, b)).norm();
  if (gap - r > max_range_m) return false;
  arc.near_m = near_bound(gap, r);
  const Vec2 va = a - o, vb = b - o;
  // o on the segment itself (r = 0), or so close to it that the side it lies on is a matter of
  // rounding: every direction may touch it.
  if (gap <= 1e-9 * (va.lpNorm<1>() + vb.lpNorm<1>())) {
    arc.start_rad = 0.0;
    arc.width_rad = 2.0 * kPi;
    return true;
  }
  const double cross = va.x() * vb.y() - va.y() * vb.x();
  // The arc between the two end directions that the segment sweeps: the one not containing the
  // opposite of the segment, of the unsigned angle between va and vb (in [0, pi]), on the side
  // the exact sign of the cross product says.
  const double between = fast_atan2(std::abs(cross), va.dot(vb));
  const double ang_a = fast_atan2(va.y(), va.x());
  double start = cross >= 0.0 ? ang_a : ang_a - between;
  double width = between;
  // The round sides and ends: every point of the capsule is within r of the segment, which is at
  // least `gap` away, so its direction is within asin(r / gap) of the segment's arc.
  double widen = kArcMargin_rad;
  if (r > 0.0) {
    widen += r >= gap ? kPi : fast_atan2(r, std::sqrt((gap - r) * (gap + r)));
  }
  start -= widen;
  width += 2.0 * widen;
  arc.start_rad = start;
  arc.width_rad = width;
  return true;
}

}  // namespace fleetform::world
