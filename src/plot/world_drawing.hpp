#pragma once
// The world's polygons, walls and bounds on the map figure (world_drawing.cpp).
#include <span>
#include <vector>

#include "fleetform/plot/run_data.hpp"
#include "fleetform/world/occupancy_grid.hpp"
#include "plot/figure_kit.hpp"
#include "plot/map_runs.hpp"

namespace fleetform::plot::detail {

/// Polygons filled like the discs, walls as their thick polylines (a quad per segment, a disc at
/// every point: the rounded ends and joints of docs/world.md), the occupied cells of the map, the
/// bounds as a frame. Adds the
/// obstacle legend entry when there are shapes but no discs (draw_obstacles adds it for discs).
void draw_world_shapes(Page& page, const RunData& run, std::vector<LegendEntry>& legend);

/// Each run of cells of `grid` (cell_runs) as one rectangle filled with the current colour, placed
/// by the map's origin (translation, then yaw): the world's map and the learned one.
void fill_cell_runs(Page& page, const world::OccupancyGrid& grid,
                    std::span<const OccupiedRun> runs);

}  // namespace fleetform::plot::detail
