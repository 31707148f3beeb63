#include "fleetform/nav/ros_map_writer.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "fleetform/io/files.hpp"

namespace fleetform::nav {

namespace {

// map_saver's pixel values (trinary): p = (255 - v) / 255 is 0.004 (< free_thresh 0.196) for
// 254, 1 (> occupied_thresh 0.65) for 0 and 0.196 (neither) for 205.
constexpr unsigned char kPixelFree = 254;
constexpr unsigned char kPixelOccupied = 0;
constexpr unsigned char kPixelUnknown = 205;

// A YAML double-quoted scalar: a file name may hold ':' or '#' or begin with a character YAML
// reads otherwise.
std::string yaml_quoted(const std::string& text) {
  std::string out = "\"";
  for (const char ch : text) {
    if (ch == '"' || ch == '\\') out += '\\';
    out += ch;
  }
  return out + "\"";
}

}  // namespace

void write_ros_map(const std::filesystem::path& yaml_path, const world::OccupancyGrid& grid) {
  if (grid.width < 1 || grid.height < 1 ||
      grid.cells.size() != static_cast<std::size_t>(grid.width) * grid.height) {
    throw std::invalid_argument("write_ros_map: the grid must have width * height >= 1 cells");
  }
  if (!std::isfinite(grid.resolution_m) || !(grid.resolution_m > 0.0) || !grid.origin.allFinite()) {
    throw std::invalid_argument("write_ros_map: resolution must be > 0 and the origin finite");
  }
  std::filesystem::path image_path = yaml_path;
  image_path.replace_extension(".pgm");
  if (image_path == yaml_path)
    throw std::invalid_argument("write_ros_map: " + yaml_path.string() +
                                ": the map's YAML file cannot end in .pgm (the image's name)");

  std::string image = fmt::format("P5\n# CREATOR: fleetform {:.3f} m/pix\n{} {}\n255\n",
                                  grid.resolution_m, grid.width, grid.height);
  const std::size_t header = image.size();
  image.resize(header + grid.cells.size());
  for (int row = 0; row < grid.height; ++row) {
    // Image row 0 is the grid's top row (map_server's convention).
    const std::size_t out_row = header + static_cast<std::size_t>(grid.height - 1 - row) *
                                             static_cast<std::size_t>(grid.width);
    for (int col = 0; col < grid.width; ++col) {
      const int v = grid.at(col, row);
      const unsigned char pixel = v >= 0 && v <= kRosMapFreeUpTo ? kPixelFree
                                  : v >= kRosMapOccupiedFrom     ? kPixelOccupied
                                                                 : kPixelUnknown;
      image[out_row + col] = static_cast<char>(pixel);
    }
  }
  io::write_file(image_path, image);

  // {} is the shortest text that reads back as the same double.
  const std::string yaml = fmt::format(
      "image: {}\nmode: trinary\nresolution: {}\norigin: [{}, {}, {}]\nnegate: 0\n"
      "occupied_thresh: 0.65\nfree_thresh: 0.196\n",
      yaml_quoted(image_path.filename().string()), grid.resolution_m, grid.origin.x(),
      grid.origin.y(), grid.origin.z());
  io::write_file(yaml_path, yaml);
}

}  // namespace fleetform::nav
