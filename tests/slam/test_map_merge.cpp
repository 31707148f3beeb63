// Map management of the `jcbb` association: the merge of two entries equals the dense EKF update
// with the constraint "equal" followed by marginalisation, the difference test equals its dense
// form, and a landmark mapped twice after unmodelled drift is merged once the drift is corrected.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "fleetform/slam/ekf_slam.hpp"
#include "fleetform/slam/models.hpp"

namespace fleetform::slam {
namespace {

LandmarkObservation seen_from(const Vec3& pose, const Vec2& landmark, int id) {
  const Vec2 z = range_bearing(pose, landmark, nullptr, nullptr);
  return {z(0), z(1), id};
}

/// A known-association filter with four correlated entries (observed from a moving pose).
EkfSlam correlated_filter() {
  SlamConfig c;
  c.association = DataAssociation::known;
  c.odometry_noise = 0.05;
  EkfSlam f(c, 0.2, Vec3::Zero());
  const std::vector<Vec2> marks = {Vec2(3.0, 1.0), Vec2(1.0, 3.0), Vec2(-2.0, 2.0), Vec2(3.2, 1.1)};
  Vec3 truth = Vec3::Zero();
  for (int step = 0; step < 6; ++step) {
    const OdometryReading odo{0.3, 0.2};
    truth = motion_model(truth, odo.v, odo.omega, 1.0);
    f.predict({odo.v * 1.03, odo.omega * 0.97}, 1.0);  // a small unmodelled bias
    std::vector<LandmarkObservation> scan;
    for (std::size_t k = 0; k < marks.size(); ++k) {
      if (step % 2 == static_cast<int>(k % 2) || step == 0) {
        scan.push_back(seen_from(truth, marks[k], static_cast<int>(k)));
      }
    }
    f.update(scan);
  }
  return f;
}

TEST(MapMerge, EqualsTheDenseConstraintUpdateAndMarginalisation) {
  EkfSlam f = correlated_filter();
  ASSERT_EQ(f.landmark_count(), 4);
  const int keep = 0, drop = 3;
  const Eigen::VectorXd x = f.mean();
  const Eigen::MatrixXd P = f.covariance();
  const int n = f.state_size();
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(2, n);
  H.block(0, 3 + 2 * keep, 2, 2) = Mat2::Identity();
  H.block(0, 3 + 2 * drop, 2, 2) = -Mat2::Identity();
  const Eigen::MatrixXd S = H * P * H.transpose();
  const Eigen::VectorXd delta = H * x;
  EXPECT_NEAR(f.entry_difference_d2(keep, drop), delta.dot(S.ldlt().solve(delta)), 1e-9);
  EXPECT_NEAR(f.entry_difference_d2(drop, keep), f.entry_difference_d2(keep, drop), 1e-9);

  const Eigen::MatrixXd K = P * H.transpose() * S.inverse();
  Eigen::VectorXd x_post = x - K * delta;
  const Eigen::MatrixXd P_post = P - K * S * K.transpose();
  // Marginalise `drop`: keep every index but its two.
  std::vector<int> kept;
  for (int i = 0; i < n; ++i) {
    if (i != 3 + 2 * drop && i != 4 + 2 * drop) kept.push_back(i);
  }
  f.merge_entries(keep, drop);
  ASSERT_EQ(f.landmark_count(), 3);
  ASSERT_EQ(f.state_size(), n - 2);
  const Eigen::MatrixXd P_filter = f.covariance();
  for (std::size_t i = 0; i < kept.size(); ++i) {
    const double expected =
        i == 2 ? wrap_angle(x_post(kept[i])) : x_post(kept[i]);  // the heading wrapped
    EXPECT_NEAR(f.mean()(static_cast<Eigen::Index>(i)), expected, 1e-9) << i;
    for (std::size_t j = 0; j < kept.size(); ++j) {
      EXPECT_NEAR(P_filter(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)),
                  P_post(kept[i], kept[j]), 1e-12)
          << i << "," << j;
    }
  }
  // The entries after the dropped one keep their ids (here none after it); keep's id stays.
  EXPECT_EQ(f.landmark_true_id(0), 0);
  EXPECT_THROW(f.merge_entries(1, 1), std::invalid_argument);
  EXPECT_THROW(f.merge_entries(0, 3), std::invalid_argument);
}

TEST(MapMerge, RemovingAMiddleEntryShiftsTheLaterOnes) {
  EkfSlam f = correlated_filter();
  const Vec2 last = f.landmark(3);
  const Mat2 last_cov = f.landmark_covariance(3);
  const Eigen::MatrixXd P = f.covariance();
  f.merge_entries(0, 1);  // entry 1 leaves; 2 and 3 become 1 and 2
  EXPECT_EQ(f.landmark_true_id(1), 2);
  EXPECT_EQ(f.landmark_true_id(2), 3);
  // Entry 3 was not part of the constraint but is correlated with it: it moves by the update,
  // and its covariance does not grow.
  EXPECT_GT((f.landmark(2) - last).norm(), 0.0);
  EXPECT_LE(f.landmark_covariance(2).trace(), last_cov.trace() + 1e-15);
  EXPECT_TRUE(f.covariance().isApprox(f.covariance().transpose()));
  (void)P;
}

/// One landmark mapped twice: a sensor that reports landmark A twice in every scan (two
/// reflectors on one post, 5 cm apart) during A's tentative stage makes two tentative landmarks
/// (a tentative landmark is re-observed at most once per scan), confirmed in the same scan as two
/// map entries. From the next scan on, single detections of A pair with one of them; the two are
/// then jointly compatible and merged.
struct DoubleRun {
  int entries = 0;
  int merged = 0;
  Vec2 a = Vec2::Zero();
};

DoubleRun double_detection_run(double merge_chi2) {
  SlamConfig c;
  c.association = DataAssociation::jcbb;
  c.jcbb.merge_chi2 = merge_chi2;
  EkfSlam f(c, 0.2, Vec3::Zero());
  const Vec2 A(3.0, 1.0), B(-1.0, 4.0);
  DoubleRun r;
  Vec3 truth = Vec3::Zero();
  for (int k = 0; k < 12; ++k) {
    std::vector<LandmarkObservation> obs = {seen_from(truth, A, -1), seen_from(truth, B, -1)};
    if (k < 3) obs.push_back(seen_from(truth, A + Vec2(0.05, 0.0), -1));
    r.merged += f.update(obs).merged;
    f.predict({0.1, 0.05}, 0.5);
    truth = motion_model(truth, 0.1, 0.05, 0.5);
  }
  r.entries = f.landmark_count();
  r.a = f.landmark(0);
  return r;
}

TEST(MapMerge, ALandmarkMappedTwiceIsMerged) {
  const DoubleRun without = double_detection_run(0.0);
  EXPECT_EQ(without.entries, 3);  // A twice and B
  EXPECT_EQ(without.merged, 0);
  const DoubleRun with = double_detection_run(9.21);
  EXPECT_EQ(with.entries, 2);
  EXPECT_EQ(with.merged, 1);
  EXPECT_LT((with.a - Vec2(3.0, 1.0)).norm(), 0.1);
}

}  // namespace
}  // namespace fleetform::slam
