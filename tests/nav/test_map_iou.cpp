// Map IoU on analytic cases, the rasterised truth of a world, and a map learned with the lidar.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "fleetform/nav/log_odds_grid.hpp"
#include "fleetform/nav/map_iou.hpp"
#include "fleetform/world/lidar.hpp"

namespace fleetform::nav {
namespace {

world::OccupancyGrid blank(int w, int h, double res = 1.0) {
  world::OccupancyGrid g;
  g.width = w;
  g.height = h;
  g.resolution_m = res;
  g.cells.assign(static_cast<std::size_t>(w) * h, world::kCellFree);
  return g;
}

void set(world::OccupancyGrid& g, int col, int row, std::int8_t v) {
  g.cells[static_cast<std::size_t>(row) * g.width + col] = v;
}

TEST(MapIou, CountsOccupiedCellsOnlyAsIntersectionOverUnion) {
  world::OccupancyGrid a = blank(4, 4), b = blank(4, 4);
  EXPECT_EQ(map_iou(a, b), 1.0);  // nothing occupied in either
  set(a, 0, 0, 100);
  set(a, 1, 0, 100);
  set(a, 2, 0, 100);
  set(b, 1, 0, 100);
  set(b, 2, 0, 100);
  set(b, 3, 0, 100);
  set(a, 3, 3, -1);  // unknown counts as not occupied
  EXPECT_DOUBLE_EQ(map_iou(a, b), 2.0 / 4.0);
  EXPECT_DOUBLE_EQ(map_iou(a, a), 1.0);
  world::OccupancyGrid c = blank(4, 4);
  set(c, 0, 3, 100);
  EXPECT_EQ(map_iou(a, c), 0.0);
  set(a, 0, 3, 64);  // below map_saver's occupied threshold
  EXPECT_EQ(map_iou(a, c), 0.0);
}

TEST(MapIou, SamplesATruthOfAnotherResolutionAndOrigin) {
  // Truth: 2 x 2 cells of 1 m, the right column occupied; learned: 4 x 4 cells of 0.5 m, same
  // place, the right half occupied but one cell.
  world::OccupancyGrid truth = blank(2, 2, 1.0);
  set(truth, 1, 0, 100);
  set(truth, 1, 1, 100);
  world::OccupancyGrid learned = blank(4, 4, 0.5);
  for (int row = 0; row < 4; ++row)
    for (int col = 2; col < 4; ++col) set(learned, col, row, 100);
  set(learned, 3, 3, 0);
  EXPECT_DOUBLE_EQ(map_iou(learned, truth), 7.0 / 8.0);
  // The truth moved 1 m to the right: only its left column overlaps the learned right half.
  truth.origin.x() = 1.0;
  EXPECT_DOUBLE_EQ(map_iou(learned, truth), 0.0);
}

TEST(MapIou, RasterisesAWorldWithinHalfACell) {
  world::WorldConfig config;
  world::ObstacleConfig disc;
  disc.center = Vec2(2.0, 2.0);
  disc.radius_m = 0.3;
  config.obstacles.push_back(disc);
  const world::World w(config);
  const world::OccupancyGrid truth = rasterise(w, blank(4, 4, 1.0));
  // Centres (x + 0.5, y + 0.5): the four around (2, 2) are 0.707 m from the centre, 0.407 m from
  // the disc, <= 0.5: occupied; the others are farther.
  for (int row = 0; row < 4; ++row) {
    for (int col = 0; col < 4; ++col) {
      const bool expected = (col == 1 || col == 2) && (row == 1 || row == 2);
      EXPECT_EQ(truth.at(col, row) == world::kCellOccupied, expected) << col << "," << row;
    }
  }
  world::OccupancyGrid learned = blank(4, 4, 1.0);
  set(learned, 1, 1, 100);
  EXPECT_DOUBLE_EQ(map_iou(learned, w), 1.0 / 4.0);
}

TEST(MapIou, AMapLearnedInARoomMatchesItsWalls) {
  // A 6 m x 4 m room (the outer wall) mapped from three poses with a 360-beam lidar.
  world::WorldConfig config;
  config.bounds = world::Bounds{Vec2(0.0, 0.0), Vec2(6.0, 4.0)};
  const world::World w(config);
  LogOddsConfig lc;
  lc.resolution_m = 0.1;
  lc.width = 61;
  lc.height = 41;
  lc.origin = Vec2(-0.02, -0.02);  // no cell centre exactly half a cell from a wall
  LogOddsGrid grid(lc);
  world::LidarConfig lidar;
  lidar.range_noise_m = 0.0;
  std::vector<double> angles(lidar.beams), ranges(lidar.beams);
  for (int k = 0; k < lidar.beams; ++k) angles[k] = world::beam_angle_rad(lidar, k);
  const world::BodyIndex no_bodies;
  Rng rng(3);
  for (const Vec3& pose : {Vec3(1.5, 2.0, 0.0), Vec3(3.0, 2.0, 1.0), Vec3(4.5, 1.9, 2.0)}) {
    world::scan(w, no_bodies, pose, -1, lidar, rng, ranges);
    grid.integrate_scan(pose, angles, ranges, lidar.range_m);
  }
  const world::OccupancyGrid learned = grid.to_occupancy_grid();
  const double iou = map_iou(learned, w);
  // The truth is the ring of cells holding the walls (centres 0.03 m from them, the next ones
  // 0.07 m); the beams end on the walls, in that ring.
  EXPECT_GT(iou, 0.9);
  // Ignoring the walls scores zero.
  world::OccupancyGrid empty = blank(61, 41, 0.1);
  empty.origin = Vec3(-0.02, -0.02, 0.0);
  EXPECT_EQ(map_iou(empty, w), 0.0);
}

}  // namespace
}  // namespace fleetform::nav
