#pragma once
// The occupied cells of an occupancy map as runs along its rows, shared by the map figure, the
// replay and the videos (each draws a run as one rectangle in the map frame).
#include <vector>

#include "fleetform/world/occupancy_grid.hpp"

namespace fleetform::plot::detail {

/// Cells [first_col, end_col) of row `row` are occupied (value >= world::kCellOccupied).
struct OccupiedRun {
  int row, first_col, end_col;
};

/// Every maximal run of occupied cells, row by row from the bottom, left to right.
inline std::vector<OccupiedRun> occupied_runs(const world::OccupancyGrid& grid) {
  std::vector<OccupiedRun> runs;
  for (int row = 0; row < grid.height; ++row) {
    for (int col = 0; col < grid.width;) {
      if (grid.at(col, row) < world::kCellOccupied) {
        ++col;
        continue;
      }
      const int first = col;
      while (col < grid.width && grid.at(col, row) >= world::kCellOccupied) ++col;
      runs.push_back({row, first, col});
    }
  }
  return runs;
}

}  // namespace fleetform::plot::detail
