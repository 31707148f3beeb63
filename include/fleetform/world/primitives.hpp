#pragma once
// Exact geometric kernels of the world queries (docs/world.md): nearest points and ray
// intersections of discs, segments and capsules (a segment thickened by a radius: one piece of a
// wall), and the point-in-polygon test. A ray is o + t d with |d| = 1 and t >= 0; the functions
// return the smallest such t on the boundary, or +infinity when the ray misses. A ray starting
// inside a disc or capsule returns 0. Nothing here throws or allocates.
#include <algorithm>
#include <cmath>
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

/// Rays from one origin o (a fan's beams) against one primitive: the terms of the kernels above
/// that do not depend on the direction are computed once, and hit(d) does the rest. The kernels
/// above are these (`ray_disc(o, d, c, r)` is `DiscRays(o, c, r).hit(d)`), so a prepared hit is
/// the same value bit for bit.
namespace detail {
inline double cross(const Vec2& a, const Vec2& b) {
  return a.x() * b.y() - a.y() * b.x();
}
}  // namespace detail

struct DiscRays {
  Vec2 m;     // o - c
  double c0;  // |o - c|^2 - r^2: <= 0 when o is inside
  DiscRays(const Vec2& o, const Vec2& c, double r) : m(o - c), c0(m.squaredNorm() - r * r) {}
  double hit(const Vec2& d) const {
    if (c0 <= 0.0) return 0.0;
    const double b = d.dot(m);
    if (b > 0.0) return kNoHit;  // outside and moving away
    const double disc = b * b - c0;
    if (disc < 0.0) return kNoHit;
    // c0 / (-b + sqrt) is the same root without the cancellation of -b - sqrt for grazing rays.
    return c0 / (-b + std::sqrt(disc));
  }
};

struct SegmentRays {
  Vec2 e = Vec2::Zero(), w = Vec2::Zero(), bo = Vec2::Zero();  // b - a, a - o, b - o
  double cwe = 0.0;                                            // cross(w, e)
  SegmentRays() = default;
  SegmentRays(const Vec2& o, const Vec2& a, const Vec2& b)
      : e(b - a), w(a - o), bo(b - o), cwe(detail::cross(w, e)) {}
  double hit(const Vec2& d) const {
    const double denom = detail::cross(d, e);
    if (denom == 0.0) {
      if (detail::cross(w, d) != 0.0) return kNoHit;  // parallel, not collinear
      // Collinear: the ray parameters of the two ends; the nearer one ahead (0 when o is between).
      const double ta = w.dot(d), tb = bo.dot(d);
      if (ta < 0.0 && tb < 0.0) return kNoHit;
      if (ta <= 0.0 || tb <= 0.0) return 0.0;
      return std::min(ta, tb);
    }
    const double t = cwe / denom;
    const double s = detail::cross(w, d) / denom;
    if (t < 0.0 || s < 0.0 || s > 1.0) return kNoHit;
    return t;
  }
};

struct CapsuleRays {
  bool inside;
  DiscRays end_a, end_b;
  bool sides = false;  // false for a zero-length segment (a disc)
  SegmentRays side_plus, side_minus;
  CapsuleRays(const Vec2& o, const Vec2& a, const Vec2& b, double r)
      : inside((o - closest_on_segment(o, a, b)).squaredNorm() <= r * r),
        end_a(o, a, r),
        end_b(o, b, r) {
    const Vec2 e = b - a;
    const double len = e.norm();
    if (len > 0.0) {
      const Vec2 n = Vec2(-e.y(), e.x()) * (r / len);
      sides = true;
      side_plus = SegmentRays(o, a + n, b + n);
      side_minus = SegmentRays(o, a - n, b - n);
    }
  }
  double hit(const Vec2& d) const {
    if (inside) return 0.0;
    double t = std::min(end_a.hit(d), end_b.hit(d));
    if (sides) t = std::min({t, side_plus.hit(d), side_minus.hit(d)});
    return t;
  }
};

/// Whether p lies inside the simple polygon (even-odd crossing rule; a point on an edge counts as
/// inside, so the test agrees with a signed distance of 0 there).
bool point_in_polygon(const Vec2& p, std::span<const Vec2> polygon);

}  // namespace fleetform::world
