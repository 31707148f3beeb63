// Kinematic laws (docs/design.md §3.1): hand-computed cases and the analytic derivative v_c'
// against a central finite difference along an exact motion.
#include <gtest/gtest.h>

#include <cmath>

#include "control/closed_loop.hpp"  // kinematic_step: exact unicycle motion
#include "fleetform/control/kinematic_law.hpp"

namespace fleetform::control {
namespace {

TEST(LookaheadLaw, HandComputedCase) {
  // theta = pi/2, d = 0.8: P = (1, 2.8); u = p_d' + K_p (p_d - P) = (0.1, 0.4) + (0.5, 0.2);
  // J^-1 = [[0, 1], [-1/d, 0]] so v_c = (0.6, -0.75).
  model::RobotState state{1.0, 2.0, kPi / 2.0, 0.5, 0.2};
  Reference ref;
  ref.point = Vec2(1.5, 3.0);
  ref.point_velocity = Vec2(0.1, 0.4);
  KinematicLawConfig config;  // K_p = 1
  const KinematicCommand cmd = lookahead_law(config, 0.8, state, ref);
  EXPECT_NEAR(cmd.velocity.x(), 0.6, 1e-12);
  EXPECT_NEAR(cmd.velocity.y(), -0.75, 1e-12);
  // v_c' = dJ^-1/dtheta w u + J^-1 u', u' = p_d'' + K_p (p_d' - J v):
  // J v = (-d w, v) = (-0.16, 0.5); u' = (0.26, -0.1); dJ^-1/dtheta = [[-1, 0], [0, -1/d]];
  // v_c' = 0.2 (-0.6, -0.75) + (-0.1, -0.325) = (-0.22, -0.475).
  EXPECT_NEAR(cmd.acceleration.x(), -0.22, 1e-12);
  EXPECT_NEAR(cmd.acceleration.y(), -0.475, 1e-12);
}

TEST(LookaheadLaw, ZeroErrorGivesPureFeedForward) {
  // On the reference with matching velocity, v_c = J^-1 p_d' and J v_c = p_d'.
  model::RobotState state{0.3, -0.2, 0.7, 0.0, 0.0};
  Reference ref;
  ref.point = model::control_point(state, 0.8);
  ref.point_velocity = Vec2(0.2, -0.3);
  const KinematicCommand cmd = lookahead_law(KinematicLawConfig{}, 0.8, state, ref);
  const Vec2 p_dot = model::point_jacobian(state.theta, 0.8) * cmd.velocity;
  EXPECT_NEAR((p_dot - ref.point_velocity).norm(), 0.0, 1e-12);
}

TEST(BacksteppingLaw, HandComputedCaseAlongTrack) {
  // q = 0; p_d = (1, 0.5), p_d' = (0.5, 0), p_d'' = (0, 0.25): theta_r = 0, v_r = 0.5,
  // w_r = (0.5 * 0.25) / 0.25 = 0.5; e = (1, 0.5, 0).
  // v_c = v_r + k1 e1 = 1.5; w_c = w_r + k2 v_r e2 = 0.5 + 2 * 0.5 * 0.5 = 1.0.
  model::RobotState state;
  Reference ref;
  ref.point = Vec2(1.0, 0.5);
  ref.point_velocity = Vec2(0.5, 0.0);
  ref.point_acceleration = Vec2(0.0, 0.25);
  KinematicLawConfig config;  // k1 = 1, k2 = 2, k3 = 2
  const KinematicCommand cmd = backstepping_law(config, state, ref);
  EXPECT_NEAR(cmd.velocity.x(), 1.5, 1e-12);
  EXPECT_NEAR(cmd.velocity.y(), 1.0, 1e-12);
}

TEST(BacksteppingLaw, HandComputedCaseHeadingError) {
  // Robot on the reference point facing +x while the reference moves along +y at 0.5 m/s:
  // e = (0, 0, pi/2): v_c = v_r cos e3 = 0, w_c = k3 v_r sin e3 = 2 * 0.5 = 1.
  model::RobotState state{2.0, -1.0, 0.0, 0.0, 0.0};
  Reference ref;
  ref.point = Vec2(2.0, -1.0);
  ref.point_velocity = Vec2(0.0, 0.5);
  const KinematicCommand cmd = backstepping_law(KinematicLawConfig{}, state, ref);
  EXPECT_NEAR(cmd.velocity.x(), 0.0, 1e-12);
  EXPECT_NEAR(cmd.velocity.y(), 1.0, 1e-12);
}

TEST(BacksteppingLaw, ErrorIsExpressedInTheRobotFrame) {
  // Heading pi/2 (facing world +y): the robot's left is world -x, so p_d = q + (-1, 0) is
  // e1 = 0, e2 = +1 (left positive) and w_c = k2 v_r e2 = 1.
  model::RobotState state{0.0, 0.0, kPi / 2.0, 0.0, 0.0};
  Reference ref;
  ref.point = Vec2(-1.0, 0.0);
  ref.point_velocity = Vec2(0.0, 0.5);  // theta_r = pi/2, e3 = 0
  const KinematicCommand cmd = backstepping_law(KinematicLawConfig{}, state, ref);
  EXPECT_NEAR(cmd.velocity.x(), 0.5, 1e-12);
  EXPECT_NEAR(cmd.velocity.y(), 2.0 * 0.5 * 1.0, 1e-12);
}

TEST(BacksteppingLaw, StaticReferenceIsFiniteAndDrivesAlongTrack) {
  // v_r = 0: the reference heading is undefined; the law must not produce NaN and reduces to
  // v_c = k1 e1, w_c = 0.
  model::RobotState state{0.0, 0.0, 0.3, 0.1, -0.2};
  Reference ref;
  ref.point = Vec2(1.0, 1.0);
  const KinematicCommand cmd = backstepping_law(KinematicLawConfig{}, state, ref);
  ASSERT_TRUE(cmd.velocity.allFinite());
  ASSERT_TRUE(cmd.acceleration.allFinite());
  EXPECT_NEAR(cmd.velocity.x(), std::cos(0.3) + std::sin(0.3), 1e-12);
  EXPECT_NEAR(cmd.velocity.y(), 0.0, 1e-12);
}

TEST(KinematicCommand, DispatchesOnType) {
  model::RobotState state{0.0, 0.0, 0.0, 0.0, 0.0};
  Reference ref;
  ref.point = Vec2(1.0, 0.5);
  ref.point_velocity = Vec2(0.5, 0.0);
  KinematicLawConfig config;
  const Vec2 look = kinematic_command(config, 0.8, state, ref).velocity;
  EXPECT_NEAR((look - lookahead_law(config, 0.8, state, ref).velocity).norm(), 0.0, 0.0);
  config.type = KinematicLawType::backstepping;
  const Vec2 back = kinematic_command(config, 0.8, state, ref).velocity;
  EXPECT_NEAR((back - backstepping_law(config, state, ref).velocity).norm(), 0.0, 0.0);
  EXPECT_GT((look - back).norm(), 0.1);
}

/// A reference with varying speed and curvature (so v_r' and w_r' are exercised):
/// p_d(t) = (1 + 2 sin(0.5 t), 0.5 + sin(t)) + (0.3 t, 0).
Reference lissajous(double t) {
  Reference r;
  r.point = Vec2(1.0 + 2.0 * std::sin(0.5 * t) + 0.3 * t, 0.5 + std::sin(t));
  r.point_velocity = Vec2(std::cos(0.5 * t) + 0.3, std::cos(t));
  r.point_acceleration = Vec2(-0.5 * std::sin(0.5 * t), -std::sin(t));
  r.point_jerk = Vec2(-0.25 * std::cos(0.5 * t), -std::cos(t));
  return r;
}

/// v_c along an exact unicycle motion with constant (v, w) from q0 at t = 0 (so the measured
/// (v, w) is the true derivative of the pose), at time t.
Vec2 command_along_motion(const KinematicLawConfig& config, const model::RobotState& q0, double t) {
  const model::RobotState q = testing::kinematic_step(q0, t);
  return kinematic_command(config, 0.8, q, lissajous(t)).velocity;
}

void expect_derivative_matches_difference(const std::string& type) {
  KinematicLawConfig config;
  config.type = enum_from_string<KinematicLawType>(type);
  config.kp = 1.7;
  const model::RobotState q0{0.4, -0.3, 0.5, 0.6, -0.35};
  const double h = 1e-5;
  for (double t : {0.0, 0.8, 2.1, 3.7}) {
    const model::RobotState q = testing::kinematic_step(q0, t);
    const KinematicCommand cmd = kinematic_command(config, 0.8, q, lissajous(t));
    const Vec2 fd =
        (command_along_motion(config, q0, t + h) - command_along_motion(config, q0, t - h)) /
        (2.0 * h);
    EXPECT_NEAR(cmd.acceleration.x(), fd.x(), 1e-6 * (1.0 + fd.norm())) << type << " t=" << t;
    EXPECT_NEAR(cmd.acceleration.y(), fd.y(), 1e-6 * (1.0 + fd.norm())) << type << " t=" << t;
  }
}

TEST(LookaheadLaw, AnalyticDerivativeMatchesFiniteDifference) {
  expect_derivative_matches_difference("lookahead");
}

TEST(BacksteppingLaw, AnalyticDerivativeMatchesFiniteDifference) {
  expect_derivative_matches_difference("backstepping");
}

TEST(KinematicLawConfig, ValidationKeys) {
  ConfigErrors errors;
  KinematicLawConfig{}.validate(errors);
  EXPECT_TRUE(errors.empty());

  KinematicLawConfig zero_kp;
  zero_kp.kp = 0.0;  // the `direct` formation mode
  errors.clear();
  zero_kp.validate(errors);
  EXPECT_TRUE(errors.empty());

  KinematicLawConfig bad;
  bad.type = static_cast<KinematicLawType>(9);  // not a listed value
  bad.kp = -1.0;
  bad.k1 = 0.0;
  bad.k2 = std::nan("");
  bad.k3 = -2.0;
  errors.clear();
  bad.validate(errors);
  ASSERT_EQ(errors.size(), 5u);
  EXPECT_EQ(errors[0].key, "type");
  EXPECT_NE(errors[0].message.find("backstepping"), std::string::npos);
  EXPECT_EQ(errors[1].key, "kp");
  EXPECT_EQ(errors[2].key, "k1");
  EXPECT_EQ(errors[3].key, "k2");
  EXPECT_EQ(errors[4].key, "k3");
}

}  // namespace
}  // namespace fleetform::control
