// Log-odds mapping: the cells a beam crosses against a brute-force segment/square test, the
// inverse sensor model's updates, clamping, the once-per-scan rule and the conversion to ROS cells.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "fleetform/common/rng.hpp"
#include "fleetform/nav/log_odds_grid.hpp"

namespace fleetform::nav {
namespace {

LogOddsConfig small_config(int w = 20, int h = 20, double res = 0.5) {
  LogOddsConfig c;
  c.width = w;
  c.height = h;
  c.resolution_m = res;
  c.origin = Vec2(-1.0, -2.0);
  return c;
}

// Whether the open segment a -> b passes through the open interior of the square
// [x0, x0 + s] x [y0, y0 + s] (Liang-Barsky clipping with a strict inequality), i.e. crosses the
// cell, not merely touches an edge or a corner of it.
bool crosses_square(const Vec2& a, const Vec2& b, double x0, double y0, double s) {
  const Vec2 d = b - a;
  double t0 = 0.0, t1 = 1.0;
  const double p[4] = {-d.x(), d.x(), -d.y(), d.y()};
  const double q[4] = {a.x() - x0, x0 + s - a.x(), a.y() - y0, y0 + s - a.y()};
  for (int k = 0; k < 4; ++k) {
    if (p[k] == 0.0) {
      if (q[k] <= 0.0) return false;
      continue;
    }
    const double t = q[k] / p[k];
    if (p[k] < 0.0)
      t0 = std::max(t0, t);
    else
      t1 = std::min(t1, t);
  }
  return t1 - t0 > 1e-9;
}

TEST(LogOddsGrid, OneBeamFreesExactlyTheCellsItCrossesAndOccupiesItsEnd) {
  Rng rng(11);
  for (int trial = 0; trial < 300; ++trial) {
    LogOddsGrid grid(small_config());
    const auto& c = grid.config();
    const Vec3 pose(rng.uniform(0.0, 8.0), rng.uniform(-1.0, 7.0), rng.uniform(-kPi, kPi));
    const double angle = rng.uniform(-kPi, kPi), range = rng.uniform(0.1, 6.0);
    const double angles[1] = {angle}, ranges[1] = {range};
    grid.integrate_scan(pose, angles, ranges, 8.0);
    const Vec2 a = pose.head<2>();
    const Vec2 b = a + range * Vec2(std::cos(pose.z() + angle), std::sin(pose.z() + angle));
    const Cell end = grid.cell_of(b);
    for (int row = 0; row < c.height; ++row) {
      for (int col = 0; col < c.width; ++col) {
        const Cell cell{col, row};
        const double x0 = c.origin.x() + col * c.resolution_m;
        const double y0 = c.origin.y() + row * c.resolution_m;
        const bool crossed = crosses_square(a, b, x0, y0, c.resolution_m);
        if (cell == end) {
          EXPECT_EQ(grid.state(cell), CellState::occupied);
          EXPECT_FLOAT_EQ(grid.log_odds(cell), c.l_occ);
        } else if (crossed) {
          EXPECT_EQ(grid.state(cell), CellState::free) << trial << " " << col << "," << row;
          EXPECT_FLOAT_EQ(grid.log_odds(cell), c.l_free);
        } else if (cell != grid.cell_of(a)) {
          // A cell the segment only grazes may or may not be visited; a cell it misses is not.
          const bool near = crosses_square(a, b, x0 - 1e-6, y0 - 1e-6, c.resolution_m + 2e-6);
          if (!near) {
            EXPECT_EQ(grid.log_odds(cell), 0.0) << trial << " " << col << "," << row;
          }
        }
      }
    }
  }
}

TEST(LogOddsGrid, MaxRangeReadingsMarkFreeOnlyAndInvalidReadingsNothing) {
  LogOddsGrid grid(small_config());
  const Vec3 pose(1.0, 1.0, 0.0);  // cell (4, 6)
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double angles[4] = {0.0, kPi / 2, kPi, -kPi / 2};
  const double ranges[4] = {3.0, nan, -1.0, 0.0};  // max range 3: nothing hit ahead
  grid.integrate_scan(pose, angles, ranges, 3.0);
  int free = 0, occupied = 0, touched = 0;
  for (int row = 0; row < 20; ++row) {
    for (int col = 0; col < 20; ++col) {
      free += grid.state({col, row}) == CellState::free;
      occupied += grid.state({col, row}) == CellState::occupied;
      touched += grid.log_odds({col, row}) != 0.0;
    }
  }
  EXPECT_EQ(occupied, 0);
  EXPECT_EQ(free, 7);  // x from 1 to 4 m along row 6: columns 4..10 (x = 4 is column 10's edge)
  EXPECT_EQ(touched, free);
  EXPECT_EQ(grid.state({4, 6}), CellState::free);
  EXPECT_EQ(grid.state({10, 6}), CellState::free);
  EXPECT_EQ(grid.state({11, 6}), CellState::unknown);
}

TEST(LogOddsGrid, ACellChangesOnceAScanAndOccupiedWins) {
  LogOddsGrid grid(small_config());
  const Vec3 pose(1.0, 1.0, 0.0);
  // 50 beams crossing the robot's cell, one ending in a cell another beam passes through.
  std::vector<double> angles(50, 0.0), ranges(50, 5.0);
  ranges[0] = 1.2;  // ends at x = 2.2: column 6
  grid.integrate_scan(pose, angles, ranges, 8.0);
  EXPECT_FLOAT_EQ(grid.log_odds({4, 6}), grid.config().l_free);  // once, not 50 times
  EXPECT_FLOAT_EQ(grid.log_odds({6, 6}), grid.config().l_occ);   // the hit, not erased
  EXPECT_FLOAT_EQ(grid.log_odds({14, 6}), grid.config().l_occ);  // the other 49 end at x = 6
}

TEST(LogOddsGrid, RepeatedEvidenceIsClampedSoTheMapCanChangeItsMind) {
  LogOddsGrid grid(small_config());
  const auto& c = grid.config();
  const Vec3 pose(1.0, 1.0, 0.0);
  const double angles[1] = {0.0};
  const double hit[1] = {2.0};   // ends at x = 3: column 8
  const double pass[1] = {4.0};  // passes column 8
  for (int k = 0; k < 50; ++k) grid.integrate_scan(pose, angles, hit, 8.0);
  EXPECT_FLOAT_EQ(grid.log_odds({8, 6}), c.l_max);
  EXPECT_FLOAT_EQ(grid.log_odds({5, 6}), c.l_min);
  EXPECT_NEAR(grid.probability({8, 6}), 1.0 - 1.0 / (1.0 + std::exp(c.l_max)), 1e-6);
  int passes = 0;
  while (grid.state({8, 6}) != CellState::free) {
    grid.integrate_scan(pose, angles, pass, 8.0);
    ++passes;
  }
  // From l_max = 3.5 by -0.4 a pass to below logit(0.45) = -0.2: 10 passes.
  EXPECT_EQ(passes, 10);
}

TEST(LogOddsGrid, BeamsFromOutsideTheGridAreClipped) {
  LogOddsGrid grid(small_config());
  const double angles[1] = {0.0}, ranges[1] = {20.0};
  // From x = -5 (4 m left of the grid) along row 6 to x = 15 (6 m right of it): every column.
  grid.integrate_scan(Vec3(-5.0, 1.0, 0.0), angles, ranges, 30.0);
  for (int col = 0; col < 20; ++col) EXPECT_EQ(grid.state({col, 6}), CellState::free) << col;
  EXPECT_EQ(grid.state({0, 5}), CellState::unknown);
}

TEST(LogOddsGrid, ToOccupancyGridHasRosValuesAndTheGeometry) {
  LogOddsGrid grid(small_config(4, 3, 0.25));
  const double angles[1] = {0.0}, ranges[1] = {0.5};
  grid.integrate_scan(Vec3(-0.9, -1.9, 0.0), angles, ranges, 3.0);  // cell (0, 0) to x = -0.4
  const world::OccupancyGrid g = grid.to_occupancy_grid();
  EXPECT_EQ(g.width, 4);
  EXPECT_EQ(g.height, 3);
  EXPECT_EQ(g.resolution_m, 0.25);
  EXPECT_EQ(g.origin, Vec3(-1.0, -2.0, 0.0));
  EXPECT_EQ(g.at(0, 0), world::kCellFree);
  EXPECT_EQ(g.at(1, 0), world::kCellFree);
  EXPECT_EQ(g.at(2, 0), world::kCellOccupied);
  EXPECT_EQ(g.at(3, 0), world::kCellUnknown);
  EXPECT_EQ(g.at(0, 1), world::kCellUnknown);
}

TEST(LogOddsGrid, ValidatesItsConfigAndInputs) {
  LogOddsConfig c = small_config();
  c.resolution_m = 0.0;
  c.l_free = 0.1;
  c.free_thresh = 0.9;
  const ConfigErrors errors = validate(c);
  ASSERT_EQ(errors.size(), 3u);
  EXPECT_EQ(errors[0].key, "resolution");
  EXPECT_EQ(errors[1].key, "l_free");
  EXPECT_EQ(errors[2].key, "free_thresh");
  EXPECT_THROW(LogOddsGrid{c}, std::invalid_argument);
  EXPECT_TRUE(validate(small_config()).empty());

  LogOddsGrid grid(small_config());
  const double one[1] = {0.0}, two[2] = {1.0, 1.0};
  EXPECT_THROW(grid.integrate_scan(Vec3::Zero(), one, two, 8.0), std::invalid_argument);
  EXPECT_THROW(grid.integrate_scan(Vec3::Zero(), one, one, 0.0), std::invalid_argument);
  EXPECT_THROW(grid.integrate_scan(Vec3(std::nan(""), 0, 0), one, one, 8.0), std::invalid_argument);
}

TEST(LogOddsGrid, CoversARectangleInWholeCells) {
  const LogOddsConfig c = covering(Vec2(-5.0, -5.0), Vec2(30.0, 20.05), 0.1);
  EXPECT_EQ(c.origin, Vec2(-5.0, -5.0));
  EXPECT_EQ(c.width, 350);
  EXPECT_EQ(c.height, 251);  // 25.05 m: rounded up
  EXPECT_EQ(c.l_occ, LogOddsConfig{}.l_occ);
  EXPECT_TRUE(validate(c).empty());
  EXPECT_THROW(covering(Vec2(0, 0), Vec2(0, 1), 0.1), std::invalid_argument);
  EXPECT_THROW(covering(Vec2(0, 0), Vec2(1, 1), 0.0), std::invalid_argument);
  EXPECT_THROW(covering(Vec2(0, 0), Vec2(1e6, 1e6), 0.01), std::invalid_argument);
}

}  // namespace
}  // namespace fleetform::nav
