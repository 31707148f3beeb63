#pragma once
// An occupancy grid as world geometry (docs/world.md): its obstacle cells (occupied, and unknown
// too when asked) are solid squares. Distance queries use two exact Euclidean distance transforms
// computed once (to the nearest solid cell, and to the nearest free cell for points inside);
// ray casting walks the cells along the ray (Amanatides and Woo's DDA). Outside the grid is free.
#include <cstdint>
#include <vector>

#include "fleetform/world/occupancy_grid.hpp"
#include "fleetform/world/primitives.hpp"

namespace fleetform::world {

class GridMap {
 public:
  GridMap() = default;
  /// Cells with value >= `occupied_from` are solid (100: occupied only; 1: also the scale mode's
  /// in-between cells); unknown (-1) cells are solid when `unknown_is_obstacle`.
  /// @pre grid.cells.size() == width * height, resolution > 0 and finite origin
  /// @throws std::invalid_argument otherwise.
  explicit GridMap(OccupancyGrid grid, bool unknown_is_obstacle = false, int occupied_from = 100);

  const OccupancyGrid& grid() const { return grid_; }
  bool empty() const { return grid_.cells.empty(); }
  bool solid(int col, int row) const {
    return solid_[static_cast<std::size_t>(row) * grid_.width + col] != 0;
  }
  /// Whether p (world frame) lies in a solid cell (cells are half-open squares).
  bool contains(const Vec2& p) const;
  /// Signed distance to the boundary of the solid cells and the nearest point on it. Exact (the
  /// distance to the union of squares) when the nearest solid (or, inside, free) cell is one
  /// of the nearest cells by centre distance of the query's cell or its 8 neighbours -- always
  /// within one cell diagonal of exact.
  NearestPoint nearest(const Vec2& p) const;
  /// First t in [0, max_range] where o + t d enters a solid cell, else kNoHit. @pre |d| = 1.
  double raycast(const Vec2& o, const Vec2& d, double max_range_m) const;

  /// World point -> continuous cell coordinates (col, row) of the map frame, and back.
  Vec2 to_cells(const Vec2& p) const;
  Vec2 to_world(const Vec2& cells) const;

 private:
  NearestPoint nearest_cell_surface(const Vec2& q, const std::vector<std::int32_t>& nearest,
                                    bool inside) const;

  OccupancyGrid grid_;
  double cos_ = 1.0, sin_ = 0.0, inv_res_ = 1.0;
  std::vector<std::uint8_t> solid_;
  std::vector<std::int32_t> nearest_solid_;  // per cell: index of the nearest solid cell, or -1
  std::vector<std::int32_t> nearest_free_;   // per cell: index of the nearest free cell, or -1
};

}  // namespace fleetform::world
