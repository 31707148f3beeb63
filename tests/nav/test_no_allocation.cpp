// The per-tick calls allocate nothing once warm: scan integration, re-planning with a used
// workspace and path, the path check, the dynamic window and the free width.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "allocation_counter.hpp"
#include "fleetform/nav/dwa.hpp"
#include "fleetform/nav/free_width.hpp"
#include "fleetform/nav/grid_planner.hpp"
#include "fleetform/nav/log_odds_grid.hpp"

namespace fleetform::nav {
namespace {

TEST(NavNoAllocation, PerTickCallsAllocateNothingOnceWarm) {
  if (!FLEETFORM_COUNT_ALLOCATIONS) GTEST_SKIP() << "allocation counting is off under ASan";
  LogOddsConfig lc;
  lc.width = lc.height = 100;
  lc.origin = Vec2(-5.0, -5.0);
  LogOddsGrid grid(lc);
  std::vector<double> angles(360), ranges(360);
  for (int k = 0; k < 360; ++k) {
    angles[k] = -kPi + 2.0 * kPi * k / 360;
    ranges[k] = 2.0 + std::sin(3.0 * angles[k]);
  }
  world::OccupancyGrid cells;
  grid.integrate_scan(Vec3(0.0, 0.0, 0.0), angles, ranges, 8.0);
  grid.to_occupancy_grid(cells);
  PlannerWorkspace ws;
  Path path;
  plan(cells, Vec2(0.0, 0.0), Vec2(0.5, 0.5), 0.2, ws, path);
  ASSERT_EQ(path.status, PlanStatus::found);
  path.cells.reserve(10000);
  path.points.reserve(10000);
  const DwaPlanner dwa{DwaConfig{}};

  const long before = g_allocations.load();
  for (int tick = 0; tick < 5; ++tick) {
    grid.integrate_scan(Vec3(0.1 * tick, 0.0, 0.2 * tick), angles, ranges, 8.0);
    grid.to_occupancy_grid(cells);
    plan(cells, Vec2(0.0, 0.0), Vec2(0.5 - 0.1 * tick, 0.5), 0.2, ws, path);
    (void)path_is_free(cells, 0.2, path);
    (void)dwa.choose(0.2, 0.1, Vec2(1.0, 0.5), angles, ranges, 8.0);
    (void)free_width(angles, ranges, 8.0);
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
}

}  // namespace
}  // namespace fleetform::nav
