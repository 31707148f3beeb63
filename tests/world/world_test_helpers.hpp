#pragma once
// Random worlds and brute-force answers for the world tests.
#include <algorithm>
#include <cmath>
#include <vector>

#include "fleetform/common/rng.hpp"
#include "fleetform/world/world.hpp"

namespace fleetform::world::testing {

inline ObstacleConfig make_polygon(std::vector<Vec2> points) {
  ObstacleConfig o;
  o.kind = ObstacleKind::polygon;
  o.points = std::move(points);
  return o;
}

inline ObstacleConfig make_wall(std::vector<Vec2> points, double thickness) {
  ObstacleConfig o;
  o.kind = ObstacleKind::wall;
  o.points = std::move(points);
  o.thickness_m = thickness;
  return o;
}

inline ObstacleConfig make_disc(const Vec2& c, double r) {
  ObstacleConfig o;
  o.center = c;
  o.radius_m = r;
  return o;
}

/// `count` obstacles of the three kinds in [0, size]^2: discs, star-shaped (often concave)
/// polygons of 3..8 vertices in either orientation, walls of 2..4 points.
inline WorldConfig random_world(Rng& rng, int count, double size) {
  WorldConfig c;
  for (int i = 0; i < count; ++i) {
    const Vec2 centre(rng.uniform(0.0, size), rng.uniform(0.0, size));
    const int kind = i % 3;
    if (kind == 0) {
      c.obstacles.push_back(make_disc(centre, rng.uniform(0.1, 1.0)));
    } else if (kind == 1) {
      const int n = 3 + static_cast<int>(rng.uniform() * 6.0);
      std::vector<Vec2> points;
      for (int k = 0; k < n; ++k) {
        const double a = 2.0 * kPi * (k + rng.uniform(0.1, 0.9)) / n;
        const double r = rng.uniform(0.3, 1.5);
        points.push_back(centre + r * Vec2(std::cos(a), std::sin(a)));
      }
      if (rng.uniform() < 0.5) std::reverse(points.begin(), points.end());
      c.obstacles.push_back(make_polygon(points));
    } else {
      const int n = 2 + static_cast<int>(rng.uniform() * 3.0);
      std::vector<Vec2> points{centre};
      for (int k = 1; k < n; ++k) {
        points.push_back(points.back() + Vec2(rng.uniform(-2.0, 2.0), rng.uniform(-2.0, 2.0)));
      }
      c.obstacles.push_back(make_wall(points, rng.uniform(0.05, 0.4)));
    }
  }
  return c;
}

/// One obstacle's signed distance, computed directly.
inline double brute_obstacle_distance(const ObstacleConfig& o, const Vec2& p) {
  double d = kNoHit;
  if (o.kind == ObstacleKind::disc) {
    d = (p - o.center).norm() - o.radius_m;
  } else if (o.kind == ObstacleKind::polygon) {
    for (std::size_t k = 0; k < o.points.size(); ++k) {
      d = std::min(
          d, (p - closest_on_segment(p, o.points[k], o.points[(k + 1) % o.points.size()])).norm());
    }
    if (point_in_polygon(p, o.points)) d = -d;
  } else {
    for (std::size_t k = 1; k < o.points.size(); ++k) {
      d = std::min(d, (p - closest_on_segment(p, o.points[k - 1], o.points[k])).norm() -
                          0.5 * o.thickness_m);
    }
  }
  return d;
}

/// The outer wall's signed distance (+infinity without bounds).
inline double brute_bounds_distance(const WorldConfig& c, const Vec2& p) {
  if (!c.bounds) return kNoHit;
  const Vec2 q = p.cwiseMax(c.bounds->min).cwiseMin(c.bounds->max);
  if (q != p) return -(p - q).norm();
  return std::min({p.x() - c.bounds->min.x(), c.bounds->max.x() - p.x(), p.y() - c.bounds->min.y(),
                   c.bounds->max.y() - p.y()});
}

/// min over obstacles (and the bounds) of each one's signed distance.
inline double brute_signed_distance(const WorldConfig& c, const Vec2& p) {
  double best = brute_bounds_distance(c, p);
  for (const ObstacleConfig& o : c.obstacles) best = std::min(best, brute_obstacle_distance(o, p));
  return best;
}

/// Whether p is on the surface of some obstacle or of the bounds (within tol).
inline bool on_some_surface(const WorldConfig& c, const Vec2& p, double tol) {
  if (c.bounds && std::abs(brute_bounds_distance(c, p)) <= tol) return true;
  for (const ObstacleConfig& o : c.obstacles) {
    if (std::abs(brute_obstacle_distance(o, p)) <= tol) return true;
  }
  return false;
}

/// First hit by sphere tracing on the brute-force distance (exact outside every obstacle, so a
/// step of that size never passes a surface); kNoHit within max_range.
inline double brute_raycast(const WorldConfig& c, const Vec2& o, const Vec2& d, double max_range) {
  double s = 0.0;
  for (int i = 0; i < 200000 && s <= max_range; ++i) {
    const double sd = brute_signed_distance(c, o + s * d);
    if (sd <= 1e-10) return s;
    s += sd;
  }
  return kNoHit;
}

/// A fan of 1..300 beams over the full circle (40 %) or a random part of it, first beam at any
/// angle in [-4 pi, 4 pi] (not wrapped), range 0.5..12 m.
inline RayFan random_fan(Rng& rng, const Vec2& origin) {
  RayFan fan;
  fan.origin = origin;
  fan.beams = 1 + static_cast<int>(rng.uniform() * 300);
  const double fov = rng.uniform() < 0.4 ? 2.0 * kPi : rng.uniform(0.05, 2.0 * kPi);
  fan.first_angle_rad = rng.uniform(-4.0 * kPi, 4.0 * kPi);
  fan.increment_rad = fov / fan.beams;
  fan.max_range_m = rng.uniform(0.5, 12.0);
  return fan;
}

}  // namespace fleetform::world::testing
