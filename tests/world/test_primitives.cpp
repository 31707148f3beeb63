// Ray and distance kernels against analytic cases.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "fleetform/world/primitives.hpp"

namespace fleetform::world {
namespace {

const Vec2 kX(1.0, 0.0);

TEST(RayDisc, HitsTheNearSideAtCentreDistanceMinusRadius) {
  EXPECT_DOUBLE_EQ(ray_disc(Vec2(0, 0), kX, Vec2(5, 0), 1.0), 4.0);
  // Off-axis by h: t = 5 - sqrt(r^2 - h^2).
  EXPECT_NEAR(ray_disc(Vec2(0, 0.6), kX, Vec2(5, 0), 1.0), 5.0 - 0.8, 1e-12);
}

TEST(RayDisc, GrazingRayTouchesAndAMissByEpsilonMisses) {
  EXPECT_NEAR(ray_disc(Vec2(0, 1.0), kX, Vec2(5, 0), 1.0), 5.0, 1e-7);
  EXPECT_EQ(ray_disc(Vec2(0, 1.0 + 1e-9), kX, Vec2(5, 0), 1.0), kNoHit);
}

TEST(RayDisc, StartingInsideIsZeroAndBehindIsAMiss) {
  EXPECT_EQ(ray_disc(Vec2(5.2, 0.1), kX, Vec2(5, 0), 1.0), 0.0);
  EXPECT_EQ(ray_disc(Vec2(0, 0), -kX, Vec2(5, 0), 1.0), kNoHit);
}

TEST(RaySegment, CrossingEndpointsAndParallel) {
  const Vec2 a(3, -1), b(3, 1);
  EXPECT_DOUBLE_EQ(ray_segment(Vec2(0, 0), kX, a, b), 3.0);
  EXPECT_DOUBLE_EQ(ray_segment(Vec2(0, 1), kX, a, b), 3.0);  // through the end point
  EXPECT_EQ(ray_segment(Vec2(0, 1.0 + 1e-12), kX, a, b), kNoHit);
  EXPECT_EQ(ray_segment(Vec2(0, 0), Vec2(0, 1), a, b), kNoHit);  // parallel
  EXPECT_EQ(ray_segment(Vec2(4, 0), kX, a, b), kNoHit);          // behind
}

TEST(RaySegment, CollinearRayHitsTheNearerEnd) {
  EXPECT_DOUBLE_EQ(ray_segment(Vec2(0, 0), kX, Vec2(2, 0), Vec2(5, 0)), 2.0);
  EXPECT_DOUBLE_EQ(ray_segment(Vec2(0, 0), kX, Vec2(5, 0), Vec2(2, 0)), 2.0);
  EXPECT_EQ(ray_segment(Vec2(3, 0), kX, Vec2(2, 0), Vec2(5, 0)), 0.0);  // starts on it
  EXPECT_EQ(ray_segment(Vec2(6, 0), kX, Vec2(2, 0), Vec2(5, 0)), kNoHit);
}

TEST(RayCapsule, SidesEndsAndInside) {
  const Vec2 a(0, 2), b(4, 2);
  const double r = 0.5;
  EXPECT_DOUBLE_EQ(ray_capsule(Vec2(1, 0), Vec2(0, 1), a, b, r), 1.5);     // the flat side
  EXPECT_DOUBLE_EQ(ray_capsule(Vec2(-3, 2), kX, a, b, r), 2.5);            // the round end
  EXPECT_NEAR(ray_capsule(Vec2(-3, 2.3), kX, a, b, r), 3.0 - 0.4, 1e-12);  // end disc, off axis
  EXPECT_EQ(ray_capsule(Vec2(2, 2.4), kX, a, b, r), 0.0);
  EXPECT_EQ(ray_capsule(Vec2(-3, 2.6), kX, a, b, r), kNoHit);
}

TEST(ClosestOnSegment, ProjectsAndClamps) {
  EXPECT_EQ(closest_on_segment(Vec2(1, 5), Vec2(0, 0), Vec2(2, 0)), Vec2(1, 0));
  EXPECT_EQ(closest_on_segment(Vec2(-1, 5), Vec2(0, 0), Vec2(2, 0)), Vec2(0, 0));
  EXPECT_EQ(closest_on_segment(Vec2(9, 5), Vec2(0, 0), Vec2(2, 0)), Vec2(2, 0));
}

TEST(PointInPolygon, ConcaveEitherOrientationVerticesAndEdges) {
  // A "U": the notch (1..2, 1..3) is outside.
  std::vector<Vec2> u = {{0, 0}, {3, 0}, {3, 3}, {2, 3}, {2, 1}, {1, 1}, {1, 3}, {0, 3}};
  for (int orientation = 0; orientation < 2; ++orientation) {
    EXPECT_TRUE(point_in_polygon(Vec2(0.5, 2.0), u));
    EXPECT_TRUE(point_in_polygon(Vec2(2.5, 2.0), u));
    EXPECT_FALSE(point_in_polygon(Vec2(1.5, 2.0), u));  // in the notch
    EXPECT_TRUE(point_in_polygon(Vec2(1.5, 0.5), u));
    EXPECT_FALSE(point_in_polygon(Vec2(-0.5, 1.0), u));  // on the line of a horizontal edge
    EXPECT_FALSE(point_in_polygon(Vec2(-1.0, 3.0), u));  // level with two vertices
    EXPECT_FALSE(point_in_polygon(Vec2(-1.0, 1.0), u));  // level with the notch's vertices
    EXPECT_TRUE(point_in_polygon(Vec2(1.5, 1.0), u));    // on an edge
    EXPECT_TRUE(point_in_polygon(Vec2(3.0, 3.0), u));    // a vertex
    std::reverse(u.begin(), u.end());
  }
}

}  // namespace
}  // namespace fleetform::world
