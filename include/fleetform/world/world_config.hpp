#pragma once
// The geometry of a world (docs/world.md): obstacles of three kinds -- discs, simple polygons and
// walls (polylines with a thickness) -- and an optional axis-aligned outer wall (`bounds`, inside
// free). Plain structs with defaults; validate() lists every problem with its key path, e.g.
// `obstacles[3].polygon[2]`, that the scenario reader prefixes with the file location.
#include <array>
#include <optional>
#include <string_view>
#include <utility>
#include <vector>

#include "fleetform/common/config_error.hpp"
#include "fleetform/common/named_enum.hpp"
#include "fleetform/common/types.hpp"

namespace fleetform::world {

enum class ObstacleKind { disc, polygon, wall };

/// One obstacle; only the fields of its `kind` are read.
///   disc:    `center`, `radius_m` > 0
///   polygon: `points`, >= 3 finite vertices of a simple polygon (no self-intersection, non-zero
///            area), either orientation, convex or not; the interior is the obstacle
///   wall:    `points`, a polyline of >= 2 points without zero-length segments, and
///            `thickness_m` > 0: every point within thickness/2 of the polyline (so the ends and
///            joints are rounded)
struct ObstacleConfig {
  ObstacleKind kind = ObstacleKind::disc;
  Vec2 center = Vec2::Zero();  // m (disc)
  double radius_m = 0.5;       // m (disc)
  std::vector<Vec2> points;    // m (polygon vertices, wall polyline)
  double thickness_m = 0.1;    // m (wall)
};

/// An outer wall along the axis-aligned rectangle [min, max]: inside is free, outside is solid.
struct Bounds {
  Vec2 min = Vec2::Zero();  // m
  Vec2 max = Vec2::Zero();  // m, > min on both axes
};

struct WorldConfig {
  std::optional<Bounds> bounds;
  std::vector<ObstacleConfig> obstacles;
};

/// Coordinates and lengths must be finite and within this (the scenario limit of the world).
inline constexpr double kMaxCoordinate_m = 1e6;

/// Every problem of `obstacle`, keys relative to it (`polygon[2]`, `radius`, `wall[1]`, ...).
ConfigErrors validate(const ObstacleConfig& obstacle);
/// Every problem of `config`: `bounds`, `obstacles[i].<key>`.
ConfigErrors validate(const WorldConfig& config);

/// Twice the signed area of a polygon (> 0 counter-clockwise), shoelace formula.
double twice_signed_area(const std::vector<Vec2>& polygon);

/// Whether edges (a, b) and (c, d) share a point (touching and collinear overlap count).
bool segments_intersect(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d);

}  // namespace fleetform::world

template <>
struct fleetform::EnumNames<fleetform::world::ObstacleKind> {
  static constexpr std::array<std::pair<fleetform::world::ObstacleKind, std::string_view>, 3>
      values{{{fleetform::world::ObstacleKind::disc, "disc"},
              {fleetform::world::ObstacleKind::polygon, "polygon"},
              {fleetform::world::ObstacleKind::wall, "wall"}}};
};
