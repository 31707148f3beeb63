#include "fleetform/world/grid_map.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "fleetform/world/distance_transform.hpp"

namespace fleetform::world {

GridMap::GridMap(OccupancyGrid grid, bool unknown_is_obstacle, int occupied_from)
    : grid_(std::move(grid)) {
  const std::size_t n = static_cast<std::size_t>(std::max(grid_.width, 0)) *
                        static_cast<std::size_t>(std::max(grid_.height, 0));
  if (grid_.width < 0 || grid_.height < 0 || grid_.cells.size() != n ||
      !(grid_.resolution_m > 0.0) || !std::isfinite(grid_.resolution_m) ||
      !grid_.origin.allFinite()) {
    throw std::invalid_argument(
        "GridMap: the grid needs width * height cells, a resolution > 0 and a finite origin");
  }
  cos_ = std::cos(grid_.origin.z());
  sin_ = std::sin(grid_.origin.z());
  inv_res_ = 1.0 / grid_.resolution_m;
  solid_.resize(n);
  std::vector<std::uint8_t> free(n);
  for (std::size_t i = 0; i < n; ++i) {
    const int v = grid_.cells[i];
    solid_[i] = v >= occupied_from || (unknown_is_obstacle && v == kCellUnknown);
    free[i] = !solid_[i];
  }
  std::vector<double> squared(n);
  nearest_solid_.resize(n);
  nearest_free_.resize(n);
  distance_transform(solid_, grid_.width, grid_.height, squared, nearest_solid_);
  distance_transform(free, grid_.width, grid_.height, squared, nearest_free_);
}

Vec2 GridMap::to_cells(const Vec2& p) const {
  const Vec2 r = p - grid_.origin.head<2>();
  return Vec2(cos_ * r.x() + sin_ * r.y(), -sin_ * r.x() + cos_ * r.y()) * inv_res_;
}

Vec2 GridMap::to_world(const Vec2& q) const {
  const Vec2 m = q * grid_.resolution_m;
  return grid_.origin.head<2>() + Vec2(cos_ * m.x() - sin_ * m.y(), sin_ * m.x() + cos_ * m.y());
}

bool GridMap::contains(const Vec2& p) const {
  if (empty()) return false;
  const Vec2 q = to_cells(p);
  const double c = std::floor(q.x()), r = std::floor(q.y());
  if (c < 0 || r < 0 || c >= grid_.width || r >= grid_.height) return false;
  return solid(static_cast<int>(c), static_cast<int>(r));
}

NearestPoint GridMap::nearest_cell_surface(const Vec2& q, const std::vector<std::int32_t>& nearest,
                                           bool inside) const {
  // Candidates: the nearest target cell (by centre) of the query's cell and its 8 neighbours;
  // among them the square whose closest point is nearest to q (distances in cells).
  const int c0 = std::clamp(static_cast<int>(std::floor(q.x())), 0, grid_.width - 1);
  const int r0 = std::clamp(static_cast<int>(std::floor(q.y())), 0, grid_.height - 1);
  double best = kNoHit;
  Vec2 best_point = q;
  for (int r = std::max(r0 - 1, 0); r <= std::min(r0 + 1, grid_.height - 1); ++r) {
    for (int c = std::max(c0 - 1, 0); c <= std::min(c0 + 1, grid_.width - 1); ++c) {
      const std::int32_t target = nearest[static_cast<std::size_t>(r) * grid_.width + c];
      if (target < 0) continue;
      const double tc = target % grid_.width, tr = target / grid_.width;
      Vec2 point(std::clamp(q.x(), tc, tc + 1.0), std::clamp(q.y(), tr, tr + 1.0));
      const double d2 = (point - q).squaredNorm();
      if (d2 < best) {
        best = d2;
        best_point = point;
      }
    }
  }
  if (inside) {
    // Outside the grid is free too: the rectangle's border may be nearer than any free cell.
    const double border[4] = {q.x(), grid_.width - q.x(), q.y(), grid_.height - q.y()};
    const int k = static_cast<int>(std::min_element(border, border + 4) - border);
    if (border[k] * border[k] < best) {
      best = border[k] * border[k];
      best_point = q;
      if (k < 2)
        best_point.x() = k == 0 ? 0.0 : grid_.width;
      else
        best_point.y() = k == 2 ? 0.0 : grid_.height;
    }
  }
  NearestPoint out;
  if (best == kNoHit) {
    out.signed_distance_m = inside ? -kNoHit : kNoHit;
    out.point = to_world(q);
    return out;
  }
  const double d = std::sqrt(best) * grid_.resolution_m;
  out.signed_distance_m = inside ? -d : d;
  out.point = to_world(best_point);
  return out;
}

NearestPoint GridMap::nearest(const Vec2& p) const {
  if (empty()) return NearestPoint{kNoHit, p};
  const bool inside = contains(p);
  NearestPoint out =
      nearest_cell_surface(to_cells(p), inside ? nearest_free_ : nearest_solid_, inside);
  if (out.signed_distance_m == kNoHit) out.point = p;
  return out;
}

double GridMap::raycast(const Vec2& o, const Vec2& d, double max_range_m) const {
  if (empty() || !(max_range_m >= 0.0)) return kNoHit;
  const Vec2 q = to_cells(o);
  const Vec2 dir(cos_ * d.x() + sin_ * d.y(), -sin_ * d.x() + cos_ * d.y());  // unit, map frame
  const double max_t = max_range_m * inv_res_;                                // in cells
  // Clip the ray to the grid rectangle (slab method) so the walk starts inside it.
  double t0 = 0.0, t1 = max_t;
  const double lo[2] = {0.0, 0.0},
               hi[2] = {static_cast<double>(grid_.width), static_cast<double>(grid_.height)};
  for (int a = 0; a < 2; ++a) {
    if (dir[a] == 0.0) {
      if (q[a] < lo[a] || q[a] >= hi[a]) return kNoHit;
    } else {
      double ta = (lo[a] - q[a]) / dir[a], tb = (hi[a] - q[a]) / dir[a];
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
    }
  }
  if (t0 > t1) return kNoHit;
  const Vec2 start = q + t0 * dir;
  int cell[2] = {std::clamp(static_cast<int>(std::floor(start.x())), 0, grid_.width - 1),
                 std::clamp(static_cast<int>(std::floor(start.y())), 0, grid_.height - 1)};
  int step[2];
  double next[2], delta[2];
  for (int a = 0; a < 2; ++a) {
    if (dir[a] > 0.0) {
      step[a] = 1;
      next[a] = (cell[a] + 1 - q[a]) / dir[a];
      delta[a] = 1.0 / dir[a];
    } else if (dir[a] < 0.0) {
      step[a] = -1;
      next[a] = (cell[a] - q[a]) / dir[a];
      delta[a] = -1.0 / dir[a];
    } else {
      step[a] = 0;
      next[a] = kNoHit;
      delta[a] = kNoHit;
    }
  }
  double t = t0;
  while (t <= t1) {
    if (solid(cell[0], cell[1])) return t * grid_.resolution_m;
    const int a = next[0] < next[1] ? 0 : 1;
    t = next[a];
    next[a] += delta[a];
    cell[a] += step[a];
    if (cell[a] < 0 || cell[a] >= (a == 0 ? grid_.width : grid_.height)) break;
  }
  return kNoHit;
}

}  // namespace fleetform::world
