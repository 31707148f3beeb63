// The followers' repulsion from the world's polygons, walls and bounds (FieldContext::geometry):
// the shell law of a circle on the signed distance to the nearest surface point.
#include <gtest/gtest.h>

#include "fleetform/world/world.hpp"
#include "formation_test_world.hpp"

using namespace fleetform;
using namespace fleetform::formation;
using fleetform::formation::testing::TestWorld;

namespace {
// A wall along y = 3 (thickness 0.2: surface at y = 2.9), a square polygon [6,7] x [0,1].
world::World make_geometry() {
  world::WorldConfig config;
  world::ObstacleConfig wall;
  wall.kind = world::ObstacleKind::wall;
  wall.points = {Vec2(-10.0, 3.0), Vec2(10.0, 3.0)};
  wall.thickness_m = 0.2;
  world::ObstacleConfig square;
  square.kind = world::ObstacleKind::polygon;
  square.points = {Vec2(6.0, 0.0), Vec2(7.0, 0.0), Vec2(7.0, 1.0), Vec2(6.0, 1.0)};
  config.obstacles = {wall, square};
  return world::World(config);
}
}  // namespace

TEST(GeometryField, WallRepelsWithTheShellLawOfItsSurfaceDistance) {
  const world::World geometry = make_geometry();
  TestWorld w(Vec2(0.0, 0.0), 0.55);
  const Vec2 q(1.0, 2.6);  // 0.3 m below the wall's surface: inside the 0.5 m shell
  const int f = w.add_follower(q, Vec2(1.0, 2.0), 0.55);
  FieldContext ctx = w.context();
  EXPECT_EQ(follower_field(ctx, f, q, w.axles[1]).obstacle, Vec2::Zero());  // no geometry
  ctx.geometry = &geometry;
  const FieldTerms terms = follower_field(ctx, f, q, w.axles[1]);
  const double k = w.config.obstacle_repulsion_gain, delta = w.config.obstacle_safety_distance;
  EXPECT_NEAR(terms.obstacle.x(), 0.0, 1e-12);
  EXPECT_NEAR(terms.obstacle.y(), -k * (delta - 0.3), 1e-12);  // away from the wall
  // The body (axle 0.9 m off the surface, reach 0.55 + body_margin) is pushed too.
  const double reach = 0.55 + w.config.body_margin;
  EXPECT_NEAR(terms.body.y(), -w.config.body_repulsion_gain * std::max(0.0, reach - 0.9), 1e-12);
}

TEST(GeometryField, PolygonFieldIsMinusTheGradientOfItsPotential) {
  const world::World geometry = make_geometry();
  TestWorld w(Vec2(-20.0, 0.0), 0.55);
  w.config.attraction_gain = 0.0;  // the obstacle term alone (the others vanish far away)
  w.config.leader_repulsion_gain = 0.0;
  for (const Vec2& q : {Vec2(5.7, 0.4), Vec2(7.2, 1.3), Vec2(6.5, -0.35), Vec2(6.9, 0.6)}) {
    TestWorld local = w;
    const int f = local.add_follower(q, Vec2(-20.0, -20.0), 0.0);  // no body term
    FieldContext ctx = local.context();
    ctx.geometry = &geometry;
    const Vec2 u = follower_field(ctx, f, q, local.axles[1]).obstacle;
    const double h = 1e-6;
    const Vec2 grad(
        (follower_potential(ctx, f, q + Vec2(h, 0)) - follower_potential(ctx, f, q - Vec2(h, 0))) /
            (2 * h),
        (follower_potential(ctx, f, q + Vec2(0, h)) - follower_potential(ctx, f, q - Vec2(0, h))) /
            (2 * h));
    EXPECT_GT(u.norm(), 0.1) << q.transpose();
    EXPECT_NEAR(u.x(), -grad.x(), 1e-5) << q.transpose();
    EXPECT_NEAR(u.y(), -grad.y(), 1e-5) << q.transpose();
  }
}
