// Jacobians of the EKF-SLAM models against central finite differences (docs/design.md §5), and
// the pose NEES.
#include <gtest/gtest.h>

#include <cmath>

#include "fleetform/slam/models.hpp"

namespace fleetform::slam {
namespace {

constexpr double kStep = 1e-6;

// Central differences of f (returning an Eigen vector) with respect to x.
template <int Out, int In, typename F>
Eigen::Matrix<double, Out, In> numeric_jacobian(F f, const Eigen::Matrix<double, In, 1>& x,
                                                bool wrap_last_output = false) {
  Eigen::Matrix<double, Out, In> J;
  for (int i = 0; i < In; ++i) {
    Eigen::Matrix<double, In, 1> xp = x, xm = x;
    xp(i) += kStep;
    xm(i) -= kStep;
    Eigen::Matrix<double, Out, 1> diff = f(xp) - f(xm);
    if (wrap_last_output) diff(Out - 1) = wrap_angle(diff(Out - 1));
    J.col(i) = diff / (2.0 * kStep);
  }
  return J;
}

TEST(SlamModels, MotionModelIsTheExactArc) {
  // Constant (v, omega) for dt moves along a circle of radius v/omega.
  const Vec3 pose(1.0, -2.0, 0.4);
  const double v = 0.7, omega = 0.9, dt = 0.8;
  const Vec3 next = motion_model(pose, v, omega, dt);
  const double rho = v / omega;
  EXPECT_NEAR(next(0), pose(0) + rho * (std::sin(pose(2) + omega * dt) - std::sin(pose(2))), 1e-12);
  EXPECT_NEAR(next(1), pose(1) - rho * (std::cos(pose(2) + omega * dt) - std::cos(pose(2))), 1e-12);
  EXPECT_NEAR(next(2), pose(2) + omega * dt, 1e-15);
  // Straight line at omega = 0.
  const Vec3 straight = motion_model(pose, v, 0.0, dt);
  EXPECT_NEAR(straight(0), pose(0) + v * dt * std::cos(pose(2)), 1e-15);
  EXPECT_NEAR(straight(1), pose(1) + v * dt * std::sin(pose(2)), 1e-15);
}

class MotionJacobian : public ::testing::TestWithParam<double> {};

TEST_P(MotionJacobian, MatchesFiniteDifferences) {
  const double omega = GetParam();
  const Vec3 pose(0.3, 1.2, 2.9);
  const double v = 0.45, dt = 0.5;
  Mat3 J_pose;
  Mat32 J_vw;
  motion_model(pose, v, omega, dt, &J_pose, &J_vw);
  const Mat3 num_pose =
      numeric_jacobian<3, 3>([&](const Vec3& p) { return motion_model(p, v, omega, dt); }, pose);
  const Mat32 num_vw = numeric_jacobian<3, 2>(
      [&](const Vec2& u) { return motion_model(pose, u(0), u(1), dt); }, Vec2(v, omega));
  EXPECT_LT((J_pose - num_pose).cwiseAbs().maxCoeff(), 1e-8) << J_pose << "\n" << num_pose;
  EXPECT_LT((J_vw - num_vw).cwiseAbs().maxCoeff(), 1e-8) << J_vw << "\n" << num_vw;
}

// Includes omega = 0 and the Taylor branch of sinc (|omega dt / 2| < 1e-4).
INSTANTIATE_TEST_SUITE_P(Omegas, MotionJacobian, ::testing::Values(-1.3, 0.0, 1e-5, 3e-4, 0.8));

TEST(SlamModels, WheelJacobianInvertsTheWheelSpeeds) {
  const double R = 0.5, v = 0.3, omega = -0.4;
  const Vec2 wheels(v + R * omega, v - R * omega);
  const Vec2 body = body_from_wheel_jacobian(R) * wheels;
  EXPECT_NEAR(body(0), v, 1e-15);
  EXPECT_NEAR(body(1), omega, 1e-15);
}

TEST(SlamModels, RangeBearingJacobiansMatchFiniteDifferences) {
  const Vec3 pose(0.5, -0.7, 3.0);  // near pi so the bearing wraps
  const Vec2 landmark(-3.0, -1.0);
  Mat23 J_pose;
  Mat2 J_lm;
  const Vec2 z = range_bearing(pose, landmark, &J_pose, &J_lm);
  EXPECT_NEAR(z(0), std::hypot(-3.5, -0.3), 1e-14);
  EXPECT_NEAR(z(1), wrap_angle(std::atan2(-0.3, -3.5) - 3.0), 1e-14);
  const Mat23 num_pose =
      numeric_jacobian<2, 3>([&](const Vec3& p) { return range_bearing(p, landmark); }, pose, true);
  const Mat2 num_lm =
      numeric_jacobian<2, 2>([&](const Vec2& m) { return range_bearing(pose, m); }, landmark, true);
  EXPECT_LT((J_pose - num_pose).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_LT((J_lm - num_lm).cwiseAbs().maxCoeff(), 1e-8);
}

TEST(SlamModels, InverseMeasurementJacobiansMatchFiniteDifferences) {
  const Vec3 pose(-1.0, 2.0, -2.2);
  const Vec2 z(4.2, 0.9);
  Mat23 G_p;
  Mat2 G_z;
  const Vec2 m = landmark_from_range_bearing(pose, z, &G_p, &G_z);
  const Mat23 num_p = numeric_jacobian<2, 3>(
      [&](const Vec3& p) { return landmark_from_range_bearing(p, z); }, pose);
  const Mat2 num_z = numeric_jacobian<2, 2>(
      [&](const Vec2& zz) { return landmark_from_range_bearing(pose, zz); }, z);
  EXPECT_LT((G_p - num_p).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_LT((G_z - num_z).cwiseAbs().maxCoeff(), 1e-8);
  // Round trip, and G_z = (d z / d m)^-1 at a fixed pose.
  const Vec2 z_back = range_bearing(pose, m);
  EXPECT_NEAR(z_back(0), z(0), 1e-12);
  EXPECT_NEAR(z_back(1), z(1), 1e-12);
  Mat2 H_m;
  range_bearing(pose, m, nullptr, &H_m);
  EXPECT_LT((G_z * H_m - Mat2::Identity()).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(SlamModels, PoseNeesWrapsTheHeadingError) {
  const Mat3 P = Vec3(0.04, 0.09, 0.01).asDiagonal();
  // Heading error across the +-pi seam is small (0.1 rad), not ~2 pi.
  const Vec3 truth(1.2, 0.0, kPi - 0.05);
  const Vec3 estimate(1.0, 0.3, -kPi + 0.05);
  const double expected = 0.2 * 0.2 / 0.04 + 0.3 * 0.3 / 0.09 + 0.1 * 0.1 / 0.01;
  EXPECT_NEAR(pose_nees(truth, estimate, P), expected, 1e-9);
  EXPECT_TRUE(std::isinf(pose_nees(truth, estimate, Mat3::Zero())));
}

}  // namespace
}  // namespace fleetform::slam
