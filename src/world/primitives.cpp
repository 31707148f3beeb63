#include "fleetform/world/primitives.hpp"

#include <algorithm>
#include <cmath>

namespace fleetform::world {

Vec2 closest_on_segment(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  if (len2 == 0.0) return a;
  const double s = std::clamp((p - a).dot(ab) / len2, 0.0, 1.0);
  return a + s * ab;
}

double ray_disc(const Vec2& o, const Vec2& d, const Vec2& c, double r) {
  return DiscRays(o, c, r).hit(d);
}

double ray_segment(const Vec2& o, const Vec2& d, const Vec2& a, const Vec2& b) {
  return SegmentRays(o, a, b).hit(d);
}

double ray_capsule(const Vec2& o, const Vec2& d, const Vec2& a, const Vec2& b, double r) {
  return CapsuleRays(o, a, b, r).hit(d);
}

bool point_in_polygon(const Vec2& p, std::span<const Vec2> polygon) {
  bool inside = false;
  const std::size_t n = polygon.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Vec2& a = polygon[j];
    const Vec2& b = polygon[i];
    if ((p - closest_on_segment(p, a, b)).squaredNorm() == 0.0) return true;  // on the edge
    // Half-open rule on y (a.y <= p.y < b.y or the reverse) so that a vertex is counted once.
    if ((a.y() > p.y()) != (b.y() > p.y())) {
      const double x = a.x() + (p.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
      if (p.x() < x) inside = !inside;
    }
  }
  return inside;
}

}  // namespace fleetform::world
