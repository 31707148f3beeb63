#include "fleetform/world/occupancy_grid.hpp"

#include <cmath>

namespace fleetform::world {

OccupancyGrid make_grid(const MapImage& image, const MapMetadata& metadata) {
  OccupancyGrid grid;
  grid.width = image.width;
  grid.height = image.height;
  grid.resolution_m = metadata.resolution_m;
  grid.origin = metadata.origin;
  grid.cells.assign(static_cast<std::size_t>(image.width) * image.height, kCellUnknown);
  const double occ_th = metadata.occupied_thresh, free_th = metadata.free_thresh;
  for (int r = 0; r < image.height; ++r) {
    const int row = image.height - 1 - r;  // image row 0 is the top of the map
    for (int c = 0; c < image.width; ++c) {
      const std::size_t i = static_cast<std::size_t>(r) * image.width + c;
      const double v = image.value[i];
      const double p = metadata.negate ? v / 255.0 : (255.0 - v) / 255.0;
      std::int8_t cell = kCellUnknown;
      if (metadata.mode == MapMode::scale && image.alpha[i] < 255) {
        cell = kCellUnknown;
      } else if (p > occ_th) {
        cell = kCellOccupied;
      } else if (p < free_th) {
        cell = kCellFree;
      } else if (metadata.mode == MapMode::scale) {
        const double ratio = occ_th > free_th ? (p - free_th) / (occ_th - free_th) : 0.0;
        cell = static_cast<std::int8_t>(1 + std::lround(98.0 * ratio));
      }
      grid.cells[static_cast<std::size_t>(row) * grid.width + c] = cell;
    }
  }
  return grid;
}

}  // namespace fleetform::world
