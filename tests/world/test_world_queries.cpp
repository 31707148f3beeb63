// World queries: analytic ray casts for every kind, distances vs brute force on random worlds.
#include <gtest/gtest.h>

#include <cmath>

#include "world_test_helpers.hpp"

namespace fleetform::world {
namespace {

using testing::brute_signed_distance;
using testing::make_disc;
using testing::make_polygon;
using testing::make_wall;
using testing::random_world;

const Vec2 kX(1.0, 0.0);
const Vec2 kY(0.0, 1.0);

TEST(WorldRaycast, DiscPolygonWallAndBoundsAnalytic) {
  WorldConfig c;
  c.bounds = Bounds{Vec2(-10, -10), Vec2(20, 10)};
  c.obstacles.push_back(make_disc(Vec2(5, 0), 1.0));
  c.obstacles.push_back(make_polygon({{0, 4}, {2, 4}, {2, 6}, {0, 6}}));
  c.obstacles.push_back(make_wall({{-4, -3}, {-4, 3}}, 0.2));
  const World w(c);
  EXPECT_DOUBLE_EQ(w.raycast(Vec2(0, 0), kX, 100.0), 4.0);
  EXPECT_DOUBLE_EQ(w.raycast(Vec2(1, 0), kY, 100.0), 4.0);
  EXPECT_NEAR(w.raycast(Vec2(0, 0), -kX, 100.0), 3.9, 1e-12);
  EXPECT_DOUBLE_EQ(w.raycast(Vec2(0, 0), -kY, 100.0), 10.0);  // the outer wall
  EXPECT_EQ(w.raycast(Vec2(0, 0), -kY, 9.0), kNoHit);         // beyond the range
  EXPECT_DOUBLE_EQ(w.raycast(Vec2(0, 0), -kY, 10.0), 10.0);   // exactly at the range
  // Diagonal to the outer wall's corner region: x = 20 reached at t = 20 sqrt 2 > y = 10 at 10
  // sqrt 2.
  EXPECT_NEAR(w.raycast(Vec2(0, 0), Vec2(1, 1).normalized(), 100.0), 10.0 * std::sqrt(2.0), 1e-9);
}

TEST(WorldRaycast, StartingInsideAnyKindIsZero) {
  WorldConfig c;
  c.bounds = Bounds{Vec2(-10, -10), Vec2(20, 10)};
  c.obstacles.push_back(make_disc(Vec2(5, 0), 1.0));
  c.obstacles.push_back(make_polygon({{0, 4}, {2, 4}, {2, 6}, {0, 6}}));
  c.obstacles.push_back(make_wall({{-4, -3}, {-4, 3}}, 0.2));
  const World w(c);
  for (const Vec2& p : {Vec2(5.5, 0.2), Vec2(1, 5), Vec2(-4.05, 1), Vec2(25, 0), Vec2(2, 5)}) {
    EXPECT_EQ(w.raycast(p, kX, 100.0), 0.0) << p.transpose();
    EXPECT_EQ(w.raycast(p, -kY, 100.0), 0.0) << p.transpose();
    EXPECT_TRUE(w.contains(p));
    EXPECT_LE(w.signed_distance(p), 0.0);
  }
}

TEST(WorldRaycast, ConcavePolygonThroughVerticesAndCoincidentEdges) {
  WorldConfig c;
  // A "U" opening upwards; a ray down the notch reaches its floor at y = 1.
  c.obstacles.push_back(
      make_polygon({{0, 0}, {3, 0}, {3, 3}, {2, 3}, {2, 1}, {1, 1}, {1, 3}, {0, 3}}));
  // Two squares sharing the edge x = 10.
  c.obstacles.push_back(make_polygon({{8, 0}, {10, 0}, {10, 2}, {8, 2}}));
  c.obstacles.push_back(make_polygon({{12, 0}, {12, 2}, {10, 2}, {10, 0}}));
  const World w(c);
  EXPECT_DOUBLE_EQ(w.raycast(Vec2(1.5, 10), -kY, 100.0), 9.0);
  // Through the notch sideways at y = 2: enters the right arm at x = 2 from inside the notch.
  EXPECT_DOUBLE_EQ(w.raycast(Vec2(1.5, 2), kX, 100.0), 0.5);
  // Through the vertex (3, 3) diagonally: touching the corner counts.
  EXPECT_NEAR(w.raycast(Vec2(4, 4), Vec2(-1, -1).normalized(), 100.0), std::sqrt(2.0), 1e-12);
  // Along the top edge line y = 3 from the right: the vertex (3, 3) first.
  EXPECT_DOUBLE_EQ(w.raycast(Vec2(5, 3), -kX, 100.0), 2.0);
  // Along the shared edge x = 10, from below: both squares' edge ends at (10, 0).
  EXPECT_DOUBLE_EQ(w.raycast(Vec2(10, -3), kY, 100.0), 3.0);
  // From the left through both squares: the first face at x = 8.
  EXPECT_DOUBLE_EQ(w.raycast(Vec2(5, 1), kX, 100.0), 3.0);
  EXPECT_TRUE(w.contains(Vec2(10, 1)));  // on the shared edge
  EXPECT_LE(w.signed_distance(Vec2(10, 1)), 0.0);
}

TEST(WorldRaycast, GrazingADiscAndAWallEnd) {
  WorldConfig c;
  c.obstacles.push_back(make_disc(Vec2(5, 1), 1.0));
  c.obstacles.push_back(make_wall({{10, -3}, {10, -1}}, 1.0));  // round end at (10, -1), r 0.5
  const World w(c);
  EXPECT_NEAR(w.raycast(Vec2(0, 0), kX, 100.0), 5.0, 1e-7);  // tangent at (5, 0)
  EXPECT_EQ(w.raycast(Vec2(0, -1e-6), kX, 100.0), kNoHit);
  EXPECT_EQ(w.raycast(Vec2(0, 0.5), kX, 3.9), kNoHit);           // the disc lies beyond the range
  EXPECT_NEAR(w.raycast(Vec2(0, -0.5), kX, 100.0), 10.0, 1e-7);  // tangent to the end disc
  EXPECT_EQ(w.raycast(Vec2(0, -0.4999), kX, 9.0), kNoHit);
}

TEST(WorldRaycast, MatchesEveryPrimitiveBruteForceAndHitsTheSurface) {
  Rng rng(7);
  WorldConfig c = random_world(rng, 120, 40.0);
  c.bounds = Bounds{Vec2(-5, -5), Vec2(45, 45)};
  const World w(c);
  int hits = 0;
  for (int i = 0; i < 400; ++i) {
    const Vec2 o(rng.uniform(-4, 44), rng.uniform(-4, 44));
    const double a = rng.uniform(-kPi, kPi);
    const Vec2 d(std::cos(a), std::sin(a));
    const double t = w.raycast(o, d, 30.0);
    if (w.contains(o)) {
      EXPECT_EQ(t, 0.0);
      continue;
    }
    const double brute = testing::brute_raycast(c, o, d, 30.0);
    if (brute == kNoHit) {
      EXPECT_TRUE(t == kNoHit || t > 30.0 - 1e-6) << i;
      continue;
    }
    ++hits;
    EXPECT_NEAR(t, brute, 1e-6) << "ray " << i;
    EXPECT_NEAR(brute_signed_distance(c, o + t * d), 0.0, 1e-9) << "ray " << i;
  }
  EXPECT_GT(hits, 200);
}

TEST(WorldNearest, SignedDistanceAndPointMatchBruteForceOnRandomWorlds) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    Rng rng(seed);
    WorldConfig c = random_world(rng, 90, 30.0);
    if (seed == 2) c.bounds = Bounds{Vec2(-3, -2), Vec2(33, 31)};
    const World w(c);
    int inside = 0;
    for (int i = 0; i < 300; ++i) {
      const Vec2 p(rng.uniform(-6, 36), rng.uniform(-6, 36));
      const NearestPoint n = w.nearest(p);
      const double brute = brute_signed_distance(c, p);
      ASSERT_NEAR(n.signed_distance_m, brute, 1e-9)
          << "seed " << seed << " point " << p.transpose();
      EXPECT_NEAR((n.point - p).norm(), std::abs(brute), 1e-9);
      EXPECT_TRUE(testing::on_some_surface(c, n.point, 1e-9)) << p.transpose();
      EXPECT_EQ(w.contains(p), brute <= 0.0);
      inside += brute < 0.0;
    }
    EXPECT_GT(inside, 5) << "the random points should also fall inside obstacles";
  }
}

TEST(WorldNearest, SignInsideAndOutsideEachKind) {
  WorldConfig c;
  c.obstacles.push_back(make_disc(Vec2(0, 0), 1.0));
  c.obstacles.push_back(make_polygon({{4, -1}, {4, 1}, {6, 1}, {6, -1}}));  // clockwise
  c.obstacles.push_back(make_wall({{10, -5}, {10, 5}}, 0.4));
  const World w(c);
  EXPECT_DOUBLE_EQ(w.signed_distance(Vec2(0.5, 0)), -0.5);
  EXPECT_DOUBLE_EQ(w.signed_distance(Vec2(2, 0)), 1.0);
  EXPECT_DOUBLE_EQ(w.signed_distance(Vec2(4.75, 0.5)), -0.5);
  EXPECT_DOUBLE_EQ(w.signed_distance(Vec2(5, 3)), 2.0);
  EXPECT_NEAR(w.signed_distance(Vec2(10.1, 0)), -0.1, 1e-12);
  EXPECT_NEAR(w.signed_distance(Vec2(8.2, 0)), 1.6, 1e-12);
  EXPECT_EQ(w.nearest(Vec2(5, 3)).point, Vec2(5, 1));
  EXPECT_EQ(World().signed_distance(Vec2(1, 2)), kNoHit);
  EXPECT_EQ(World().raycast(Vec2(1, 2), kX, 5.0), kNoHit);
}

TEST(WorldNearest, FarQueriesOutsideTheIndex) {
  WorldConfig c;
  c.obstacles.push_back(make_disc(Vec2(0, 0), 1.0));
  c.obstacles.push_back(make_disc(Vec2(3, 0), 1.0));
  const World w(c);
  EXPECT_NEAR(w.signed_distance(Vec2(100, 0)), 96.0, 1e-12);
  EXPECT_NEAR(w.signed_distance(Vec2(-1e7, 0)), 1e7 - 1.0, 1e-6);
  EXPECT_NEAR(w.raycast(Vec2(-50, 0), kX, 100.0), 49.0, 1e-12);
}

}  // namespace
}  // namespace fleetform::world
