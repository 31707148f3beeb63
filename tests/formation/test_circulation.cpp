// Circulation around body contacts (docs/design.md §4.3): the body safety filter of
// desired_point_velocity must not turn a contact into a local minimum of the radial attraction,
// and must still never move an axle towards a contact.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "fleetform/formation/fields.hpp"
#include "formation_test_world.hpp"

namespace fleetform::formation {
namespace {

using testing::TestWorld;

double body_gap(const TestWorld& w, int i, int j) {
  return (w.axles[static_cast<std::size_t>(i)] - w.axles[static_cast<std::size_t>(j)]).norm();
}

// The deadlock of the clustered full-system runs, with holonomic points (axle == control
// point): neighbour A sits on the ring and does not move (it is blocked itself); follower B is
// radially outside the ring, exactly behind A, bodies 1.19 m apart (protection distance 1.2 m).
// B's field (attraction minus pair repulsion from A) points straight into A: a filter that only
// removes the approach leaves exactly 0, forever.
TEST(FormationCirculation, FollowerBehindABlockedNeighbourSlidesAroundIt) {
  const Vec2 centre(0.0, 0.0);
  TestWorld w(centre, 0.0);  // point leader, no body
  w.lookahead = 0.0;
  const double rho = target_radius(w.config.spacing, 2);  // 2 followers: rho = L / 2
  const Vec2 a(-rho, 0.0);
  const Vec2 b(-rho - 1.19, 0.0);
  const int ia = w.add_follower(a, a, 0.55);
  const int ib = w.add_follower(b, b, 0.55);

  // The raw field really points into the contact (else this test would prove nothing).
  {
    const FieldContext ctx = w.context();
    const FieldTerms terms = follower_field(ctx, ib, b, b);
    ASSERT_EQ(terms.contacts, 1);
    const Vec2 u = terms.sum() - terms.body;
    const Vec2 e = terms.contact_normals[0];
    EXPECT_LT(e.dot(u), -0.5);                            // pushes into A at > 0.5 m/s
    EXPECT_NEAR(Vec2(-e.y(), e.x()).dot(u), 0.0, 1e-12);  // no tangential part at all
    const Vec2 v = desired_point_velocity(ctx, ib, b, b);
    EXPECT_GE(e.dot(v), 0.0);  // never towards A
    // Exactly behind: the tie-break slides counter-clockwise around the centre (here -y), at
    // the saturated speed.
    EXPECT_LT(v.y(), -0.5);
    EXPECT_NEAR(v.norm(), w.config.max_speed, 1e-12);
  }

  const double dt = 0.01;
  double gap = body_gap(w, ia, ib);
  double min_gap = gap;
  bool went_ccw = false;
  for (int step = 0; step < 3000; ++step) {
    const FieldContext ctx = w.context();
    const auto i = static_cast<std::size_t>(ib);
    const Vec2 v = desired_point_velocity(ctx, ib, w.points[i], w.axles[i]);
    ASSERT_TRUE(v.allFinite());
    w.points[i] += dt * v;
    w.axles[i] = w.points[i];
    const double next = body_gap(w, ia, ib);
    // Inside the protection distance the gap never shrinks (Euler: |g + dt v|^2 >= |g|^2 when
    // g.v >= 0), outside it the pair repulsion keeps the points L apart anyway.
    if (gap < 1.2) {
      EXPECT_GE(next, gap - 1e-12) << "step " << step;
    }
    gap = next;
    min_gap = std::min(min_gap, gap);
    if (step < 100 && w.points[i].y() < -0.05) went_ccw = true;
  }
  EXPECT_TRUE(went_ccw);
  EXPECT_GE(min_gap, 1.19 - 1e-12);
  // B escaped to its place on the ring, opposite A (L = 2 rho apart), within the 5 % formation
  // criterion (n = 2 settles slowly, see test_convergence.cpp; observed 1.0 % at 30 s).
  const Vec2 final_b = w.points[static_cast<std::size_t>(ib)];
  EXPECT_NEAR((final_b - centre).norm(), rho, 0.05 * rho);
  EXPECT_GT(final_b.x(), 0.9 * rho);
  EXPECT_NEAR((final_b - a).norm(), w.config.spacing, 0.02);
}

// Two contacts whose normals are more than 90 degrees apart, both pushed into by the field: a
// contact-by-contact projection re-creates an approach to the first contact; the cone
// projection of the filter satisfies both.
TEST(FormationCirculation, WedgeOfTwoContactsIsNeverEntered) {
  const Vec2 centre(10.0, 0.0);  // attraction points +x
  TestWorld w(centre, 0.0);
  w.lookahead = 0.0;
  const Vec2 b(0.0, 0.0);
  const int ib = w.add_follower(b, b, 0.55);
  const double gap = 1.199;
  for (const double angle : {0.9, -0.9}) {
    const Vec2 c = b + gap * Vec2(std::cos(angle), std::sin(angle));
    w.add_follower(c, c, 0.55);
  }
  const FieldContext ctx = w.context();
  const FieldTerms terms = follower_field(ctx, ib, b, b);
  ASSERT_EQ(terms.contacts, 2);
  const Vec2 u = terms.sum() - terms.body;
  const Vec2 e0 = terms.contact_normals[0];
  const Vec2 e1 = terms.contact_normals[1];
  ASSERT_LT(e0.dot(e1), 0.0);
  ASSERT_LT(e0.dot(u), 0.0);
  ASSERT_LT(e1.dot(u), 0.0);
  const Vec2 v = desired_point_velocity(ctx, ib, b, b);
  EXPECT_GE(e0.dot(v), 0.0);
  EXPECT_GE(e1.dot(v), 0.0);
}

// A robot with a look-ahead facing straight into a neighbour's body, its field pointing the same
// way: it must not drive on (axle rate h (h.v) towards the contact) but must get a turning
// command, i.e. a non-zero velocity perpendicular to its heading.
TEST(FormationCirculation, LookaheadRobotFacingIntoAContactTurnsAway) {
  const Vec2 centre(10.0, 0.0);
  TestWorld w(centre, 0.0);
  const Vec2 axle_b(0.0, 0.0);
  const Vec2 cp_b(0.8, 0.0);  // heading +x
  const int ib = w.add_follower(cp_b, axle_b, 0.55);
  const Vec2 axle_a(1.19, 0.0);
  w.add_follower(axle_a + Vec2(0.0, 0.8), axle_a, 0.55);  // A faces +y, its body right ahead of B
  const FieldContext ctx = w.context();
  const FieldTerms terms = follower_field(ctx, ib, cp_b, axle_b);
  ASSERT_EQ(terms.contacts, 1);
  const Vec2 v = desired_point_velocity(ctx, ib, cp_b, axle_b);
  const Vec2 h(1.0, 0.0);
  const Vec2 e = terms.contact_normals[0];
  EXPECT_GE((e.dot(h)) * (h.dot(v)), -1e-15);  // the axle does not approach A
  EXPECT_GT(std::abs(v.y()), 0.1);             // it turns to slide around A
}

// Without any contact nothing is redirected: the output is exactly the saturated field.
TEST(FormationCirculation, NoContactNoCirculation) {
  TestWorld w(Vec2(0.0, 0.0), 0.0);
  w.lookahead = 0.0;
  const Vec2 b(-3.0, 0.4);
  const int ib = w.add_follower(b, b, 0.55);
  w.add_follower(Vec2(-1.5, -0.3), Vec2(-1.5, -0.3), 0.55);  // 1.53 m away: no body contact
  const FieldContext ctx = w.context();
  const FieldTerms terms = follower_field(ctx, ib, b, b);
  ASSERT_EQ(terms.contacts, 0);
  EXPECT_EQ(desired_point_velocity(ctx, ib, b, b), saturate(terms.sum(), w.config.max_speed));
}

}  // namespace
}  // namespace fleetform::formation
