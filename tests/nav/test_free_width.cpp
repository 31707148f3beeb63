// Free width on analytic scans of a corridor and of a narrowing ahead.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "fleetform/common/types.hpp"
#include "fleetform/nav/free_width.hpp"

namespace fleetform::nav {
namespace {

constexpr double kMax = 8.0;

// The exact scan of walls y = left and y = -right (infinite), from the origin heading +x.
void corridor_scan(double left, double right, int beams, std::vector<double>& angles,
                   std::vector<double>& ranges) {
  angles.clear();
  ranges.clear();
  for (int k = 0; k < beams; ++k) {
    const double a = -kPi + 2.0 * kPi * k / beams;
    const double s = std::sin(a);
    double r = kMax;
    if (s > 1e-12) r = std::min(kMax, left / s);
    if (s < -1e-12) r = std::min(kMax, right / -s);
    angles.push_back(a);
    ranges.push_back(r);
  }
}

TEST(FreeWidth, MeasuresACorridorAcrossTheHeading) {
  std::vector<double> angles, ranges;
  corridor_scan(0.7, 0.4, 360, angles, ranges);
  const FreeWidth fw = free_width(angles, ranges, kMax, 1.0, 1.0);
  EXPECT_NEAR(fw.left_m, 0.7, 1e-12);  // beams at +-90 degrees hit perpendicularly
  EXPECT_NEAR(fw.right_m, 0.4, 1e-12);
  EXPECT_NEAR(fw.width_m, 1.1, 1e-12);
}

TEST(FreeWidth, OnlyPointsInTheStripCountAndSidesWithoutPointsReadMaxRange) {
  // The corridor narrows to 0.5 m (0.25 each side) from x = 2 m ahead: posts at (2, +-0.25).
  std::vector<double> angles, ranges;
  corridor_scan(1.0, 1.0, 180, angles, ranges);
  angles.push_back(std::atan2(0.25, 2.0));
  ranges.push_back(std::hypot(2.0, 0.25));
  angles.push_back(std::atan2(-0.25, 2.0));
  ranges.push_back(std::hypot(2.0, 0.25));
  EXPECT_NEAR(free_width(angles, ranges, kMax, 1.0, 0.0).width_m, 2.0, 1e-12);
  EXPECT_NEAR(free_width(angles, ranges, kMax, 2.5, 0.0).width_m, 0.5, 1e-12);
  // Open on the right: no point, so the right side reads max range.
  corridor_scan(0.5, 100.0, 90, angles, ranges);
  const FreeWidth open = free_width(angles, ranges, kMax, 1.0, 0.0);
  EXPECT_NEAR(open.left_m, 0.5, 1e-12);
  EXPECT_EQ(open.right_m, kMax);
  // Invalid readings are not points.
  const double a[2] = {kPi / 2, -kPi / 2};
  const double r[2] = {std::numeric_limits<double>::quiet_NaN(), -1.0};
  EXPECT_EQ(free_width(a, r, kMax).width_m, 2.0 * kMax);
  EXPECT_THROW(free_width(a, r, 0.0), std::invalid_argument);
  EXPECT_THROW(free_width(a, r, kMax, -1.0), std::invalid_argument);
}

}  // namespace
}  // namespace fleetform::nav
