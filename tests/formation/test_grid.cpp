#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "fleetform/common/rng.hpp"
#include "fleetform/formation/neighbor_grid.hpp"

namespace fleetform::formation {
namespace {

// O(n^2) reference used only here.
std::vector<int> brute_force(const std::vector<Vec2>& points, const Vec2& p, double r) {
  std::vector<int> ids;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if ((points[i] - p).squaredNorm() <= r * r) ids.push_back(static_cast<int>(i));
  }
  return ids;
}

std::vector<int> from_grid(const NeighborGrid& grid, const Vec2& p, double r) {
  std::vector<int> ids;
  grid.for_each_within(p, r, [&](int id, const Vec2&) { ids.push_back(id); });
  std::vector<int> sorted = ids;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(std::adjacent_find(sorted.begin(), sorted.end()), sorted.end()) << "duplicate";
  return sorted;
}

TEST(NeighborGrid, MatchesBruteForceOnRandomClouds) {
  Rng rng(17);
  NeighborGrid grid;
  for (int trial = 0; trial < 40; ++trial) {
    const double cell = rng.uniform(0.3, 4.0);
    const double extent = rng.uniform(1.0, 60.0);
    const int n = 1 + static_cast<int>(rng.uniform(0.0, 400.0));
    grid.set_cell_size(cell);
    std::vector<Vec2> pts;
    for (int i = 0; i < n; ++i) {
      if (rng.uniform() < 0.3) {
        // On cell borders and corners (exact multiples of the cell size), some duplicated.
        pts.emplace_back(cell * std::round(rng.uniform(-extent, extent) / cell),
                         cell * std::round(rng.uniform(-extent, extent) / cell));
      } else {
        pts.emplace_back(rng.uniform(-extent, extent), rng.uniform(-extent, extent));
      }
    }
    grid.build(pts);
    ASSERT_EQ(grid.size(), pts.size());
    for (int q = 0; q < 50; ++q) {
      // Query at data points (distance 0 and exact cell-size distances) and at random points,
      // with radii below, at and above the cell size.
      const Vec2 p = q % 2 == 0 ? pts[static_cast<std::size_t>(q) % pts.size()]
                                : Vec2(rng.uniform(-extent, extent), rng.uniform(-extent, extent));
      const double r = q % 5 == 0 ? cell : rng.uniform(0.0, 2.5 * cell);
      EXPECT_EQ(from_grid(grid, p, r), brute_force(pts, p, r)) << trial << " " << q;
    }
  }
}

TEST(NeighborGrid, FarApartAndNonFinitePoints) {
  std::vector<Vec2> pts{{0.0, 0.0}, {1e12, -1e12},   {NAN, 0.0},
                        {0.5, 0.5}, {INFINITY, 1.0}, {-1e12, 3.0}};
  NeighborGrid grid(1.0);
  grid.build(pts);
  EXPECT_EQ(from_grid(grid, Vec2(0.0, 0.0), 1.0), (std::vector<int>{0, 3}));
  EXPECT_EQ(from_grid(grid, Vec2(1e12, -1e12), 0.1), (std::vector<int>{1}));
  EXPECT_EQ(from_grid(grid, Vec2(-1e12, 3.0), 0.0), (std::vector<int>{5}));
  EXPECT_TRUE(from_grid(grid, Vec2(NAN, 0.0), 10.0).empty());
}

TEST(NeighborGrid, RebuildReplacesContentAndOrderIsDeterministic) {
  Rng rng(4);
  std::vector<Vec2> a, b;
  for (int i = 0; i < 300; ++i) a.emplace_back(rng.uniform(-10, 10), rng.uniform(-10, 10));
  for (int i = 0; i < 100; ++i) b.emplace_back(rng.uniform(-10, 10), rng.uniform(-10, 10));
  NeighborGrid grid(2.0);
  grid.reserve(300);
  grid.build(a);
  grid.build(b);
  EXPECT_EQ(grid.size(), 100u);
  EXPECT_EQ(from_grid(grid, Vec2(1, 1), 3.0), brute_force(b, Vec2(1, 1), 3.0));
  std::vector<int> first, second;
  grid.for_each_within(Vec2(0, 0), 5.0, [&](int id, const Vec2&) { first.push_back(id); });
  NeighborGrid other(2.0);
  other.build(b);
  other.for_each_within(Vec2(0, 0), 5.0, [&](int id, const Vec2&) { second.push_back(id); });
  EXPECT_EQ(first, second);
}

}  // namespace
}  // namespace fleetform::formation
