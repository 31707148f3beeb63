// EKF-SLAM algebra (docs/design.md §5.1-5.3): the O(n) prediction and O(n^2) Joseph update against
// dense textbook formulas, information adding up for repeated observations, covariance invariants.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "fleetform/common/rng.hpp"
#include "fleetform/slam/ekf_slam.hpp"
#include "fleetform/slam/models.hpp"

namespace fleetform::slam {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

constexpr double kDeg = kPi / 180.0;

SlamConfig test_config(DataAssociation association = DataAssociation::known) {
  SlamConfig config;
  config.enabled = true;
  config.association = association;
  config.sensor.range = 50.0;
  config.odometry_noise = 0.05;
  config.initial_position_std = 0.1;
  config.initial_heading_std_deg = 3.0;
  config.max_landmarks = 10;
  return config;
}

LandmarkObservation observe(const Vec3& pose, const Vec2& landmark, int id) {
  const Vec2 z = range_bearing(pose, landmark);
  return {z(0), z(1), id};
}

// A filter with a few landmarks mapped and some motion, so that every block of P is non-zero.
EkfSlam make_filter(Rng& rng) {
  EkfSlam slam(test_config(), 0.5, Vec3(0.0, 0.0, 0.3));
  const std::vector<Vec2> landmarks = {{3.0, 1.0}, {-2.0, 4.0}, {1.0, -5.0}, {6.0, 6.0}};
  Vec3 truth(0.0, 0.0, 0.3);
  for (int k = 0; k < 5; ++k) {
    slam.predict({0.4, 0.2}, 0.5);
    truth = motion_model(truth, 0.4, 0.2, 0.5);
    std::vector<LandmarkObservation> scan;
    for (std::size_t i = 0; i < landmarks.size(); ++i) {
      LandmarkObservation obs = observe(truth, landmarks[i], static_cast<int>(i));
      obs.range_m += 0.05 * rng.normal();
      obs.bearing_rad += kDeg * rng.normal();
      scan.push_back(obs);
    }
    slam.update(scan);
  }
  return slam;
}

void expect_symmetric_psd(const MatrixXd& P) {
  EXPECT_EQ((P - P.transpose()).cwiseAbs().maxCoeff(), 0.0);  // exactly symmetric
  const Eigen::SelfAdjointEigenSolver<MatrixXd> eig(P);
  EXPECT_GT(eig.eigenvalues().minCoeff(), -1e-12 * eig.eigenvalues().maxCoeff());
}

TEST(EkfSlam, PredictionMatchesDenseFormulaAndLeavesTheMapBlockUntouched) {
  Rng rng(3);
  EkfSlam slam = make_filter(rng);
  const int n = slam.state_size();
  ASSERT_EQ(n, 11);
  const VectorXd x0 = slam.mean();
  const MatrixXd P0 = slam.covariance();
  const OdometryReading odo{0.35, -0.25};
  const double dt = 0.3;
  slam.predict(odo, dt);

  // Dense reference: P' = F P F^T + G Sigma_u G^T with F = blkdiag(J_pose_pose, I).
  Mat3 J_pose;
  Mat32 J_vw;
  const Vec3 pose1 = motion_model(x0.head<3>(), odo.v, odo.omega, dt, &J_pose, &J_vw);
  MatrixXd F = MatrixXd::Identity(n, n);
  F.topLeftCorner<3, 3>() = J_pose;
  const Mat32 G = J_vw * body_from_wheel_jacobian(0.5);
  const double ur = odo.v + 0.5 * odo.omega, ul = odo.v - 0.5 * odo.omega;
  const double rel = 0.05, fl = 1e-3;
  const Vec2 var(rel * rel * ur * ur + fl * fl, rel * rel * ul * ul + fl * fl);
  MatrixXd Q = MatrixXd::Zero(n, n);
  Q.topLeftCorner<3, 3>() = G * var.asDiagonal() * G.transpose();
  const MatrixXd expected = F * P0 * F.transpose() + Q;
  EXPECT_LT((slam.covariance() - expected).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_NEAR(slam.pose()(0), pose1(0), 1e-14);
  EXPECT_NEAR(slam.pose()(1), pose1(1), 1e-14);
  EXPECT_NEAR(slam.pose()(2), wrap_angle(pose1(2)), 1e-14);
  // Map mean and landmark-landmark block bit-for-bit untouched.
  EXPECT_EQ(slam.mean().tail(n - 3), x0.tail(n - 3));
  EXPECT_EQ(slam.covariance().bottomRightCorner(n - 3, n - 3), P0.bottomRightCorner(n - 3, n - 3));
  expect_symmetric_psd(slam.covariance());
}

TEST(EkfSlam, UpdateMatchesDenseJosephForm) {
  Rng rng(5);
  EkfSlam slam = make_filter(rng);
  const int n = slam.state_size();
  const VectorXd x0 = slam.mean();
  const MatrixXd P0 = slam.covariance();
  const int j = 2;
  const LandmarkObservation obs{5.3, -1.1, slam.landmark_true_id(j)};
  const UpdateStats stats = slam.update(std::vector<LandmarkObservation>{obs});
  EXPECT_EQ(stats.updated, 1);

  Mat23 H_r;
  Mat2 H_m;
  const Vec2 z_hat = range_bearing(x0.head<3>(), x0.segment<2>(3 + 2 * j), &H_r, &H_m);
  MatrixXd H = MatrixXd::Zero(2, n);
  H.leftCols<3>() = H_r;
  H.middleCols<2>(3 + 2 * j) = H_m;
  Mat2 R;
  R << 0.05 * 0.05, 0.0, 0.0, kDeg * kDeg;
  const MatrixXd S = H * P0 * H.transpose() + R;
  const MatrixXd K = P0 * H.transpose() * S.inverse();
  const MatrixXd IKH = MatrixXd::Identity(n, n) - K * H;
  const MatrixXd expected = IKH * P0 * IKH.transpose() + K * R * K.transpose();
  Vec2 nu = Vec2(obs.range_m, obs.bearing_rad) - z_hat;
  nu(1) = wrap_angle(nu(1));
  VectorXd x1 = x0 + K * nu;
  x1(2) = wrap_angle(x1(2));
  EXPECT_LT((slam.covariance() - expected).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_LT((slam.mean() - x1).cwiseAbs().maxCoeff(), 1e-12);
  expect_symmetric_psd(slam.covariance());
}

TEST(EkfSlam, NewLandmarkUsesTheInverseMeasurementJacobians) {
  Rng rng(9);
  EkfSlam slam = make_filter(rng);
  const int n = slam.state_size();
  const VectorXd x0 = slam.mean();
  const MatrixXd P0 = slam.covariance();
  const LandmarkObservation obs{4.0, 2.5, 77};
  const UpdateStats stats = slam.update(std::vector<LandmarkObservation>{obs});
  EXPECT_EQ(stats.created, 1);
  ASSERT_EQ(slam.state_size(), n + 2);
  EXPECT_EQ(slam.landmark_true_id(slam.landmark_count() - 1), 77);

  Mat23 G_p;
  Mat2 G_z;
  const Vec2 m = landmark_from_range_bearing(x0.head<3>(), Vec2(4.0, 2.5), &G_p, &G_z);
  // Dense reference: P_aug = A P A^T + B R B^T with A = [I; G_p 0], B = [0; G_z].
  MatrixXd A = MatrixXd::Zero(n + 2, n);
  A.topRows(n).setIdentity();
  A.bottomLeftCorner(2, 3) = G_p;
  MatrixXd B = MatrixXd::Zero(n + 2, 2);
  B.bottomRows<2>() = G_z;
  Mat2 R;
  R << 0.05 * 0.05, 0.0, 0.0, kDeg * kDeg;
  const MatrixXd expected = A * P0 * A.transpose() + B * R * B.transpose();
  EXPECT_LT((slam.covariance() - expected).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_LT((slam.landmark(slam.landmark_count() - 1) - m).cwiseAbs().maxCoeff(), 1e-14);
  expect_symmetric_psd(slam.covariance());
}

TEST(EkfSlam, RepeatedObservationFromAKnownPoseAddsInformation) {
  // Fixed pose with zero covariance, one landmark observed k + 1 times with the measurement it
  // predicts (zero innovation keeps the linearisation point fixed, so the linear-Gaussian theory
  // is exact): P_k = (P_0^-1 + k H^T R^-1 H)^-1, and since P_0 = G_z R G_z^T = (H^T R^-1 H)^-1
  // here, P_k = P_0 / (k + 1). The robot block stays exactly zero.
  SlamConfig config = test_config();
  config.initial_position_std = 0.0;
  config.initial_heading_std_deg = 0.0;
  const Vec3 pose(1.0, 2.0, 0.7);
  EkfSlam slam(config, 0.5, pose);
  const LandmarkObservation obs = observe(pose, Vec2(4.0, 6.0), 0);
  const std::vector<LandmarkObservation> scan{obs};
  slam.update(scan);
  const Mat2 P0 = slam.landmark_covariance(0);
  Mat2 H_m;
  range_bearing(pose, slam.landmark(0), nullptr, &H_m);
  const Mat2 R_inv = Vec2(1.0 / (0.05 * 0.05), 1.0 / (kDeg * kDeg)).asDiagonal();
  const Mat2 info = H_m.transpose() * R_inv * H_m;
  EXPECT_LT((P0 - info.inverse()).cwiseAbs().maxCoeff(), 1e-15);
  for (int k = 1; k <= 50; ++k) {
    slam.update(scan);
    const Mat2 expected = (P0.inverse() + k * info).inverse();
    EXPECT_LT((slam.landmark_covariance(0) - expected).norm(), 1e-12 * expected.norm()) << k;
    EXPECT_LT((slam.landmark_covariance(0) - P0 / (k + 1.0)).norm(), 1e-12 * P0.norm()) << k;
  }
  EXPECT_EQ(slam.pose_covariance(), Mat3::Zero());
  EXPECT_EQ(slam.pose(), pose);
  EXPECT_LT((slam.landmark(0) - Vec2(4.0, 6.0)).norm(), 1e-12);
}

TEST(EkfSlam, CovarianceStaysSymmetricPsdOverALongNoisyRun) {
  Rng rng(21);
  SlamConfig config = test_config(DataAssociation::nearest);
  config.max_landmarks = 20;
  config.sensor.range = 5.0;
  std::vector<Vec2> landmarks;
  for (int i = 0; i < 12; ++i)
    landmarks.emplace_back(6.0 * std::cos(i * 0.52), 6.0 * std::sin(i * 0.52));
  Vec3 truth(4.0, 0.0, kPi / 2);
  EkfSlam slam(config, 0.5, truth);
  std::vector<LandmarkObservation> scan;
  scan.reserve(landmarks.size());
  for (int step = 0; step < 6400; ++step) {  // one lap of radius 4 m
    const OdometryReading odo = measure_odometry(0.4, 0.1, 0.5, config, rng);
    slam.predict(odo, 0.01);
    truth = motion_model(truth, 0.4, 0.1, 0.01);
    if (step % 10 == 0) {
      sense_landmarks(truth, landmarks, config.sensor, rng, scan);
      slam.update(scan);
    }
    if (step % 500 == 0) expect_symmetric_psd(slam.covariance());
  }
  expect_symmetric_psd(slam.covariance());
  EXPECT_EQ(slam.landmark_count(), 12);  // every landmark once, no duplicates
}

TEST(EkfSlam, NearestAssociationGatesAndDiscardsAmbiguousObservations) {
  SlamConfig config = test_config(DataAssociation::nearest);
  config.initial_position_std = 0.0;
  config.initial_heading_std_deg = 0.0;
  const Vec3 pose(0.0, 0.0, 0.0);
  EkfSlam slam(config, 0.5, pose);
  // First sighting creates the landmark (the true id is recorded for evaluation only).
  UpdateStats s = slam.update(std::vector<LandmarkObservation>{{5.0, 0.0, 3}});
  EXPECT_EQ(s.created, 1);
  const Mat2 P = slam.landmark_covariance(0);
  // Innovation along the range axis with d^2 = dr^2 / (P_rr + R_rr) (pose exact, landmark on
  // the x axis so the range is the x coordinate): choose dr for d^2 = 4, 16 and 100.
  const double s_rr = P(0, 0) + 0.05 * 0.05;
  auto obs_at = [&](double d2) { return LandmarkObservation{5.0 + std::sqrt(d2 * s_rr), 0.0, 42}; };
  s = slam.update(std::vector<LandmarkObservation>{obs_at(16.0)});  // between 9.21 and 25
  EXPECT_EQ(s.discarded, 1);
  EXPECT_EQ(slam.landmark_count(), 1);
  s = slam.update(std::vector<LandmarkObservation>{obs_at(4.0)});  // inside the gate
  EXPECT_EQ(s.updated, 1);
  EXPECT_EQ(slam.landmark_count(), 1);
  EXPECT_EQ(slam.landmark_true_id(0), 3);  // the id of a fused observation is never used
  s = slam.update(std::vector<LandmarkObservation>{obs_at(100.0)});  // beyond new_landmark_chi2
  EXPECT_EQ(s.created, 1);
  EXPECT_EQ(slam.landmark_count(), 2);
  // One map entry is used at most once per scan: two returns of the same place in one scan ->
  // the second can only create or be discarded, never fuse into the same entry again.
  s = slam.update(std::vector<LandmarkObservation>{{5.0, 0.0, 3}, {5.0, 0.0, 3}});
  EXPECT_EQ(s.updated, 1);
}

TEST(EkfSlam, FullMapDropsNewLandmarks) {
  SlamConfig config = test_config();
  config.max_landmarks = 2;
  EkfSlam slam(config, 0.5, Vec3::Zero());
  const UpdateStats s =
      slam.update(std::vector<LandmarkObservation>{{3.0, 0.1, 0}, {4.0, 1.0, 1}, {5.0, -1.0, 2}});
  EXPECT_EQ(s.created, 2);
  EXPECT_EQ(s.dropped, 1);
  EXPECT_EQ(slam.landmark_count(), 2);
  EXPECT_EQ(slam.capacity(), 2);
}

TEST(EkfSlam, InvalidConfigurationOrHalfTrackThrowsInEveryBuildType) {
  SlamConfig config = test_config();
  EXPECT_NO_THROW(EkfSlam(config, 0.5, Vec3::Zero()));
  EXPECT_THROW(EkfSlam(config, 0.0, Vec3::Zero()), std::invalid_argument);
  config.max_landmarks = -1;
  EXPECT_THROW(EkfSlam(config, 0.5, Vec3::Zero()), std::invalid_argument);
  config = test_config();
  config.sensor.range_noise = 0.0;  // R singular
  EXPECT_THROW(EkfSlam(config, 0.5, Vec3::Zero()), std::invalid_argument);
}

TEST(EkfSlam, CorrelatedOdometryInflatesTheNoiseUntilALandmarkIsFused) {
  // Standing still (F = I), the pose covariance after N readings is sum_k Q (1 + k dt / tau) =
  // Q (N + dt N (N - 1) / (2 tau)): the white run's times (1 + dt (N - 1) / (2 tau)).
  SlamConfig config = test_config();
  config.odometry_noise_floor = 0.01;
  config.initial_position_std = 0.0;  // P starts at 0: P is the summed process noise
  config.initial_heading_std_deg = 0.0;
  SlamConfig correlated = config;
  correlated.odometry_correlation_s = 2.0;
  EkfSlam white(config, 0.5, Vec3::Zero()), inflated(correlated, 0.5, Vec3::Zero());
  const int N = 40;
  const double dt = 0.1;
  for (int k = 0; k < N; ++k) {
    white.predict({0.0, 0.0}, dt);
    inflated.predict({0.0, 0.0}, dt);
  }
  const double factor = 1.0 + dt * (N - 1) / (2.0 * correlated.odometry_correlation_s);
  EXPECT_TRUE(inflated.pose_covariance().isApprox(factor * white.pose_covariance(), 1e-12));
  // A fused detection resets the clock: the next reading adds Q once more, uninflated.
  ASSERT_EQ(inflated.update(std::vector<LandmarkObservation>{{3.0, 0.2, 0}}).created, 1);
  ASSERT_EQ(inflated.update(std::vector<LandmarkObservation>{{3.0, 0.2, 0}}).updated, 1);
  const Mat3 before = inflated.pose_covariance();
  inflated.predict({0.0, 0.0}, dt);
  const Mat3 q_white = white.pose_covariance() / N;  // one uninflated Q
  EXPECT_TRUE((inflated.pose_covariance() - before).isApprox(q_white, 1e-9));
}

}  // namespace
}  // namespace fleetform::slam
