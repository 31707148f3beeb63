#include <gtest/gtest.h>

#include <cmath>

#include "fleetform/model/plant.hpp"

namespace fm = fleetform::model;
using fleetform::Mat2;
using fleetform::Vec2;

namespace {
fm::RobotState integrate(const fm::RobotParams& p, fm::RobotState s, const Vec2& tau, double t_end,
                         double dt = 1e-3) {
  const int steps = static_cast<int>(std::lround(t_end / dt));
  for (int k = 0; k < steps; ++k) s = fm::rk4_step(p, {}, s, tau, k * dt, dt);
  return s;
}
}  // namespace

TEST(Plant, EqualTorquesWithoutFrictionAccelerateLinearly) {
  fm::RobotParams p;  // no friction, no disturbance, b = 0
  const double tau = 0.7, t = 2.0;
  const fm::RobotState s = integrate(p, {}, Vec2(tau, tau), t);
  const double expected_v = 2.0 * tau * t / (p.mass * p.wheel_radius);  // v = 2 tau t / (m r)
  EXPECT_NEAR(s.v, expected_v, 1e-9 * expected_v);
  EXPECT_NEAR(s.omega, 0.0, 1e-12);
  EXPECT_NEAR(s.x, 0.5 * expected_v * t, 1e-9 * expected_v * t);
}

TEST(Plant, OppositeTorquesSpinInPlace) {
  fm::RobotParams p;
  const double tau = 0.3, t = 1.5;
  const fm::RobotState s = integrate(p, {}, Vec2(tau, -tau), t);
  const double expected_w = 2.0 * p.half_track * tau * t / (p.wheel_radius * p.inertia);
  EXPECT_NEAR(s.omega, expected_w, 1e-9 * expected_w);
  EXPECT_NEAR(s.v, 0.0, 1e-12);
  EXPECT_NEAR(s.x, 0.0, 1e-12);
  EXPECT_NEAR(s.theta, 0.5 * expected_w * t, 1e-9 * expected_w * t);
}

TEST(Plant, KineticEnergyConservedWithComOffset) {
  fm::RobotParams p;
  p.com_offset = 0.2;
  fm::RobotState s{0.0, 0.0, 0.0, 0.8, 1.1};
  const double e0 = fm::kinetic_energy(p, s, 0.0);
  s = integrate(p, s, Vec2::Zero(), 5.0);
  EXPECT_NEAR(fm::kinetic_energy(p, s, 5.0), e0, 1e-9 * e0);
  EXPECT_GT(std::abs(s.v - 0.8), 1e-3);  // energy moved between the channels: b != 0 couples them
}

TEST(Plant, AxleHasNoLateralVelocity) {
  fm::RobotParams p;
  p.com_offset = 0.1;
  fm::RobotState s{1.0, -2.0, 0.3, 0.2, 0.0};
  const double dt = 1e-3;
  for (int k = 0; k < 2000; ++k) {
    const fm::StateDerivative d = fm::plant_derivative(p, {}, s, Vec2(1.0, 0.4), k * dt);
    // -x' sin(theta) + y' cos(theta) = 0 (the nonholonomic constraint A(q) q' = 0)
    EXPECT_NEAR(-d.x * std::sin(s.theta) + d.y * std::cos(s.theta), 0.0, 1e-12);
    s = fm::rk4_step(p, {}, s, Vec2(1.0, 0.4), k * dt, dt);
  }
}

TEST(Plant, PointJacobianAndInverse) {
  const double theta = 0.7, d = 0.8;
  const Mat2 j = fm::point_jacobian(theta, d);
  EXPECT_NEAR(j.determinant(), d, 1e-14);
  EXPECT_TRUE((j * fm::point_jacobian_inverse(theta, d)).isApprox(Mat2::Identity(), 1e-14));
  // P' = J v against a finite difference of P along the motion
  fm::RobotState s{0.3, 0.4, theta, 0.5, -0.7};
  const double h = 1e-6;
  fm::RobotState s2 = s;
  s2.x += h * s.v * std::cos(theta);
  s2.y += h * s.v * std::sin(theta);
  s2.theta += h * s.omega;
  const Vec2 fd = (fm::control_point(s2, d) - fm::control_point(s, d)) / h;
  EXPECT_TRUE(fd.isApprox(fm::control_point_velocity(s, d), 1e-5));
  // dJ^-1/dtheta against a central difference
  const Mat2 djinv =
      (fm::point_jacobian_inverse(theta + h, d) - fm::point_jacobian_inverse(theta - h, d)) /
      (2 * h);
  EXPECT_TRUE(djinv.isApprox(fm::point_jacobian_inverse_dtheta(theta, d), 1e-6));
}

TEST(Plant, InputMatrixAndInverse) {
  const Mat2 b = fm::input_matrix(0.05, 0.5);
  EXPECT_DOUBLE_EQ(b(0, 0), 20.0);
  EXPECT_DOUBLE_EQ(b(1, 0), 10.0);
  EXPECT_DOUBLE_EQ(b(1, 1), -10.0);
  EXPECT_TRUE((b * fm::input_matrix_inverse(0.05, 0.5)).isApprox(Mat2::Identity(), 1e-14));
}

TEST(Plant, PayloadStepsMassAndInertia) {
  fm::RobotParams p;
  p.payload = {1.0, 5.0, 2.0};
  EXPECT_DOUBLE_EQ(fm::mass_properties(p, 0.99).mass, 10.0);
  EXPECT_DOUBLE_EQ(fm::mass_properties(p, 1.0).mass, 15.0);
  EXPECT_DOUBLE_EQ(fm::mass_properties(p, 1.0).inertia_com, 7.0);
}

TEST(Plant, FrictionAndDisturbanceAreBounded) {
  fm::FrictionParams f{2.0, 1.0, 0.01};
  EXPECT_NEAR(fm::friction(f, 0.5), 2.0 * 0.5 + 1.0, 1e-12);
  EXPECT_NEAR(fm::friction(f, -0.5), -2.0, 1e-12);
  fm::DisturbanceParams d{3.0, 0.5};
  for (double t = 0; t < 5; t += 0.01)
    EXPECT_LE(fm::disturbance(d, {0.1, 0.2}, t).lpNorm<Eigen::Infinity>(), 3.0);
}

TEST(RobotParams, ValidateReportsEveryImpossibleValue) {
  fm::RobotParams p;
  p.mass = -1.0;
  p.inertia = 0.0;
  p.wheel_radius = 0.0;
  p.friction.viscous = -2.0;
  fleetform::ConfigErrors errors;
  p.validate(errors);
  ASSERT_EQ(errors.size(), 4u);
  EXPECT_EQ(errors[0].key, "mass");
  EXPECT_EQ(errors[1].key, "inertia");
  EXPECT_EQ(errors[2].key, "wheel_radius");
  EXPECT_EQ(errors[3].key, "friction.viscous");
}
