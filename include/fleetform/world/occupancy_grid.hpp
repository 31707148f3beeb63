#pragma once
// Occupancy-grid maps in the ROS map_server format (docs/world.md): a YAML file with `image`,
// `resolution`, `origin: [x, y, yaw]`, `negate`, `occupied_thresh`, `free_thresh` and `mode`
// beside a PGM or PNG image (path relative to the YAML file). Cells hold ROS OccupancyGrid values:
// 100 occupied, 0 free, -1 unknown, and in `scale` mode 1..99 between the thresholds.
#include <array>
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "fleetform/common/named_enum.hpp"
#include "fleetform/common/types.hpp"

namespace fleetform::world {

/// How pixel values become cell values (map_server's `mode`). `raw` is recognised and refused.
enum class MapMode { trinary, scale, raw };

inline constexpr std::int8_t kCellFree = 0;
inline constexpr std::int8_t kCellOccupied = 100;
inline constexpr std::int8_t kCellUnknown = -1;

/// The YAML keys of a map (map_server's defaults where it has them).
struct MapMetadata {
  std::filesystem::path image;  // resolved against the YAML file's folder
  double resolution_m = 0.05;   // m per cell, > 0
  Vec3 origin = Vec3::Zero();   // pose [x m, y m, yaw rad] of the lower-left pixel's corner
  bool negate = false;
  double occupied_thresh = 0.65;
  double free_thresh = 0.196;
  MapMode mode = MapMode::trinary;
};

/// A map as cells. Cell (col, row) covers [col, col + 1) x [row, row + 1) resolutions of the map
/// frame, row 0 at the BOTTOM (lowest y; image row 0 is the top, as in map_server); the map frame
/// is placed in the world by `origin` (translation, then yaw).
struct OccupancyGrid {
  int width = 0;   // columns
  int height = 0;  // rows
  double resolution_m = 0.05;
  Vec3 origin = Vec3::Zero();
  std::vector<std::int8_t> cells;  // row-major from the bottom row, width * height

  std::int8_t at(int col, int row) const {
    return cells[static_cast<std::size_t>(row) * width + col];
  }
};

/// A map file that cannot be used: the message starts with the file (and line:column for YAML).
struct MapError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// An 8-bit image as map_server sees it: per pixel the mean of the colour channels and the alpha
/// (255 when the image has none), row 0 at the top.
struct MapImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> value;  // width * height, mean of the colour channels
  std::vector<std::uint8_t> alpha;  // width * height
};

/// Reads the YAML of a map. @throws MapError (file:line:column: key: message) for a missing or
/// unreadable file, YAML syntax, unknown, missing or bad keys, `mode: raw`.
MapMetadata read_map_metadata(const std::filesystem::path& yaml_path);

/// Reads a PGM/PPM/PAM image (netpbm) or a PNG image (libpng), chosen by the file's content.
/// @throws MapError (file: message) for a missing, unreadable or malformed file, another format,
/// or an image larger than 2^28 pixels.
MapImage read_map_image(const std::filesystem::path& image_path);

/// map_server's thresholding: p = (255 - v)/255 (v/255 with negate); occupied when
/// p > occupied_thresh, free when p < free_thresh, else unknown (trinary) or
/// 1 + 98 (p - free)/(occupied - free) rounded (scale); in scale mode a pixel with alpha < 255 is
/// unknown. Image row 0 becomes the top row of the grid.
OccupancyGrid make_grid(const MapImage& image, const MapMetadata& metadata);

/// read_map_metadata + read_map_image + make_grid. @throws MapError.
OccupancyGrid load_map(const std::filesystem::path& yaml_path);

}  // namespace fleetform::world

template <>
struct fleetform::EnumNames<fleetform::world::MapMode> {
  static constexpr std::array<std::pair<fleetform::world::MapMode, std::string_view>, 3> values{
      {{fleetform::world::MapMode::trinary, "trinary"},
       {fleetform::world::MapMode::scale, "scale"},
       {fleetform::world::MapMode::raw, "raw"}}};
};
