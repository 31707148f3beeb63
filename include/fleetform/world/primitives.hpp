#pragma once
// Exact geometric kernels of the world queries (docs/world.md): nearest points and ray
// intersections of discs, segments and capsules (a segment thickened by a radius: one piece of a
// wall), and the point-in-polygon test. A ray is o + t d with |d| = 1 and t >= 0; the functions
// return the smallest such t on the boundary, or +infinity when the ray misses. A ray starting
// inside a disc or capsule returns 0. Nothing here throws or allocates.
#include <limits>
#include <span>

#include "fleetform/common/types.hpp"

namespace fleetform::world {

inline constexpr double kNoHit = std::numeric_limits<double>::infinity();

/// The answer of a distance query: the signed distance from the query point to the nearest
/// obstacle surface (< 0 inside an obstacle) and that surface point. With nothing to be near,
/// the distance is +infinity and the point is the query point.
struct NearestPoint {
  double signed_distance_m = kNoHit;
  Vec2 point = Vec2::Zero();
};

/// The point of segment [a, b] nearest to p (a when a == b).
Vec2 closest_on_segment(const Vec2& p, const Vec2& a, const Vec2& b);

/// First t >= 0 with |o + t d - c| = r (0 when |o - c| <= r): the root t = -b - sqrt(b^2 - c0)
/// of t^2 + 2 b t + c0 = 0, b = d.(o - c), c0 = |o - c|^2 - r^2. A grazing ray (b^2 = c0) hits.
double ray_disc(const Vec2& o, const Vec2& d, const Vec2& c, double r);

/// First t >= 0 where the ray meets segment [a, b] (endpoints included; a collinear overlapping
/// ray gives the nearer end of the overlap), from o + t d = a + s (b - a), s in [0, 1].
double ray_segment(const Vec2& o, const Vec2& d, const Vec2& a, const Vec2& b);

/// First t >= 0 where the ray meets the capsule {p : |p - closest_on_segment(p, a, b)| <= r}:
/// the nearer of the two offset sides and the two end discs (0 when o is inside).
double ray_capsule(const Vec2& o, const Vec2& d, const Vec2& a, const Vec2& b, double r);

/// Whether p lies inside the simple polygon (even-odd crossing rule; a point on an edge counts as
/// inside, so the test agrees with a signed distance of 0 there).
bool point_in_polygon(const Vec2& p, std::span<const Vec2> polygon);

}  // namespace fleetform::world
