// The A* planner against brute-force Dijkstra on random grids, the inflation against brute-force
// distances to the occupied squares, walled-off goals, re-planning and the clearance fallback.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <queue>
#include <vector>

#include "fleetform/common/rng.hpp"
#include "fleetform/nav/grid_planner.hpp"

namespace fleetform::nav {
namespace {

constexpr double kSqrt2 = 1.41421356237309504880;

// Dijkstra over the same moves (8-connected, no corner cutting): the cheapest cost, or +inf.
double dijkstra_cost(const std::vector<std::uint8_t>& blocked, int w, int h, Cell s, Cell t) {
  std::vector<double> dist(blocked.size(), std::numeric_limits<double>::infinity());
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  dist[s.row * w + s.col] = 0.0;
  open.push({0.0, s.row * w + s.col});
  while (!open.empty()) {
    const auto [d, i] = open.top();
    open.pop();
    if (d > dist[i]) continue;
    const int x = i % w, y = i / w;
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const int nx = x + dx, ny = y + dy;
        if ((dx == 0 && dy == 0) || nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
        if (blocked[ny * w + nx]) continue;
        if (dx != 0 && dy != 0 && (blocked[y * w + nx] || blocked[ny * w + x])) continue;
        const double nd = d + (dx != 0 && dy != 0 ? kSqrt2 : 1.0);
        if (nd < dist[ny * w + nx]) {
          dist[ny * w + nx] = nd;
          open.push({nd, ny * w + nx});
        }
      }
    }
  }
  return dist[t.row * w + t.col];
}

// A path is valid: from s to t, unblocked cells, 8-neighbour steps without corner cutting, and its
// cost is the sum of its steps.
void expect_valid(const Path& p, const std::vector<std::uint8_t>& blocked, int w, Cell s, Cell t,
                  double cell_m) {
  ASSERT_FALSE(p.cells.empty());
  EXPECT_EQ(p.cells.front(), s);
  EXPECT_EQ(p.cells.back(), t);
  double cost = 0.0;
  for (std::size_t k = 0; k < p.cells.size(); ++k) {
    const Cell& c = p.cells[k];
    EXPECT_FALSE(blocked[c.row * w + c.col]);
    if (k == 0) continue;
    const Cell& b = p.cells[k - 1];
    const int dx = c.col - b.col, dy = c.row - b.row;
    ASSERT_TRUE(std::abs(dx) <= 1 && std::abs(dy) <= 1 && (dx != 0 || dy != 0));
    if (dx != 0 && dy != 0) {
      EXPECT_FALSE(blocked[b.row * w + c.col] || blocked[c.row * w + b.col]) << "corner cut";
      cost += kSqrt2;
    } else {
      cost += 1.0;
    }
  }
  EXPECT_NEAR(p.cost_m, cost * cell_m, 1e-9);
}

TEST(GridPlanner, AStarCostEqualsDijkstraOnRandomGrids) {
  Rng rng(5);
  PlannerWorkspace ws;  // one workspace for grids of every size
  Path path;
  int found = 0, none = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const int w = 2 + static_cast<int>(rng.uniform() * 14),
              h = 2 + static_cast<int>(rng.uniform() * 14);
    const double density = rng.uniform(0.0, 0.45);
    std::vector<std::uint8_t> blocked(static_cast<std::size_t>(w) * h);
    for (auto& b : blocked) b = rng.uniform() < density;
    const Cell s{static_cast<int>(rng.uniform() * w), static_cast<int>(rng.uniform() * h)};
    const Cell t{static_cast<int>(rng.uniform() * w), static_cast<int>(rng.uniform() * h)};
    blocked[s.row * w + s.col] = 0;
    blocked[t.row * w + t.col] = 0;
    astar(blocked, w, h, 0.25, s, t, ws, path);
    const double best = dijkstra_cost(blocked, w, h, s, t);
    if (std::isinf(best)) {
      EXPECT_EQ(path.status, PlanStatus::no_path) << trial;
      EXPECT_TRUE(path.cells.empty());
      ++none;
    } else {
      ASSERT_EQ(path.status, PlanStatus::found) << trial;
      EXPECT_NEAR(path.cost_m, best * 0.25, 1e-9) << trial;
      expect_valid(path, blocked, w, s, t, 0.25);
      ++found;
    }
  }
  EXPECT_GT(found, 200);  // both outcomes were exercised
  EXPECT_GT(none, 20);
}

TEST(GridPlanner, ReportsNoPathToAWalledOffGoalAndBlockedEnds) {
  const int w = 9, h = 9;
  std::vector<std::uint8_t> blocked(w * h, 0);
  for (int k = 2; k <= 6; ++k) {  // a closed ring around (4, 4)
    blocked[2 * w + k] = blocked[6 * w + k] = blocked[k * w + 2] = blocked[k * w + 6] = 1;
  }
  PlannerWorkspace ws;
  Path path;
  astar(blocked, w, h, 1.0, {0, 0}, {4, 4}, ws, path);
  EXPECT_EQ(path.status, PlanStatus::no_path);
  blocked[2 * w + 2] = 0;  // a gap at the corner only: a diagonal step would cut two corners
  astar(blocked, w, h, 1.0, {0, 0}, {4, 4}, ws, path);
  EXPECT_EQ(path.status, PlanStatus::no_path);
  blocked[2 * w + 4] = 0;  // a real gap
  astar(blocked, w, h, 1.0, {0, 0}, {4, 4}, ws, path);
  EXPECT_EQ(path.status, PlanStatus::found);
  astar(blocked, w, h, 1.0, {2, 6}, {4, 4}, ws, path);
  EXPECT_EQ(path.status, PlanStatus::start_blocked);
  astar(blocked, w, h, 1.0, {4, 4}, {6, 6}, ws, path);
  EXPECT_EQ(path.status, PlanStatus::goal_blocked);
  EXPECT_THROW(astar(blocked, w, h, 1.0, {4, 4}, {9, 0}, ws, path), std::invalid_argument);
  EXPECT_THROW(astar(blocked, w, h - 1, 1.0, {4, 4}, {0, 0}, ws, path), std::invalid_argument);
}

world::OccupancyGrid random_map(Rng& rng, int w, int h, double res, double density) {
  world::OccupancyGrid g;
  g.width = w;
  g.height = h;
  g.resolution_m = res;
  g.origin = Vec3(-1.0, 2.0, 0.0);
  g.cells.resize(static_cast<std::size_t>(w) * h);
  for (auto& c : g.cells) {
    const double u = rng.uniform();
    c = u < density ? world::kCellOccupied : (u < 0.6 ? world::kCellUnknown : world::kCellFree);
  }
  return g;
}

// Distance from p to the square of cell (col, row) of g.
double square_distance(const world::OccupancyGrid& g, const Vec2& p, int col, int row) {
  const Vec2 lo = g.origin.head<2>() + g.resolution_m * Vec2(col, row);
  const Vec2 hi = lo + Vec2::Constant(g.resolution_m);
  const Vec2 q = p.cwiseMax(lo).cwiseMin(hi);
  return (p - q).norm();
}

TEST(GridPlanner, InflationKeepsEveryFreeCentreClearOfEveryOccupiedSquare) {
  Rng rng(8);
  PlannerWorkspace ws;
  for (int trial = 0; trial < 30; ++trial) {
    const world::OccupancyGrid g = random_map(rng, 25, 20, 0.1, rng.uniform(0.002, 0.03));
    const double clearance = rng.uniform(0.0, 0.5);
    inflate(g, clearance, ws);
    for (int row = 0; row < g.height; ++row) {
      for (int col = 0; col < g.width; ++col) {
        const Vec2 centre = g.origin.head<2>() + g.resolution_m * Vec2(col + 0.5, row + 0.5);
        double nearest = std::numeric_limits<double>::infinity();
        double nearest_centres = nearest;
        for (int r = 0; r < g.height; ++r) {
          for (int c = 0; c < g.width; ++c) {
            if (g.at(c, r) != world::kCellOccupied) continue;
            nearest = std::min(nearest, square_distance(g, centre, c, r));
            nearest_centres = std::min(nearest_centres, std::hypot(c - col, r - row));
          }
        }
        const bool blocked = ws.blocked[static_cast<std::size_t>(row) * g.width + col] != 0;
        if (!blocked) {
          EXPECT_GE(nearest, clearance) << trial << " " << col << "," << row;
        }
        // The rule, exactly: blocked iff the centres' distance is below clearance + res / sqrt 2.
        EXPECT_EQ(blocked, nearest_centres * g.resolution_m < clearance + g.resolution_m / kSqrt2)
            << trial << " " << col << "," << row;
      }
    }
  }
}

TEST(GridPlanner, PlansInWorldCoordinatesThroughUnknownCellsAndAroundInflatedObstacles) {
  // 30 x 10 cells of 0.1 m; a wall across x = 1.5 m with a gap of 5 cells at the top.
  world::OccupancyGrid g;
  g.width = 30;
  g.height = 10;
  g.resolution_m = 0.1;
  g.origin = Vec3(0.0, 0.0, 0.0);
  g.cells.assign(300, world::kCellUnknown);
  for (int row = 0; row < 5; ++row) g.cells[row * 30 + 15] = world::kCellOccupied;
  PlannerWorkspace ws;
  Path path;
  plan(g, Vec2(0.25, 0.25), Vec2(2.75, 0.25), 0.1, ws, path);
  ASSERT_EQ(path.status, PlanStatus::found);
  ASSERT_EQ(path.points.size(), path.cells.size());
  EXPECT_TRUE((path.points.front() - Vec2(0.25, 0.25)).norm() < 1e-12);
  EXPECT_TRUE((path.points.back() - Vec2(2.75, 0.25)).norm() < 1e-12);
  for (const Vec2& p : path.points) {
    for (int row = 0; row < 5; ++row) EXPECT_GE(square_distance(g, p, 15, row), 0.1);
  }
  EXPECT_TRUE(path_is_free(g, 0.1, path));
  // A clearance of 0.6 m blocks every cell of column 15 (the gap's top is 0.5 m from the wall).
  plan(g, Vec2(0.25, 0.25), Vec2(2.75, 0.25), 0.6, ws, path);
  EXPECT_EQ(path.status, PlanStatus::no_path);
  EXPECT_THROW(plan(g, Vec2(-0.1, 0.25), Vec2(2.75, 0.25), 0.1, ws, path), std::invalid_argument);
  EXPECT_THROW(plan(g, Vec2(0.25, 0.25), Vec2(2.75, 0.25), -0.1, ws, path), std::invalid_argument);
}

TEST(GridPlanner, ReplansWhenACellOnThePathBecomesOccupied) {
  Rng rng(21);
  PlannerWorkspace ws;
  Path path, replanned;
  int replans = 0;
  for (int trial = 0; trial < 40; ++trial) {
    world::OccupancyGrid g = random_map(rng, 30, 30, 0.1, 0.05);
    const Vec2 start = g.origin.head<2>() + Vec2(0.05, 0.05);
    const Vec2 goal = g.origin.head<2>() + Vec2(2.95, 2.95);
    g.cells.front() = g.cells.back() = world::kCellFree;
    plan(g, start, goal, 0.0, ws, path);
    if (path.status != PlanStatus::found) continue;
    ASSERT_TRUE(path_is_free(g, 0.0, path));
    // Newly seen: an obstacle in the middle of the path.
    const Cell hit = path.cells[path.cells.size() / 2];
    g.cells[static_cast<std::size_t>(hit.row) * g.width + hit.col] = world::kCellOccupied;
    EXPECT_FALSE(path_is_free(g, 0.0, path));
    EXPECT_TRUE(path_is_free(g, 0.0, path, path.cells.size() / 2 + 1));  // already past it
    plan(g, start, goal, 0.0, ws, replanned);
    if (replanned.status != PlanStatus::found) continue;
    ++replans;
    EXPECT_TRUE(path_is_free(g, 0.0, replanned));
    for (const Cell& c : replanned.cells) EXPECT_FALSE(c == hit);
    EXPECT_GE(replanned.cost_m, path.cost_m - 1e-9);  // the old path was optimal
  }
  EXPECT_GT(replans, 10);
}

TEST(GridPlanner, PathIsFreeUsesTheInflationRule) {
  Rng rng(4);
  PlannerWorkspace ws;
  Path path;
  for (int trial = 0; trial < 30; ++trial) {
    const world::OccupancyGrid g = random_map(rng, 20, 20, 0.1, 0.01);
    const double clearance = rng.uniform(0.0, 0.3);
    path.status = PlanStatus::found;
    path.cells.clear();
    for (int col = 0; col < 20; ++col) path.cells.push_back({col, 10});  // a straight row
    inflate(g, clearance, ws);
    bool free = true;
    for (const Cell& c : path.cells) free = free && !ws.blocked[c.row * 20 + c.col];
    EXPECT_EQ(path_is_free(g, clearance, path), free) << trial;
  }
  path.status = PlanStatus::no_path;
  EXPECT_FALSE(path_is_free(random_map(rng, 5, 5, 0.1, 0.0), 0.0, path));
}

TEST(GridPlanner, FallsBackToTheBodyClearanceWhenTheFormationDoesNotFit) {
  // A corridor 7 cells (0.7 m) wide between two occupied rows.
  world::OccupancyGrid g;
  g.width = 40;
  g.height = 9;
  g.resolution_m = 0.1;
  g.cells.assign(360, world::kCellFree);
  for (int col = 0; col < 40; ++col) g.cells[col] = g.cells[8 * 40 + col] = world::kCellOccupied;
  PlannerWorkspace ws;
  Path path;
  const Vec2 start(0.15, 0.45), goal(3.85, 0.45);
  EXPECT_EQ(plan_with_fallback(g, start, goal, 0.1, 0.05, ws, path), ClearanceUsed::preferred);
  EXPECT_EQ(path.status, PlanStatus::found);
  EXPECT_EQ(plan_with_fallback(g, start, goal, 0.6, 0.2, ws, path), ClearanceUsed::fallback);
  EXPECT_EQ(path.status, PlanStatus::found);
  EXPECT_TRUE(path_is_free(g, 0.2, path));
  EXPECT_FALSE(path_is_free(g, 0.6, path));
  EXPECT_EQ(plan_with_fallback(g, start, goal, 0.6, 0.4, ws, path), ClearanceUsed::none);
  EXPECT_NE(path.status, PlanStatus::found);
}

TEST(GridPlanner, IsDeterministic) {
  Rng rng(2);
  const world::OccupancyGrid g = random_map(rng, 60, 60, 0.1, 0.1);
  PlannerWorkspace ws1, ws2;
  Path a, b;
  plan(g, Vec2(-0.95, 2.05), Vec2(4.95, 7.95), 0.0, ws1, a);
  plan(g, Vec2(-0.95, 2.05), Vec2(4.95, 7.95), 0.0, ws2, b);
  plan(g, Vec2(-0.95, 2.05), Vec2(4.95, 7.95), 0.0, ws2, b);  // a used workspace: the same
  EXPECT_EQ(a.cells, b.cells);
  EXPECT_EQ(a.cost_m, b.cost_m);
}

}  // namespace
}  // namespace fleetform::nav
