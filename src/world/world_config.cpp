#include "fleetform/world/world_config.hpp"

#include <cmath>
#include <string>

namespace fleetform::world {

namespace {

bool finite_point(const Vec2& p) {
  return std::isfinite(p.x()) && std::isfinite(p.y()) && std::abs(p.x()) <= kMaxCoordinate_m &&
         std::abs(p.y()) <= kMaxCoordinate_m;
}

double cross(const Vec2& a, const Vec2& b) {
  return a.x() * b.y() - a.y() * b.x();
}

// Orientation of c against the line a -> b: +1 left, -1 right, 0 collinear.
int orientation(const Vec2& a, const Vec2& b, const Vec2& c) {
  const double v = cross(b - a, c - a);
  return (v > 0.0) - (v < 0.0);
}

bool on_segment(const Vec2& a, const Vec2& b, const Vec2& p) {
  return std::min(a.x(), b.x()) <= p.x() && p.x() <= std::max(a.x(), b.x()) &&
         std::min(a.y(), b.y()) <= p.y() && p.y() <= std::max(a.y(), b.y());
}

const std::string kPointMessage = "must be a finite point [x, y] with |x|, |y| <= 1e6 m";

void validate_points(ConfigErrors& errors, const std::vector<Vec2>& points,
                     const std::string& key) {
  for (std::size_t i = 0; i < points.size(); ++i) {
    require(errors, finite_point(points[i]), key + "[" + std::to_string(i) + "]", kPointMessage);
  }
}

bool all_finite(const std::vector<Vec2>& points) {
  for (const Vec2& p : points) {
    if (!finite_point(p)) return false;
  }
  return true;
}

void validate_polygon(ConfigErrors& errors, const std::vector<Vec2>& points) {
  const std::size_t n = points.size();
  if (n < 3) {
    errors.push_back({"polygon", "needs at least 3 vertices, has " + std::to_string(n)});
    return;
  }
  validate_points(errors, points, "polygon");
  if (!all_finite(points)) return;
  // O(n^2) pair test: polygons are validated once, when the world is built.
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2& a = points[i];
    const Vec2& b = points[(i + 1) % n];
    if (a == b) {
      errors.push_back({"polygon[" + std::to_string((i + 1) % n) + "]",
                        "repeats vertex " + std::to_string(i) + " (a zero-length edge)"});
      return;
    }
    for (std::size_t j = i + 1; j < n; ++j) {
      if (j == i + 1 || (i == 0 && j == n - 1)) continue;  // neighbours share a vertex
      if (segments_intersect(a, b, points[j], points[(j + 1) % n])) {
        errors.push_back({"polygon[" + std::to_string(j) + "]",
                          "the edge from vertex " + std::to_string(j) +
                              " crosses the edge from vertex " + std::to_string(i) +
                              ": the polygon must be simple"});
        return;
      }
    }
  }
  // Adjacent edges folding back onto each other overlap without crossing at a non-shared point.
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2& a = points[i];
    const Vec2& b = points[(i + 1) % n];
    const Vec2& c = points[(i + 2) % n];
    if (orientation(a, b, c) == 0 && (b - a).dot(c - b) < 0.0) {
      errors.push_back({"polygon[" + std::to_string((i + 2) % n) + "]",
                        "folds back along the previous edge: the polygon must be simple"});
      return;
    }
  }
  require(errors, twice_signed_area(points) != 0.0, "polygon", "has zero area");
}

}  // namespace

double twice_signed_area(const std::vector<Vec2>& polygon) {
  double sum = 0.0;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    sum += cross(polygon[i], polygon[(i + 1) % polygon.size()]);
  }
  return sum;
}

bool segments_intersect(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const int o1 = orientation(a, b, c), o2 = orientation(a, b, d);
  const int o3 = orientation(c, d, a), o4 = orientation(c, d, b);
  if (o1 != o2 && o3 != o4) return true;
  return (o1 == 0 && on_segment(a, b, c)) || (o2 == 0 && on_segment(a, b, d)) ||
         (o3 == 0 && on_segment(c, d, a)) || (o4 == 0 && on_segment(c, d, b));
}

ConfigErrors validate(const ObstacleConfig& obstacle) {
  ConfigErrors errors;
  switch (obstacle.kind) {
    case ObstacleKind::disc:
      require(errors, finite_point(obstacle.center), "center", kPointMessage);
      require(errors,
              std::isfinite(obstacle.radius_m) && obstacle.radius_m > 0.0 &&
                  obstacle.radius_m <= kMaxCoordinate_m,
              "radius", "must be > 0 and <= 1e6 m");
      break;
    case ObstacleKind::polygon:
      validate_polygon(errors, obstacle.points);
      break;
    case ObstacleKind::wall:
      if (obstacle.points.size() < 2) {
        errors.push_back(
            {"wall", "needs at least 2 points, has " + std::to_string(obstacle.points.size())});
      } else {
        validate_points(errors, obstacle.points, "wall");
        for (std::size_t i = 1; i < obstacle.points.size(); ++i) {
          require(errors, obstacle.points[i] != obstacle.points[i - 1],
                  "wall[" + std::to_string(i) + "]",
                  "repeats point " + std::to_string(i - 1) + " (a zero-length segment)");
        }
      }
      require(errors,
              std::isfinite(obstacle.thickness_m) && obstacle.thickness_m > 0.0 &&
                  obstacle.thickness_m <= kMaxCoordinate_m,
              "thickness", "must be > 0 and <= 1e6 m");
      break;
  }
  return errors;
}

ConfigErrors validate(const WorldConfig& config) {
  ConfigErrors errors;
  if (config.bounds) {
    const Bounds& b = *config.bounds;
    require(errors, finite_point(b.min), "bounds[0]", kPointMessage);
    require(errors, finite_point(b.max), "bounds[1]", kPointMessage);
    require(errors, b.max.x() > b.min.x() && b.max.y() > b.min.y(), "bounds",
            "the upper corner must exceed the lower corner on both axes");
  }
  for (std::size_t i = 0; i < config.obstacles.size(); ++i) {
    const std::size_t first = errors.size();
    for (ConfigError& e : validate(config.obstacles[i])) errors.push_back(std::move(e));
    prefix_errors(errors, first, "obstacles[" + std::to_string(i) + "]");
  }
  return errors;
}

}  // namespace fleetform::world
