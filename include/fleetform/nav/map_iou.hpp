#pragma once
// How well a learned map matches the truth (docs/navigation.md): the intersection over union
// (Jaccard index) of the occupied cells.
#include "fleetform/world/occupancy_grid.hpp"
#include "fleetform/world/world.hpp"

namespace fleetform::nav {

/// The truth on the cells of `like` (same size, resolution and origin; cells replaced): a cell is
/// occupied (100) when the world's obstacles (or outer wall) come within half a cell of its
/// centre -- world.signed_distance(centre) <= resolution / 2, so walls thinner than a cell are
/// not missed -- and free (0) otherwise. Obstacle interiors count as occupied.
/// @pre like.width, like.height >= 0, resolution > 0. @throws std::invalid_argument otherwise.
world::OccupancyGrid rasterise(const world::World& world, const world::OccupancyGrid& like);

/// IoU of the occupied cells over the cells of `learned`: with A = the learned cells whose value
/// is >= 65 (occupied, as map_saver thresholds) and B = the learned cells whose centre falls in a
/// cell of `truth` with value >= 65 (a centre outside `truth` is not occupied), |A n B| / |A u B|,
/// and 1 when both are empty. Unknown and free cells count alike (not occupied); the grids may
/// differ in resolution, origin and yaw.
/// @pre both grids' cells.size() == width * height. @throws std::invalid_argument otherwise.
double map_iou(const world::OccupancyGrid& learned, const world::OccupancyGrid& truth);

/// map_iou(learned, rasterise(truth, learned)).
double map_iou(const world::OccupancyGrid& learned, const world::World& truth);

}  // namespace fleetform::nav
