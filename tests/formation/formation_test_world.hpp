#pragma once
// A small world of robots for the formation tests: robot 0 is the leader (its control point is
// the formation centre), robots 1..n the followers of one group.
#include <cstdint>
#include <vector>

#include "fleetform/formation/fields.hpp"

namespace fleetform::formation::testing {

struct TestWorld {
  FormationConfig config;
  std::vector<Vec2> points;   // control points by id
  std::vector<Vec2> axles;    // axle centres by id
  std::vector<double> radii;  // body radii by id
  std::vector<std::uint8_t> repulsive;
  std::vector<CircleObstacle> obstacles;
  NeighborGrid grid;
  Vec2 centre_velocity = Vec2::Zero();
  double lookahead = 0.8;

  /// Leader at `centre` (body radius leader_radius), no followers yet.
  TestWorld(const Vec2& centre, double leader_radius) {
    points.push_back(centre);
    axles.push_back(centre);
    radii.push_back(leader_radius);
    repulsive.push_back(0);
  }
  int add_follower(const Vec2& p, const Vec2& axle, double radius) {
    points.push_back(p);
    axles.push_back(axle);
    radii.push_back(radius);
    repulsive.push_back(1);
    return static_cast<int>(points.size()) - 1;
  }
  int followers() const { return static_cast<int>(points.size()) - 1; }

  /// Rebuilds the grid and returns a context over the current state.
  FieldContext context() {
    grid.set_cell_size(config.sensing_range);
    grid.build(points);
    FieldContext ctx;
    ctx.config = &config;
    ctx.group_size = followers();
    ctx.target_radius_m = target_radius(config.spacing, followers());
    ctx.centre = points[0];
    ctx.centre_velocity = centre_velocity;
    ctx.control_points = points;
    ctx.axles = axles;
    ctx.body_radii_m = radii;
    ctx.body_radius_m = 0.55;
    ctx.pair_repulsive = repulsive;
    ctx.grid = &grid;
    ctx.obstacles = obstacles;
    ctx.max_lookahead_m = lookahead;
    return ctx;
  }
};

}  // namespace fleetform::formation::testing
