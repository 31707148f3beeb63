// The exact EDT against brute force on random grids, and the grid map's queries.
#include <gtest/gtest.h>

#include <cmath>

#include "fleetform/common/rng.hpp"
#include "fleetform/world/distance_transform.hpp"
#include "fleetform/world/grid_map.hpp"
#include "fleetform/world/world.hpp"

namespace fleetform::world {
namespace {

TEST(DistanceTransform, ExactAgainstBruteForceOnRandomGrids) {
  Rng rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    const int w = 1 + static_cast<int>(rng.uniform() * 40),
              h = 1 + static_cast<int>(rng.uniform() * 30);
    const double density = trial == 0 ? 0.0 : rng.uniform(0.002, 0.4);
    std::vector<std::uint8_t> site(static_cast<std::size_t>(w) * h);
    for (auto& s : site) s = rng.uniform() < density;
    std::vector<double> d2(site.size());
    std::vector<std::int32_t> nearest(site.size());
    distance_transform(site, w, h, d2, nearest);
    for (int i = 0; i < w * h; ++i) {
      double brute = kNoHit;
      for (int j = 0; j < w * h; ++j) {
        if (!site[j]) continue;
        const double dx = i % w - j % w, dy = i / w - j / w;
        brute = std::min(brute, dx * dx + dy * dy);
      }
      ASSERT_EQ(d2[i], brute) << "trial " << trial << " cell " << i;
      if (brute == kNoHit) {
        EXPECT_EQ(nearest[i], -1);
      } else {
        ASSERT_GE(nearest[i], 0);
        EXPECT_TRUE(site[nearest[i]]);
        const double dx = i % w - nearest[i] % w, dy = i / w - nearest[i] / w;
        EXPECT_EQ(dx * dx + dy * dy, brute);
      }
    }
  }
}

TEST(DistanceTransform, RefusesMismatchedSpans) {
  std::vector<std::uint8_t> site(6);
  std::vector<double> d2(5);
  std::vector<std::int32_t> nearest(6);
  EXPECT_THROW(distance_transform(site, 3, 2, d2, nearest), std::invalid_argument);
}

OccupancyGrid random_grid(Rng& rng, int w, int h, double density, const Vec3& origin) {
  OccupancyGrid g;
  g.width = w;
  g.height = h;
  g.resolution_m = 0.1;
  g.origin = origin;
  g.cells.resize(static_cast<std::size_t>(w) * h);
  for (auto& c : g.cells) c = rng.uniform() < density ? kCellOccupied : kCellFree;
  return g;
}

// Distance from p (cell coordinates) to the union of the solid squares, and to the free ones.
double brute_cells_distance(const GridMap& m, const Vec2& q, bool to_solid) {
  double best = kNoHit;
  const OccupancyGrid& g = m.grid();
  for (int r = 0; r < g.height; ++r) {
    for (int c = 0; c < g.width; ++c) {
      if (m.solid(c, r) != to_solid) continue;
      const Vec2 x(std::clamp(q.x(), double(c), c + 1.0), std::clamp(q.y(), double(r), r + 1.0));
      best = std::min(best, (x - q).norm());
    }
  }
  if (!to_solid) {  // outside the grid is free
    best = std::min({best, q.x(), g.width - q.x(), q.y(), g.height - q.y()});
  }
  return best * g.resolution_m;
}

TEST(GridMap, DistanceWithinACellOfTheSquaresAndExactMostly) {
  Rng rng(5);
  const GridMap m(random_grid(rng, 30, 20, 0.08, Vec3(1.0, -2.0, 0.4)));
  int exact = 0;
  for (int i = 0; i < 400; ++i) {
    const Vec2 p = m.to_world(Vec2(rng.uniform(-3, 33), rng.uniform(-3, 23)));
    const Vec2 q = m.to_cells(p);
    const bool inside = m.contains(p);
    const double brute = brute_cells_distance(m, q, !inside) * (inside ? -1.0 : 1.0);
    const NearestPoint n = m.nearest(p);
    EXPECT_NEAR(n.signed_distance_m, brute, std::sqrt(2.0) * 0.1 + 1e-12) << i;
    EXPECT_GE(std::abs(n.signed_distance_m), std::abs(brute) - 1e-12) << i;  // an actual point
    EXPECT_NEAR((n.point - p).norm(), std::abs(n.signed_distance_m), 1e-9);
    exact += std::abs(n.signed_distance_m - brute) < 1e-9;
  }
  EXPECT_GT(exact, 380);
}

TEST(GridMap, RaycastEntersTheFirstSolidCell) {
  OccupancyGrid g;
  g.width = 10;
  g.height = 5;
  g.resolution_m = 0.5;
  g.origin = Vec3(-1.0, -1.0, 0.0);
  g.cells.assign(50, kCellFree);
  g.cells[2 * 10 + 7] = kCellOccupied;  // col 7, row 2: x in [2.5, 3), y in [0, 0.5)
  g.cells[4 * 10 + 0] = kCellUnknown;   // col 0, row 4
  const GridMap m(g);
  EXPECT_DOUBLE_EQ(m.raycast(Vec2(0, 0.25), Vec2(1, 0), 10.0), 2.5);
  EXPECT_DOUBLE_EQ(m.raycast(Vec2(-5, 0.25), Vec2(1, 0), 10.0), 7.5);  // from outside the grid
  EXPECT_EQ(m.raycast(Vec2(0, 0.25), Vec2(1, 0), 2.4), kNoHit);
  EXPECT_EQ(m.raycast(Vec2(2.7, 0.2), Vec2(0, 1), 10.0), 0.0);  // inside
  EXPECT_NEAR(m.raycast(Vec2(2.75, 3.0), Vec2(0, -1), 10.0), 2.5, 1e-12);
  EXPECT_EQ(m.raycast(Vec2(-0.75, 0.0), Vec2(0, 1), 10.0), kNoHit);  // unknown is free here
  const GridMap with_unknown(g, true);
  EXPECT_DOUBLE_EQ(with_unknown.raycast(Vec2(-0.75, 0.0), Vec2(0, 1), 10.0), 1.0);
  // A diagonal ray onto the cell's corner.
  EXPECT_NEAR(m.raycast(Vec2(1.5, -1.0), Vec2(1, 1).normalized(), 10.0), std::sqrt(2.0), 1e-12);
}

TEST(GridMap, RaycastMatchesAFineMarchWithYaw) {
  Rng rng(9);
  const GridMap m(random_grid(rng, 25, 25, 0.05, Vec3(0.3, 0.2, -0.7)));
  for (int i = 0; i < 300; ++i) {
    const Vec2 o = m.to_world(Vec2(rng.uniform(-2, 27), rng.uniform(-2, 27)));
    const double a = rng.uniform(-kPi, kPi);
    const Vec2 d(std::cos(a), std::sin(a));
    const double t = m.raycast(o, d, 3.0);
    double brute = kNoHit;
    for (double s = 0.0; s <= 3.0; s += 1e-4) {
      if (m.contains(o + s * d)) {
        brute = s;
        break;
      }
    }
    if (brute == kNoHit) {
      EXPECT_TRUE(t == kNoHit || t > 3.0 - 1e-4) << i;  // or a corner touched between samples
    } else {
      EXPECT_LE(t, brute + 1e-9) << i;
      EXPECT_GE(t, brute - 1.5e-4) << i;
    }
  }
}

TEST(GridMap, InAWorldWithOtherObstacles) {
  OccupancyGrid g;
  g.width = 4;
  g.height = 4;
  g.resolution_m = 1.0;
  g.cells.assign(16, kCellFree);
  g.cells[1 * 4 + 2] = kCellOccupied;  // [2, 3) x [1, 2)
  WorldConfig c;
  ObstacleConfig disc;
  disc.center = Vec2(10, 1.5);
  disc.radius_m = 1.0;
  c.obstacles.push_back(disc);
  const World w(c, GridMap(g));
  EXPECT_DOUBLE_EQ(w.raycast(Vec2(0, 1.5), Vec2(1, 0), 20.0), 2.0);
  EXPECT_DOUBLE_EQ(w.raycast(Vec2(3.5, 1.5), Vec2(1, 0), 20.0), 5.5);
  EXPECT_DOUBLE_EQ(w.signed_distance(Vec2(0, 1.5)), 2.0);
  EXPECT_DOUBLE_EQ(w.signed_distance(Vec2(2.5, 1.25)), -0.25);
  EXPECT_TRUE(w.contains(Vec2(2.5, 1.5)));
}

}  // namespace
}  // namespace fleetform::world
