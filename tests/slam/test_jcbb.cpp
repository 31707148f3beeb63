// The `jcbb` association: the branch and bound against brute-force enumeration of every joint
// hypothesis, a loop closure after drift that nearest neighbour gets wrong, and the tentative
// stage (spurious detections never reach the map).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "fleetform/common/rng.hpp"
#include "fleetform/slam/chi2.hpp"
#include "fleetform/slam/ekf_slam.hpp"
#include "fleetform/slam/models.hpp"
#include "fleetform/slam/sensors.hpp"

namespace fleetform::slam {
namespace {

struct Best {
  int pairs = 0;
  double d2 = 0.0;
  std::vector<int> assignment;
};

/// Joint d^2 of a hypothesis from the dense state: H (2k x n) stacked, S = H P H^T + R.
double dense_joint_d2(const EkfSlam& f, const std::vector<LandmarkObservation>& obs,
                      const std::vector<int>& a, const Mat2& R, bool& ok) {
  const Eigen::MatrixXd P = f.covariance();
  const int n = f.state_size();
  std::vector<int> idx;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i] >= 0) idx.push_back(static_cast<int>(i));
  const int k = static_cast<int>(idx.size());
  ok = true;
  if (k == 0) return 0.0;
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(2 * k, n);
  Eigen::VectorXd nu(2 * k);
  Eigen::MatrixXd Rk = Eigen::MatrixXd::Zero(2 * k, 2 * k);
  for (int p = 0; p < k; ++p) {
    const int i = idx[static_cast<std::size_t>(p)];
    const int j = a[static_cast<std::size_t>(i)];
    Mat23 Hr;
    Mat2 Hm;
    const Vec2 zh = range_bearing(f.pose(), f.landmark(j), &Hr, &Hm);
    H.block(2 * p, 0, 2, 3) = Hr;
    H.block(2 * p, 3 + 2 * j, 2, 2) = Hm;
    const auto& o = obs[static_cast<std::size_t>(i)];
    nu(2 * p) = o.range_m - zh(0);
    nu(2 * p + 1) = wrap_angle(o.bearing_rad - zh(1));
    Rk.block(2 * p, 2 * p, 2, 2) = R;
    // Individual gate of this pair.
    const Mat2 S1 = Hr * P.topLeftCorner(3, 3) * Hr.transpose() +
                    Hr * P.block(0, 3 + 2 * j, 3, 2) * Hm.transpose() +
                    Hm * P.block(3 + 2 * j, 0, 2, 3) * Hr.transpose() +
                    Hm * P.block(3 + 2 * j, 3 + 2 * j, 2, 2) * Hm.transpose() + R;
    const Vec2 nu1 = nu.segment<2>(2 * p);
    if (!(nu1.dot(S1.inverse() * nu1) <= f.config().gate_chi2)) ok = false;
  }
  const Eigen::MatrixXd S = H * P * H.transpose() + Rk;
  return nu.dot(S.ldlt().solve(nu));
}

void enumerate(const EkfSlam& f, const std::vector<LandmarkObservation>& obs, const Mat2& R,
               std::vector<int>& a, std::vector<char>& used, std::size_t i, Best& best) {
  if (i == obs.size()) {
    bool ok = true;
    const double d2 = dense_joint_d2(f, obs, a, R, ok);
    int k = 0;
    for (int e : a) k += e >= 0;
    if (!ok) return;
    if (k > 0 && !(d2 <= chi2_quantile(f.config().jcbb.joint_confidence, 2.0 * k))) return;
    if (k > best.pairs || (k == best.pairs && d2 < best.d2)) best = {k, d2, a};
    return;
  }
  a[i] = -1;
  enumerate(f, obs, R, a, used, i + 1, best);
  for (int j = 0; j < f.landmark_count(); ++j) {
    if (used[static_cast<std::size_t>(j)]) continue;
    used[static_cast<std::size_t>(j)] = 1;
    a[i] = j;
    enumerate(f, obs, R, a, used, i + 1, best);
    used[static_cast<std::size_t>(j)] = 0;
    a[i] = -1;
  }
}

TEST(Jcbb, MatchesBruteForceOnSmallRandomCases) {
  int nontrivial = 0;  // cases where the joint test rejects a set of individually compatible pairs
  for (std::uint64_t seed = 1; seed <= 60; ++seed) {
    Rng rng(seed);
    SlamConfig config;
    config.association = DataAssociation::known;
    config.initial_position_std = 0.2 + 0.3 * rng.uniform(0.0, 1.0);
    config.initial_heading_std_deg = 3.0;
    config.sensor.range_noise = 0.1;
    config.sensor.bearing_noise_deg = 3.0;
    EkfSlam f(config, 0.3, Vec3(0.0, 0.0, 0.0));
    // A cluster of 4-5 landmarks 0.4-0.8 m apart, so that several hypotheses are compatible.
    const int n = 4 + static_cast<int>(seed % 2);
    std::vector<Vec2> truth;
    for (int j = 0; j < n; ++j) {
      truth.emplace_back(3.0 + rng.uniform(-0.8, 0.8), rng.uniform(-0.8, 0.8));
    }
    std::vector<LandmarkObservation> first;
    for (int j = 0; j < n; ++j) {
      const Vec2 z = range_bearing(Vec3::Zero(), truth[static_cast<std::size_t>(j)]);
      first.push_back({z(0), z(1), j});
    }
    f.update(first);
    f.predict({0.3, 0.1}, 0.5);
    const Vec3 pose_truth = motion_model(Vec3::Zero(), 0.3, 0.1, 0.5);
    const int m = 3 + static_cast<int>(seed % 2);
    std::vector<LandmarkObservation> obs;
    for (int i = 0; i < m; ++i) {
      const int j = static_cast<int>(rng.uniform(0.0, n - 1e-9));
      Vec2 z = range_bearing(pose_truth, truth[static_cast<std::size_t>(j)]);
      z(0) += 0.15 * rng.normal();
      z(1) += 0.06 * rng.normal();
      if (i == m - 1 && seed % 3 == 0) z(0) += 1.5;  // a spurious one
      obs.push_back({z(0), z(1), -1});
    }
    std::vector<int> out(obs.size(), -7);
    f.associate_jcbb(obs, out);
    Best best;
    std::vector<int> a(obs.size(), -1);
    std::vector<char> used(static_cast<std::size_t>(n), 0);
    const double bs = config.sensor.bearing_noise_deg * kPi / 180.0;
    Mat2 R;
    R << 0.01, 0.0, 0.0, bs * bs;
    enumerate(f, obs, R, a, used, 0, best);
    ASSERT_EQ(out, best.assignment) << "seed " << seed;
    if (best.pairs > 0) {
      EXPECT_NEAR(f.last_joint_d2(), best.d2, 1e-9 * (1.0 + best.d2)) << "seed " << seed;
    }
    // Non-trivial: the greedy per-observation choice differs from the joint optimum.
    std::vector<int> greedy(obs.size(), -1);
    std::vector<char> g_used(static_cast<std::size_t>(n), 0);
    for (std::size_t i = 0; i < obs.size(); ++i) {
      double b = config.gate_chi2;
      for (int j = 0; j < n; ++j) {
        std::vector<int> single(obs.size(), -1);
        single[i] = j;
        bool ok = true;
        const double d2 = dense_joint_d2(f, obs, single, R, ok);
        if (!g_used[static_cast<std::size_t>(j)] && d2 <= b) {
          b = d2;
          greedy[i] = j;
        }
      }
      if (greedy[i] >= 0) g_used[static_cast<std::size_t>(greedy[i])] = 1;
    }
    nontrivial += greedy != best.assignment;
  }
  EXPECT_GE(nontrivial, 5) << "the random cases should exercise the joint test";
}

TEST(Jcbb, AssociateChecksTheOutputSize) {
  SlamConfig config;
  EkfSlam f(config, 0.3, Vec3::Zero());
  std::vector<LandmarkObservation> obs(2);
  std::vector<int> out(1);
  EXPECT_THROW(f.associate_jcbb(obs, out), std::invalid_argument);
}

/// A 3 x 3 grid of landmarks 1 m apart seen from the start; then the filter drifts (odometry with
/// a large noise floor while the robot's belief stays put: the position std grows to 0.45 m along
/// the heading) and the true pose is 0.7 m ahead when it sees the grid again: the loop closure.
/// The far columns come first in each scan, so a one-by-one nearest neighbour pairs them with
/// the column in front.
struct LoopResult {
  int entries = 0;
  double pose_error_m = 0.0;
  int wrong_ids = 0;  // entries whose creating detection and position disagree
};

LoopResult loop_closure(DataAssociation association) {
  SlamConfig config;
  config.association = association;
  config.sensor.range_noise = 0.03;
  config.sensor.bearing_noise_deg = 0.5;
  config.odometry_noise = 0.0;
  config.odometry_noise_floor = 0.2;
  const double half_track = 20.0;  // heading drift small against the position drift
  std::vector<Vec2> grid;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) grid.emplace_back(5.0 - c, -1.0 + r);
  Vec3 truth(0.0, 0.0, 0.0);
  EkfSlam f(config, half_track, truth);
  RangeBearingSensorConfig sensor = config.sensor;
  sensor.range = 10.0;
  Rng rng(42);
  std::vector<LandmarkObservation> scan;
  for (int k = 0; k < 5; ++k) {
    sense_landmarks(truth, grid, sensor, rng, scan);
    f.update(scan);
  }
  for (int k = 0; k < 1000; ++k) f.predict({0.0, 0.0}, 0.1);  // position std ~0.45 m
  truth = Vec3(0.7, 0.0, 0.0);
  for (int k = 0; k < 3; ++k) {
    sense_landmarks(truth, grid, sensor, rng, scan);
    f.update(scan);
  }
  LoopResult r;
  r.entries = f.landmark_count();
  r.pose_error_m = (f.pose().head<2>() - truth.head<2>()).norm();
  for (int i = 0; i < f.landmark_count(); ++i) {
    const Vec2& m = f.landmark(i);
    const Vec2& t = grid[static_cast<std::size_t>(f.landmark_true_id(i))];
    r.wrong_ids += (m - t).norm() > 0.3;
  }
  return r;
}

TEST(Jcbb, LoopClosureAfterDriftThatNearestGetsWrong) {
  const LoopResult nearest = loop_closure(DataAssociation::nearest);
  const LoopResult jcbb = loop_closure(DataAssociation::jcbb);
  EXPECT_GT(nearest.entries + nearest.wrong_ids, 9) << "nearest: duplicates or wrong merges";
  EXPECT_GT(nearest.pose_error_m, 0.2);
  EXPECT_EQ(jcbb.entries, 9);
  EXPECT_EQ(jcbb.wrong_ids, 0);
  EXPECT_LT(jcbb.pose_error_m, 0.1);
}

TEST(Jcbb, SpuriousDetectionsNeverReachTheMapAndRealOnesAreConfirmed) {
  SlamConfig config;
  config.association = DataAssociation::jcbb;
  config.jcbb.confirmations = 3;
  config.jcbb.window_scans = 5;
  EkfSlam f(config, 0.3, Vec3::Zero());
  const std::vector<Vec2> landmarks = {{3.0, 0.0}, {0.0, 3.0}, {-3.0, 0.5}};
  RangeBearingSensorConfig sensor = config.sensor;
  Rng rng(7);
  std::vector<LandmarkObservation> scan;
  int tentative_seen = 0;
  for (int k = 0; k < 40; ++k) {
    sense_landmarks(Vec3::Zero(), landmarks, sensor, rng, scan);
    // One clutter detection per scan, somewhere new every time.
    scan.push_back({rng.uniform(1.0, 5.0), rng.uniform(-kPi, kPi), -1});
    const UpdateStats s = f.update(scan);
    tentative_seen += s.tentative;
    if (k < 2) {
      EXPECT_EQ(f.landmark_count(), 0) << "not confirmed yet after " << k + 1 << " scans";
    }
  }
  EXPECT_EQ(f.landmark_count(), 3);
  for (int i = 0; i < 3; ++i) EXPECT_GE(f.landmark_true_id(i), 0);
  EXPECT_GT(tentative_seen, 40);
  EXPECT_LE(f.tentative_count(), 5) << "unconfirmed clutter is dropped after the window";
}

TEST(Jcbb, ConfigIsValidated) {
  SlamConfig config;
  config.jcbb.confirmations = 0;
  config.jcbb.joint_confidence = 1.0;
  ConfigErrors errors;
  config.validate(errors);
  ASSERT_GE(errors.size(), 2u);
  EXPECT_EQ(errors[0].key, "jcbb.joint_confidence");
  EXPECT_EQ(errors[1].key, "jcbb.confirmations");
  config = SlamConfig{};
  config.jcbb.window_scans = 2;
  errors.clear();
  config.validate(errors);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].key, "jcbb.window_scans");
}

}  // namespace
}  // namespace fleetform::slam
