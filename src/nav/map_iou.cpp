#include "fleetform/nav/map_iou.hpp"

#include <cmath>
#include <stdexcept>

#include "fleetform/nav/ros_map_writer.hpp"

namespace fleetform::nav {

namespace {

void check(const world::OccupancyGrid& g, const char* what) {
  if (g.width < 0 || g.height < 0 ||
      g.cells.size() != static_cast<std::size_t>(g.width) * static_cast<std::size_t>(g.height) ||
      !std::isfinite(g.resolution_m) || !(g.resolution_m > 0.0) || !g.origin.allFinite()) {
    throw std::invalid_argument(std::string("map_iou: the ") + what +
                                " grid needs width * height cells, resolution > 0 and a finite "
                                "origin");
  }
}

// World position of a cell's centre (translation, then yaw, as world::OccupancyGrid says).
Vec2 cell_centre(const world::OccupancyGrid& g, int col, int row) {
  const Vec2 local = g.resolution_m * Vec2(col + 0.5, row + 0.5);
  const double c = std::cos(g.origin.z()), s = std::sin(g.origin.z());
  return g.origin.head<2>() + Vec2(c * local.x() - s * local.y(), s * local.x() + c * local.y());
}

bool occupied_at(const world::OccupancyGrid& g, const Vec2& p) {
  const Vec2 d = p - g.origin.head<2>();
  const double c = std::cos(g.origin.z()), s = std::sin(g.origin.z());
  const Vec2 local(c * d.x() + s * d.y(), -s * d.x() + c * d.y());
  const double col = std::floor(local.x() / g.resolution_m);
  const double row = std::floor(local.y() / g.resolution_m);
  if (col < 0.0 || row < 0.0 || col >= g.width || row >= g.height) return false;
  return g.at(static_cast<int>(col), static_cast<int>(row)) >= kRosMapOccupiedFrom;
}

}  // namespace

world::OccupancyGrid rasterise(const world::World& world, const world::OccupancyGrid& like) {
  if (like.width < 0 || like.height < 0 || !std::isfinite(like.resolution_m) ||
      !(like.resolution_m > 0.0) || !like.origin.allFinite()) {
    throw std::invalid_argument("rasterise: the grid needs a size, resolution > 0 and an origin");
  }
  world::OccupancyGrid out = like;
  out.cells.assign(static_cast<std::size_t>(like.width) * like.height, world::kCellFree);
  const double half = 0.5 * like.resolution_m;
  for (int row = 0; row < like.height; ++row) {
    for (int col = 0; col < like.width; ++col) {
      if (world.signed_distance(cell_centre(like, col, row)) <= half) {
        out.cells[static_cast<std::size_t>(row) * like.width + col] = world::kCellOccupied;
      }
    }
  }
  return out;
}

double map_iou(const world::OccupancyGrid& learned, const world::OccupancyGrid& truth) {
  check(learned, "learned");
  check(truth, "truth");
  long long both = 0, either = 0;
  for (int row = 0; row < learned.height; ++row) {
    for (int col = 0; col < learned.width; ++col) {
      const bool a = learned.at(col, row) >= kRosMapOccupiedFrom;
      const bool b = occupied_at(truth, cell_centre(learned, col, row));
      both += a && b;
      either += a || b;
    }
  }
  return either == 0 ? 1.0 : static_cast<double>(both) / static_cast<double>(either);
}

double map_iou(const world::OccupancyGrid& learned, const world::World& truth) {
  check(learned, "learned");
  return map_iou(learned, rasterise(truth, learned));
}

}  // namespace fleetform::nav
