// Pose inflation of the `jcbb` association: a detection of a mapped landmark seen after an
// unmodelled odometry error is outside the gate under the filter's pose covariance; the filter
// takes the smallest pose scale on the ladder 2, 4, 8, ... that pairs it, and then equals the
// dense EKF update from the inflated prior. An ambiguous inflated pairing is refused and leaves
// the covariance as it was.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "fleetform/slam/ekf_slam.hpp"
#include "fleetform/slam/models.hpp"

namespace fleetform::slam {
namespace {

LandmarkObservation seen_from(const Vec3& pose, const Vec2& landmark) {
  const Vec2 z = range_bearing(pose, landmark, nullptr, nullptr);
  return {z(0), z(1), -1};
}

SlamConfig inflating_config(double max_scale) {
  SlamConfig c;
  c.association = DataAssociation::jcbb;
  c.jcbb.confirmations = 1;  // detections of an empty map become entries at once
  c.jcbb.merge_chi2 = 0.0;
  c.jcbb.max_pose_inflation = max_scale;
  c.odometry_noise = 0.02;
  c.sensor.range_noise = 0.02;
  c.sensor.bearing_noise_deg = 1.0;
  return c;
}

/// Maps `marks` from the origin, then drives 1 m forward by odometry while the robot really
/// drove `true_advance_m`.
EkfSlam mapped_then_moved(double max_scale, const std::vector<Vec2>& marks, double true_advance_m,
                          Vec3* truth) {
  EkfSlam f(inflating_config(max_scale), 0.2, Vec3::Zero());
  std::vector<LandmarkObservation> scan;
  for (const Vec2& m : marks) scan.push_back(seen_from(Vec3::Zero(), m));
  f.update(scan);
  f.predict({0.5, 0.0}, 2.0);
  *truth = Vec3(true_advance_m, 0.0, 0.0);
  return f;
}

/// Dense d^2 of observation z against entry j with the pose block of P scaled by alpha.
double dense_d2(const EkfSlam& f, const Vec2& z, int j, double alpha) {
  Eigen::MatrixXd P = f.covariance();
  P.topLeftCorner<3, 3>() *= alpha;
  const int n = f.state_size();
  Mat23 Hr;
  Mat2 Hm;
  const Vec2 zhat = range_bearing(f.pose(), f.landmark(j), &Hr, &Hm);
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(2, n);
  H.leftCols<3>() = Hr;
  H.block(0, 3 + 2 * j, 2, 2) = Hm;
  const double sb = f.config().sensor.bearing_noise_deg * kPi / 180.0;
  const Mat2 R = Vec2(std::pow(f.config().sensor.range_noise, 2), sb * sb).asDiagonal();
  const Mat2 S = H * P * H.transpose() + R;
  Vec2 nu = z - zhat;
  nu(1) = wrap_angle(nu(1));
  return nu.dot(S.ldlt().solve(nu));
}

TEST(PoseInflation, TakesTheSmallestScaleThatPairsAndEqualsTheDenseUpdate) {
  const std::vector<Vec2> marks = {Vec2(3.0, 0.0), Vec2(-1.0, 3.0)};
  const double max_scale = 64.0;
  Vec3 truth;
  EkfSlam f = mapped_then_moved(max_scale, marks, 0.75, &truth);
  const LandmarkObservation obs = seen_from(truth, marks[0]);
  const Vec2 z(obs.range_m, obs.bearing_rad);
  // Brute force over the ladder: the first scale whose d^2 passes the gate.
  double expected = 0.0;
  for (double alpha = 2.0; alpha <= max_scale; alpha *= 2.0) {
    if (dense_d2(f, z, 0, alpha) <= f.config().gate_chi2) {
      expected = alpha;
      break;
    }
  }
  ASSERT_GT(dense_d2(f, z, 0, 1.0), f.config().new_landmark_chi2);  // would be a new landmark
  ASSERT_GE(expected, 4.0);                                         // and not at the first step
  ASSERT_GT(dense_d2(f, z, 1, max_scale), f.config().gate_chi2);    // the other entry never pairs

  // The dense EKF update from the inflated prior.
  Eigen::MatrixXd P = f.covariance();
  P.topLeftCorner<3, 3>() *= expected;
  Eigen::VectorXd x = f.mean();
  const int n = f.state_size();
  Mat23 Hr;
  Mat2 Hm;
  const Vec2 zhat = range_bearing(f.pose(), f.landmark(0), &Hr, &Hm);
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(2, n);
  H.leftCols<3>() = Hr;
  H.block(0, 3, 2, 2) = Hm;
  const double sb = kPi / 180.0;
  const Mat2 R = Vec2(0.02 * 0.02, sb * sb).asDiagonal();
  const Eigen::MatrixXd S = H * P * H.transpose() + R;
  const Eigen::MatrixXd K = P * H.transpose() * S.inverse();
  Vec2 nu = z - zhat;
  nu(1) = wrap_angle(nu(1));
  x += K * nu;
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd P_post = (I - K * H) * P * (I - K * H).transpose() + K * R * K.transpose();

  const std::vector<LandmarkObservation> scan = {obs};
  const UpdateStats s = f.update(scan);
  EXPECT_EQ(s.inflated, 1);
  EXPECT_EQ(s.updated, 1);
  EXPECT_EQ(f.landmark_count(), 2);
  EXPECT_TRUE(f.mean().isApprox(x, 1e-12));
  EXPECT_TRUE(f.covariance().isApprox(P_post, 1e-9));

  // Without inflation the same detection is not fused (the pose stays where odometry put it)
  // and, far from every entry, becomes a second entry of the landmark: a duplicate.
  Vec3 truth_off;
  EkfSlam off = mapped_then_moved(1.0, marks, 0.75, &truth_off);
  const Vec3 before = off.pose();
  const UpdateStats s_off = off.update(scan);
  EXPECT_EQ(s_off.inflated, 0);
  EXPECT_EQ(s_off.updated, 0);
  EXPECT_EQ(off.pose(), before);
  EXPECT_EQ(s_off.created, 1);
  EXPECT_EQ(off.landmark_count(), 3);
}

TEST(PoseInflation, RefusesAnAmbiguousPairingAndRestoresTheCovariance) {
  // Two entries mirrored about the path: the detection midway between them is equally
  // compatible with both under every scale, so no inflation may choose one.
  const std::vector<Vec2> marks = {Vec2(3.0, 0.2), Vec2(3.0, -0.2)};
  const double max_scale = 1024.0;
  Vec3 truth;
  EkfSlam f = mapped_then_moved(max_scale, marks, 0.75, &truth);
  const LandmarkObservation obs = seen_from(truth, Vec2(3.0, 0.0));
  const Vec2 z(obs.range_m, obs.bearing_rad);
  ASSERT_GT(dense_d2(f, z, 0, 1.0), f.config().new_landmark_chi2);
  ASSERT_LE(dense_d2(f, z, 0, max_scale), f.config().gate_chi2);
  ASSERT_LE(dense_d2(f, z, 1, max_scale), f.config().gate_chi2);
  const Eigen::MatrixXd P = f.covariance();
  const Eigen::VectorXd x = f.mean();
  const std::vector<LandmarkObservation> scan = {obs};
  const UpdateStats s = f.update(scan);
  EXPECT_EQ(s.inflated, 0);
  EXPECT_EQ(s.updated, 0);
  // Compatible with an entry under the largest scale: not a new landmark either.
  EXPECT_EQ(s.discarded, 1);
  EXPECT_EQ(s.created + s.tentative, 0);
  EXPECT_EQ(f.covariance(), P);  // bit for bit
  EXPECT_EQ(f.mean(), x);
}

TEST(PoseInflation, ValidatesTheBound) {
  SlamConfig c = inflating_config(0.5);
  ConfigErrors errors;
  c.validate(errors);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors.front().key, "jcbb.max_pose_inflation");
}

}  // namespace
}  // namespace fleetform::slam
