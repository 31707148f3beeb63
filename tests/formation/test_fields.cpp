#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "fleetform/common/rng.hpp"
#include "fleetform/formation/fields.hpp"
#include "formation_test_world.hpp"

namespace fleetform::formation {
namespace {

using testing::TestWorld;

// Central-difference gradient of f at p.
template <class F>
Vec2 numeric_gradient(F&& f, const Vec2& p, double h = 1e-6) {
  const Vec2 ex(h, 0.0), ey(0.0, h);
  return {(f(p + ex) - f(p - ex)) / (2 * h), (f(p + ey) - f(p - ey)) / (2 * h)};
}

Vec2 random_point(Rng& rng, double half_width) {
  return {rng.uniform(-half_width, half_width), rng.uniform(-half_width, half_width)};
}

TEST(FormationKernels, FieldsAreMinusGradientsOfTheirPotentials) {
  Rng rng(7);
  const Vec2 tie(1.0, 0.0);
  for (int trial = 0; trial < 200; ++trial) {
    const Vec2 p = random_point(rng, 3.0), c = random_point(rng, 3.0);
    const double rho = rng.uniform(0.5, 3.0), k = rng.uniform(0.5, 5.0);
    const double r = (p - c).norm();
    auto ring = [&](const Vec2& x) { return ring_potential(x, c, rho, k); };
    EXPECT_LT((ring_field(p, c, rho, k, tie) + numeric_gradient(ring, p)).norm(), 1e-6);
    if (std::abs(r - rho) > 1e-4) {  // shell kernel is C1, C2 away from its edge
      auto shell = [&](const Vec2& x) { return shell_potential(x, c, rho, k); };
      EXPECT_LT((shell_field(p, c, rho, k, tie) + numeric_gradient(shell, p)).norm(), 1e-6);
    }
    auto slot = [&](const Vec2& x) { return slot_potential(x, c, k); };
    EXPECT_LT((slot_field(p, c, k) + numeric_gradient(slot, p)).norm(), 1e-6);
  }
}

TEST(FormationKernels, PairRepulsionPushesApartAndVanishesBeyondL) {
  Rng rng(3);
  const double L = 2.0, ka = 4.0;
  for (int trial = 0; trial < 100; ++trial) {
    const Vec2 pj = random_point(rng, 2.0);
    const double angle = rng.uniform(0.0, 2 * kPi), dist = rng.uniform(1e-6, 1.999);
    const Vec2 pi = pj + dist * Vec2(std::cos(angle), std::sin(angle));
    const Vec2 u = shell_field(pi, pj, L, ka, pair_tie(1, 2));
    EXPECT_GT((pi - pj).dot(u), 0.0);               // repulsive (corrected eq. 25)
    EXPECT_NEAR(u.norm(), ka * (L - dist), 1e-12);  // single term, not doubled
    const Vec2 far = pj + 2.0001 * Vec2(std::cos(angle), std::sin(angle));
    EXPECT_EQ(shell_field(far, pj, L, ka, pair_tie(1, 2)), Vec2::Zero());
  }
}

TEST(FormationKernels, TieBreakDirectionsAreUnitAndAntisymmetric) {
  for (int i = 0; i < 20; ++i) {
    EXPECT_NEAR(self_tie(i, 0).norm(), 1.0, 1e-15);
    for (int j = 0; j < 20; ++j) {
      if (i == j) continue;
      EXPECT_NEAR(pair_tie(i, j).norm(), 1.0, 1e-15);
      EXPECT_EQ(pair_tie(i, j), Vec2(-pair_tie(j, i)));
    }
  }
  // Different pairs get different directions (not all pushed along one axis).
  EXPECT_GT((pair_tie(1, 2) - pair_tie(1, 3)).norm(), 1e-3);
}

TEST(FormationKernels, SaturationKeepsDirection) {
  EXPECT_EQ(saturate(Vec2(0.3, 0.4), 0.6), Vec2(0.3, 0.4));
  const Vec2 s = saturate(Vec2(3.0, 4.0), 0.6);
  EXPECT_NEAR(s.norm(), 0.6, 1e-15);
  EXPECT_NEAR(s.x() / s.y(), 0.75, 1e-15);
  EXPECT_EQ(saturate(Vec2::Zero(), 0.6), Vec2::Zero());
}

// A random scene: leader, followers with random poses, obstacles.
TestWorld random_world(Rng& rng, int followers) {
  TestWorld w(random_point(rng, 1.0), 0.55);
  w.config.sensing_range = 3.0;
  w.config.spacing = 2.0;
  for (int k = 0; k < followers; ++k) {
    const Vec2 p = random_point(rng, 3.0);
    const double heading = rng.uniform(-kPi, kPi);
    w.add_follower(p, p - w.lookahead * Vec2(std::cos(heading), std::sin(heading)), 0.55);
  }
  w.obstacles.push_back({random_point(rng, 3.0), 0.4});
  w.obstacles.push_back({random_point(rng, 3.0), 0.7});
  return w;
}

TEST(FormationField, TotalFieldIsMinusGradientOfFollowerPotential) {
  Rng rng(11);
  int checked = 0;
  for (int trial = 0; trial < 60; ++trial) {
    TestWorld w = random_world(rng, 8);
    const FieldContext ctx = w.context();
    for (int id = 1; id <= w.followers(); ++id) {
      const Vec2 q = w.points[static_cast<std::size_t>(id)];
      const Vec2 axle = w.axles[static_cast<std::size_t>(id)];
      // Skip points within FD reach of a kink (the sensing-range cut: R_ij = S_r is outside
      // L so it is no kink; the centre singularity; shell edges are C1 so they are fine).
      if ((q - ctx.centre).norm() < 1e-3) continue;
      const FieldTerms t = follower_field(ctx, id, q, axle);
      auto v = [&](const Vec2& x) { return follower_potential(ctx, id, x); };
      const Vec2 expected = -numeric_gradient(v, q);
      EXPECT_LT((t.attraction + t.repulsion + t.leader + t.obstacle - expected).norm(), 2e-6);
      auto vb = [&](const Vec2& a) { return body_potential(ctx, id, q, a); };
      EXPECT_LT((t.body + numeric_gradient(vb, axle)).norm(), 2e-6);
      checked += t.repulsion.norm() > 0 && t.body.norm() > 0 ? 1 : 0;
    }
  }
  EXPECT_GT(checked, 20);  // the scenes do exercise repulsion and body terms
}

TEST(FormationField, SlotModeFieldIsMinusGradient) {
  Rng rng(5);
  TestWorld w = random_world(rng, 5);
  w.config.fixed_orientation = true;
  w.config.orientation = 0.3;
  const FieldContext ctx = w.context();
  for (int id = 1; id <= 5; ++id) {
    const Vec2 q = w.points[static_cast<std::size_t>(id)];
    const FieldTerms t = follower_field(ctx, id, q, w.axles[static_cast<std::size_t>(id)], id - 1);
    auto v = [&](const Vec2& x) { return follower_potential(ctx, id, x, id - 1); };
    EXPECT_LT((t.attraction + t.repulsion + t.leader + t.obstacle + numeric_gradient(v, q)).norm(),
              2e-6);
  }
}

// Regular polygon around the leader, common heading (a formation moving in one direction).
TestWorld polygon_world(int n, double orientation, const Vec2& centre, double leader_radius) {
  TestWorld w(centre, leader_radius);
  const double rho = target_radius(w.config.spacing, n);
  const double heading = 0.7;
  const Vec2 back = -w.lookahead * Vec2(std::cos(heading), std::sin(heading));
  w.axles[0] = centre + back;
  for (int k = 0; k < n; ++k) {
    const Vec2 p = slot_position(centre, rho, orientation, n, k);
    w.add_follower(p, p + back, 0.55);
  }
  return w;
}

TEST(FormationField, RegularPolygonIsAnEquilibrium) {
  for (int n = 2; n <= 8; ++n) {
    // A robot leader only where validate_geometry admits one (rho >= 1.2 m).
    const double leader_radius = target_radius(2.0, n) >= 1.2 ? 0.55 : 0.0;
    TestWorld w = polygon_world(n, 0.37 * n, Vec2(1.5, -2.0), leader_radius);
    ConfigErrors errors;
    validate_geometry(w.config, n, 0.55, w.lookahead, leader_radius, errors);
    ASSERT_TRUE(errors.empty()) << n;
    w.centre_velocity = Vec2(0.2, -0.1);
    const FieldContext ctx = w.context();
    std::vector<int> ids;
    for (int id = 1; id <= n; ++id) ids.push_back(id);
    std::vector<Vec2> out(ids.size());
    desired_point_velocities(ctx, ids, {}, {}, out);
    for (int id = 1; id <= n; ++id) {
      const auto i = static_cast<std::size_t>(id);
      EXPECT_NEAR((w.points[i] - ctx.centre).norm(), ctx.target_radius_m, 1e-12);
      const FieldTerms t = follower_field(ctx, id, w.points[i], w.axles[i]);
      EXPECT_LT(t.sum().norm(), 1e-12) << "n=" << n;
      EXPECT_EQ(t.body, Vec2::Zero());
      // Only the feed-forward remains.
      EXPECT_LT((out[i - 1] - w.centre_velocity).norm(), 1e-12);
    }
  }
}

TEST(FormationField, SlotsAreAnEquilibriumInFixedOrientationMode) {
  for (int n = 2; n <= 8; ++n) {
    TestWorld w = polygon_world(n, 0.25, Vec2(0.0, 0.0), 0.0);
    w.config.fixed_orientation = true;
    w.config.orientation = 0.25;
    const FieldContext ctx = w.context();
    for (int id = 1; id <= n; ++id) {
      const auto i = static_cast<std::size_t>(id);
      EXPECT_LT(follower_field(ctx, id, w.points[i], w.axles[i], id - 1).sum().norm(), 1e-12);
      // A wrong slot is not an equilibrium.
      EXPECT_GT(follower_field(ctx, id, w.points[i], w.axles[i], id % n).sum().norm(), 0.1);
    }
  }
}

TEST(FormationField, SensingRangeIsRespected) {
  // S_r smaller than L (not a valid configuration, but it isolates the sensing cut).
  TestWorld w(Vec2(0.0, 0.0), 0.0);
  w.config.spacing = 3.0;
  w.config.sensing_range = 2.0;
  w.config.attraction_gain = 0.0;
  w.config.leader_repulsion_gain = 0.0;
  const int a = w.add_follower(Vec2(5.0, 5.0), Vec2(5.0, 5.0), 0.0);
  const int b = w.add_follower(Vec2(5.0 + 2.0 + 1e-9, 5.0), Vec2(5.0, 5.0), 0.0);
  FieldContext ctx = w.context();
  EXPECT_EQ(follower_field(ctx, a, w.points[1], w.axles[1]).repulsion, Vec2::Zero());
  EXPECT_EQ(follower_field(ctx, b, w.points[2], w.axles[2]).repulsion, Vec2::Zero());
  w.points[2].x() = 5.0 + 2.0 - 1e-9;
  ctx = w.context();
  EXPECT_NEAR(follower_field(ctx, a, w.points[1], w.axles[1]).repulsion.x(), -4.0 * 1.0, 1e-6);
  // With L <= S_r (valid), a neighbour just outside S_r is also outside L: no effect.
  w.config.spacing = 2.0;
  w.points[2].x() = 5.0 + 2.0 + 1e-9;
  ctx = w.context();
  EXPECT_EQ(follower_field(ctx, a, w.points[1], w.axles[1]).sum(), Vec2::Zero());
}

TEST(FormationField, CoincidentRobotsSeparateWithFiniteVelocities) {
  for (const double offset : {0.0, 1e-12, 1e-10, 1e-8}) {
    TestWorld w(Vec2(1.6, 1.7), 0.55);
    w.lookahead = 0.0;  // holonomic: axle = point, so the body term also acts
    for (int k = 0; k < 4; ++k) {
      const Vec2 p(1.0 + offset * k, 1.0 - offset * k);
      w.add_follower(p, p, 0.55);
    }
    const FieldContext ctx = w.context();
    std::vector<Vec2> v(4);
    for (int id = 1; id <= 4; ++id) {
      const auto i = static_cast<std::size_t>(id);
      v[i - 1] = desired_point_velocity(ctx, id, w.points[i], w.axles[i]);
      ASSERT_TRUE(v[i - 1].allFinite());
      EXPECT_NEAR(v[i - 1].norm(), w.config.max_speed, 1e-12);  // strongly pushed: saturated
    }
    // Every pair moves apart: d/dt |p_i - p_j| > 0 in the tie-break direction.
    for (int i = 0; i < 4; ++i) {
      for (int j = i + 1; j < 4; ++j) {
        const Vec2 d =
            w.points[static_cast<std::size_t>(i + 1)] - w.points[static_cast<std::size_t>(j + 1)];
        const Vec2 apart = d.norm() < kCoincident_m ? pair_tie(i + 1, j + 1) : Vec2(d.normalized());
        EXPECT_GT((v[static_cast<std::size_t>(i)] - v[static_cast<std::size_t>(j)]).dot(apart), 0.0)
            << offset << " " << i << " " << j;
      }
    }
  }
  // All followers on the leader itself: pushed out, each in its own direction.
  TestWorld w(Vec2(0.0, 0.0), 0.0);
  for (int k = 0; k < 3; ++k) w.add_follower(Vec2::Zero(), Vec2::Zero(), 0.0);
  const FieldContext ctx = w.context();
  for (int id = 1; id <= 3; ++id) {
    const Vec2 v = desired_point_velocity(ctx, id, Vec2::Zero(), Vec2::Zero());
    ASSERT_TRUE(v.allFinite());
    EXPECT_GT(v.norm(), 0.5);
  }
}

TEST(FormationField, InvariantUnderRotationAndTranslation) {
  Rng rng(21);
  for (int trial = 0; trial < 20; ++trial) {
    TestWorld w = random_world(rng, 7);
    w.centre_velocity = Vec2(0.1, 0.2);
    const double angle = rng.uniform(-kPi, kPi);
    const Mat2 rot = Eigen::Rotation2Dd(angle).toRotationMatrix();
    const Vec2 shift = random_point(rng, 50.0);
    TestWorld moved = w;
    auto move = [&](const Vec2& p) -> Vec2 { return rot * p + shift; };
    for (auto& p : moved.points) p = move(p);
    for (auto& a : moved.axles) a = move(a);
    for (auto& o : moved.obstacles) o.center = move(o.center);
    moved.centre_velocity = rot * w.centre_velocity;
    const FieldContext c0 = w.context();
    const FieldContext c1 = moved.context();
    for (int id = 1; id <= w.followers(); ++id) {
      const auto i = static_cast<std::size_t>(id);
      const FieldTerms t0 = follower_field(c0, id, w.points[i], w.axles[i]);
      const FieldTerms t1 = follower_field(c1, id, moved.points[i], moved.axles[i]);
      EXPECT_LT((rot * t0.attraction - t1.attraction).norm(), 1e-9);
      EXPECT_LT((rot * t0.repulsion - t1.repulsion).norm(), 1e-9);
      EXPECT_LT((rot * t0.leader - t1.leader).norm(), 1e-9);
      EXPECT_LT((rot * t0.obstacle - t1.obstacle).norm(), 1e-9);
      EXPECT_LT((rot * t0.body - t1.body).norm(), 1e-9);
      EXPECT_LT((rot * desired_point_velocity(c0, id, w.points[i], w.axles[i]) -
                 desired_point_velocity(c1, id, moved.points[i], moved.axles[i]))
                    .norm(),
                1e-9);
    }
  }
}

TEST(FormationField, BodyProtectionSeparatesRobotsFacingAway) {
  // Control points exactly L apart (no pair repulsion), facing away: axles only L - 2d apart.
  TestWorld w(Vec2(0.0, 10.0), 0.0);
  w.config.attraction_gain = 0.0;
  w.config.leader_repulsion_gain = 0.0;
  const int a = w.add_follower(Vec2(-1.0, 0.0), Vec2(-0.2, 0.0), 0.55);  // faces -x
  const int b = w.add_follower(Vec2(1.0, 0.0), Vec2(0.2, 0.0), 0.55);    // faces +x
  const FieldContext ctx = w.context();
  const FieldTerms ta = follower_field(ctx, a, w.points[1], w.axles[1]);
  const FieldTerms tb = follower_field(ctx, b, w.points[2], w.axles[2]);
  EXPECT_EQ(ta.repulsion, Vec2::Zero());
  // D = 1.2, axle distance 0.4: magnitude K_b * 0.8, along a_a - a_b = -x.
  EXPECT_NEAR(ta.body.x(), -4.0 * 0.8, 1e-12);
  EXPECT_NEAR(ta.body.y(), 0.0, 1e-12);
  EXPECT_EQ(tb.body, Vec2(-ta.body));
  // The sensed set covers the bodies even with a short sensing range.
  w.config.sensing_range = 0.5;
  w.config.spacing = 0.5;
  const FieldContext short_ctx = w.context();
  EXPECT_EQ(follower_field(short_ctx, a, w.points[1], w.axles[1]).body, ta.body);
}

TEST(FormationField, ObstacleRepulsionOnControlPointAndBody) {
  TestWorld w(Vec2(0.0, 10.0), 0.0);
  w.config.attraction_gain = 0.0;
  w.config.leader_repulsion_gain = 0.0;
  w.obstacles.push_back({Vec2(0.0, 0.0), 1.0});
  const int a = w.add_follower(Vec2(1.3, 0.0), Vec2(3.0, 0.0), 0.55);
  FieldContext ctx = w.context();
  FieldTerms t = follower_field(ctx, a, w.points[1], w.axles[1]);
  EXPECT_NEAR(t.obstacle.x(), 4.0 * (1.5 - 1.3), 1e-12);  // 0.3 m from surface, delta = 0.5
  EXPECT_EQ(t.body, Vec2::Zero());                        // body 1.45 m off the surface
  w.axles[1] = Vec2(0.0, 1.5);                            // body 0.5 - 0.55 m: overlapping
  ctx = w.context();
  t = follower_field(ctx, a, w.points[1], w.axles[1]);
  EXPECT_NEAR(t.body.y(), 4.0 * (1.0 + 0.55 + 0.1 - 1.5), 1e-12);
}

TEST(FormationField, SensingNoiseIsSeededAndOffByDefault) {
  Rng rng(2);
  TestWorld w = random_world(rng, 6);
  const FieldContext ctx0 = w.context();
  Rng unused(9);
  const Vec2 clean = desired_point_velocity(ctx0, 1, w.points[1], w.axles[1]);
  EXPECT_EQ(desired_point_velocity(ctx0, 1, w.points[1], w.axles[1], -1, &unused), clean);
  w.config.sensing_noise = 0.05;
  const FieldContext ctx = w.context();
  Rng r1(42), r2(42);
  const FieldTerms n1 = follower_field(ctx, 1, w.points[1], w.axles[1], -1, &r1);
  const FieldTerms n2 = follower_field(ctx, 1, w.points[1], w.axles[1], -1, &r2);
  EXPECT_EQ(n1.sum(), n2.sum());
  const FieldTerms t0 = follower_field(ctx, 1, w.points[1], w.axles[1]);
  EXPECT_GT((n1.attraction - t0.attraction).norm(), 0.0);
  EXPECT_LT((n1.attraction - t0.attraction).norm(), 1.0);  // of the order K_c * sigma
}

TEST(FormationField, GroupFunctionMatchesSingleCallsAndVirtualPoints) {
  Rng rng(8);
  TestWorld w = random_world(rng, 6);
  const FieldContext ctx = w.context();
  std::vector<int> ids{1, 2, 3, 4, 5, 6};
  std::vector<Vec2> out(6), virt(6), out_virt(6);
  for (std::size_t k = 0; k < 6; ++k) virt[k] = w.points[k + 1] + Vec2(0.1, -0.2);
  desired_point_velocities(ctx, ids, {}, {}, out);
  desired_point_velocities(ctx, ids, virt, {}, out_virt);
  for (std::size_t k = 0; k < 6; ++k) {
    const int id = ids[k];
    EXPECT_EQ(out[k], desired_point_velocity(ctx, id, w.points[k + 1], w.axles[k + 1]));
    EXPECT_EQ(out_virt[k], desired_point_velocity(ctx, id, virt[k], w.axles[k + 1]));
    EXPECT_LE(out[k].norm(), w.config.max_speed + 1e-15);
  }
}

// Preconditions are checked in every build type, Release included (not with assert), and the
// message names the function and the argument.
TEST(FormationField, WrongSizesAndMissingContextThrow) {
  Rng rng(8);
  TestWorld w = random_world(rng, 3);
  const FieldContext ctx = w.context();
  const std::vector<int> ids{1, 2, 3};
  std::vector<Vec2> out(3), two_outputs(2), two_points(2);
  const std::vector<int> two_slots(2);
  EXPECT_NO_THROW(desired_point_velocities(ctx, ids, {}, {}, out));
  EXPECT_THROW(desired_point_velocities(ctx, ids, {}, {}, two_outputs), std::invalid_argument);
  EXPECT_THROW(desired_point_velocities(ctx, ids, two_points, {}, out), std::invalid_argument);
  EXPECT_THROW(desired_point_velocities(ctx, ids, {}, two_slots, out), std::invalid_argument);
  auto message = [&](std::span<const Vec2> eval_points, std::span<Vec2> outputs) {
    try {
      desired_point_velocities(ctx, ids, eval_points, {}, outputs);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(message({}, two_outputs).find("desired_point_velocities: out has 2 elements"), 0u);
  EXPECT_EQ(message(two_points, out).find("desired_point_velocities: eval_points has 2"), 0u);

  FieldContext no_grid = ctx;
  no_grid.grid = nullptr;
  EXPECT_THROW(follower_field(no_grid, 1, w.points[1], w.axles[1]), std::invalid_argument);
  EXPECT_THROW(desired_point_velocities(no_grid, ids, {}, {}, out), std::invalid_argument);
  FieldContext no_config = ctx;
  no_config.config = nullptr;
  EXPECT_THROW(desired_point_velocity(no_config, 1, w.points[1], w.axles[1]),
               std::invalid_argument);
  EXPECT_THROW(follower_potential(no_config, 1, w.points[1]), std::invalid_argument);
  EXPECT_THROW(body_potential(no_config, 1, w.points[1], w.axles[1]), std::invalid_argument);

  std::vector<int> slots(2);
  EXPECT_THROW(assign_slots(w.points, w.points[0], 1.0, 0.0, slots), std::invalid_argument);
  slots.resize(w.points.size());
  EXPECT_NO_THROW(assign_slots(w.points, w.points[0], 1.0, 0.0, slots));
}

TEST(FormationSlots, AssignmentKeepsAngularOrderAndFindsTheNearestRotation) {
  const Vec2 centre(2.0, -1.0);
  const double rho = 1.5, phi = 0.4;
  const int n = 6;
  // Points near slots (k + 2) mod n, listed in scrambled order.
  const int perm[n] = {3, 0, 5, 1, 4, 2};
  std::vector<Vec2> pts;
  for (int k : perm) pts.push_back(slot_position(centre, 0.8 * rho, phi + 0.1, n, (k + 2) % n));
  std::vector<int> slots(n);
  assign_slots(pts, centre, rho, phi, slots);
  for (int m = 0; m < n; ++m) EXPECT_EQ(slots[static_cast<std::size_t>(m)], (perm[m] + 2) % n);
}

}  // namespace
}  // namespace fleetform::formation
