#pragma once
// Writing an occupancy grid as a ROS map_server map (docs/navigation.md), the way ROS's
// map_saver does in its default trinary mode: `<name>.yaml` beside `<name>.pgm` (binary 8-bit
// PGM, top row first), cells 0..25 -> 254 (free), 65..100 -> 0 (occupied), the rest (-1 unknown
// and 26..64) -> 205 (unknown), and the YAML keys image, mode, resolution, origin, negate: 0,
// occupied_thresh: 0.65, free_thresh: 0.196, which make world::load_map read the same cells back.
#include <filesystem>

#include "fleetform/world/occupancy_grid.hpp"

namespace fleetform::nav {

/// Cell values at or below this are written free, at or above kRosMapOccupiedFrom occupied
/// (map_saver's threshold_free and threshold_occupied).
inline constexpr int kRosMapFreeUpTo = 25;
inline constexpr int kRosMapOccupiedFrom = 65;

/// Writes `yaml_path` and the image beside it, named as the YAML file with the extension `.pgm`
/// (map.yaml -> map.pgm); the image is written first, so a YAML file always has its image.
/// The origin's yaw is written as it is (map_saver writes the grid's yaw).
/// @pre grid.width, grid.height >= 1, grid.cells.size() == width * height, resolution > 0 and
///      finite origin; yaml_path does not end in .pgm. @throws std::invalid_argument otherwise,
///      io::WriteError (naming the file) when a file cannot be written.
void write_ros_map(const std::filesystem::path& yaml_path, const world::OccupancyGrid& grid);

}  // namespace fleetform::nav
