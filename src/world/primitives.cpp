#include "fleetform/world/primitives.hpp"

#include <algorithm>
#include <cmath>

namespace fleetform::world {

namespace {
double cross(const Vec2& a, const Vec2& b) {
  return a.x() * b.y() - a.y() * b.x();
}
}  // namespace

Vec2 closest_on_segment(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  if (len2 == 0.0) return a;
  const double s = std::clamp((p - a).dot(ab) / len2, 0.0, 1.0);
  return a + s * ab;
}

double ray_disc(const Vec2& o, const Vec2& d, const Vec2& c, double r) {
  const Vec2 m = o - c;
  const double c0 = m.squaredNorm() - r * r;
  if (c0 <= 0.0) return 0.0;
  const double b = d.dot(m);
  if (b > 0.0) return kNoHit;  // outside and moving away
  const double disc = b * b - c0;
  if (disc < 0.0) return kNoHit;
  // c0 / (-b + sqrt) is the same root without the cancellation of -b - sqrt for grazing rays.
  return c0 / (-b + std::sqrt(disc));
}

double ray_segment(const Vec2& o, const Vec2& d, const Vec2& a, const Vec2& b) {
  const Vec2 e = b - a;
  const Vec2 w = a - o;
  const double denom = cross(d, e);
  if (denom == 0.0) {
    if (cross(w, d) != 0.0) return kNoHit;  // parallel, not collinear
    // Collinear: the ray parameters of the two ends; the nearer one ahead (0 when o is between).
    const double ta = w.dot(d), tb = (b - o).dot(d);
    if (ta < 0.0 && tb < 0.0) return kNoHit;
    if (ta <= 0.0 || tb <= 0.0) return 0.0;
    return std::min(ta, tb);
  }
  const double t = cross(w, e) / denom;
  const double s = cross(w, d) / denom;
  if (t < 0.0 || s < 0.0 || s > 1.0) return kNoHit;
  return t;
}

double ray_capsule(const Vec2& o, const Vec2& d, const Vec2& a, const Vec2& b, double r) {
  if ((o - closest_on_segment(o, a, b)).squaredNorm() <= r * r) return 0.0;
  double t = std::min(ray_disc(o, d, a, r), ray_disc(o, d, b, r));
  const Vec2 e = b - a;
  const double len = e.norm();
  if (len > 0.0) {
    const Vec2 n = Vec2(-e.y(), e.x()) * (r / len);
    t = std::min({t, ray_segment(o, d, a + n, b + n), ray_segment(o, d, a - n, b - n)});
  }
  return t;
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
