#pragma once
// The occupied (or any other class of) cells of an occupancy map as runs along its rows, shared by
// the map figure, the replay and the videos (each draws a run as one rectangle in the map frame).
#include <cstdint>
#include <vector>

#include "fleetform/world/occupancy_grid.hpp"

namespace fleetform::plot::detail {

/// Cells [first_col, end_col) of row `row` are occupied (value >= world::kCellOccupied).
struct OccupiedRun {
  int row, first_col, end_col;
};

/// Every maximal run of cells whose value satisfies `keep`, row by row from the bottom, left to
/// right.
template <class Keep>
std::vector<OccupiedRun> cell_runs(const world::OccupancyGrid& grid, Keep keep) {
  std::vector<OccupiedRun> runs;
  for (int row = 0; row < grid.height; ++row) {
    for (int col = 0; col < grid.width;) {
      if (!keep(grid.at(col, row))) {
        ++col;
        continue;
      }
      const int first = col;
      while (col < grid.width && keep(grid.at(col, row))) ++col;
      runs.push_back({row, first, col});
    }
  }
  return runs;
}

/// Every maximal run of occupied cells, row by row from the bottom, left to right.
inline std::vector<OccupiedRun> occupied_runs(const world::OccupancyGrid& grid) {
  return cell_runs(grid, [](std::int8_t v) { return v >= world::kCellOccupied; });
}

}  // namespace fleetform::plot::detail
