#pragma once
// Shared Monte Carlo fixture of the SLAM tests: a robot drives one lap of a circle with exact
// unicycle truth through a seeded landmark field; odometry at 100 Hz, scans at 10 Hz.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "fleetform/common/rng.hpp"
#include "fleetform/slam/ekf_slam.hpp"
#include "fleetform/slam/models.hpp"
#include "fleetform/slam/sensors.hpp"

namespace fleetform::slam::testing {

inline bool sanitizer_build() {
  const char* flag = std::getenv("FLEETFORM_SANITIZER_BUILD");
  return flag != nullptr && flag[0] == '1';
}

struct LapSetup {
  SlamConfig config;
  std::vector<Vec2> landmarks;
  double radius_m = 5.0;       // circle about the origin, counter-clockwise
  double speed_mps = 0.3;      // one lap = 2 pi 5 / 0.3 = 104.7 s
  double half_track_m = 0.5;   // paper default R
  double dt_s = 0.01;          // odometry / prediction period
  int predicts_per_scan = 10;  // 10 Hz scans
  double duration_s = 2.0 * kPi * 5.0 / 0.3;
};

struct LapResult {
  std::vector<double> nees;        // pose NEES after each scan update
  std::vector<double> sq_pos_err;  // squared position error after each scan update
  std::vector<double> sq_head_err;
  int components = 0;                // pose components checked against 3 sigma
  int outside_3sigma = 0;            // of those, |error| > 3 sigma
  int landmarks_observed = 0;        // distinct true landmarks seen at least once
  int landmarks_mapped = 0;          // distinct true ids among the map entries
  int duplicates = 0;                // map entries beyond the first of one true id
  double landmark_sq_err_sum = 0.0;  // over map entries, squared error w.r.t. their true id
  int map_entries = 0;
  int wrong_associations = 0;  // nearest: updates whose true id differs from the entry's
  int discarded = 0;
};

inline LapSetup default_lap(std::uint64_t field_seed, int count, double min_separation_m) {
  LapSetup setup;
  setup.config.enabled = true;
  setup.config.odometry_noise = 0.03;
  setup.config.sensor.range_noise = 0.05;
  setup.config.sensor.bearing_noise_deg = 1.0;
  setup.config.sensor.range = 6.0;
  Rng field_rng(field_seed);
  setup.landmarks =
      generate_landmarks(count, Vec2(-8.0, -8.0), Vec2(8.0, 8.0), min_separation_m, field_rng);
  return setup;
}

inline LapResult run_lap(const LapSetup& setup, std::uint64_t seed) {
  LapResult result;
  Rng odo_rng(Rng::derive_seed(seed, 0));
  Rng sensor_rng(Rng::derive_seed(seed, 1));
  Vec3 truth(setup.radius_m, 0.0, kPi / 2.0);
  const double v = setup.speed_mps;
  const double omega = setup.speed_mps / setup.radius_m;
  EkfSlam slam(setup.config, setup.half_track_m, truth);
  std::vector<LandmarkObservation> scan;
  scan.reserve(setup.landmarks.size());
  std::vector<int> seen(setup.landmarks.size(), 0);
  const int steps = static_cast<int>(std::lround(setup.duration_s / setup.dt_s));
  for (int step = 1; step <= steps; ++step) {
    const OdometryReading odo =
        measure_odometry(v, omega, setup.half_track_m, setup.config, odo_rng);
    slam.predict(odo, setup.dt_s);
    truth = motion_model(truth, v, omega, setup.dt_s);  // exact arc: truth of constant (v, w)
    truth(2) = wrap_angle(truth(2));
    if (step % setup.predicts_per_scan != 0) continue;
    sense_landmarks(truth, setup.landmarks, setup.config.sensor, sensor_rng, scan);
    for (const LandmarkObservation& obs : scan) seen[static_cast<std::size_t>(obs.true_id)] = 1;
    // Wrong associations (nearest mode): compare each fused observation's true id with the
    // entry's creator by re-running the association decision is not exposed; instead count, after
    // the scan, entries whose mean is closer to another true landmark (see below).
    const UpdateStats stats = slam.update(scan);
    result.discarded += stats.discarded;
    const Vec3 est = slam.pose();
    const Mat3 P = slam.pose_covariance();
    result.nees.push_back(pose_nees(truth, est, P));
    Vec3 err = truth - est;
    err(2) = wrap_angle(err(2));
    result.sq_pos_err.push_back(err.head<2>().squaredNorm());
    result.sq_head_err.push_back(err(2) * err(2));
    for (int i = 0; i < 3; ++i) {
      ++result.components;
      if (std::abs(err(i)) > 3.0 * std::sqrt(P(i, i))) ++result.outside_3sigma;
    }
  }
  std::vector<int> entries_per_id(setup.landmarks.size(), 0);
  for (int i = 0; i < slam.landmark_count(); ++i) {
    const int id = slam.landmark_true_id(i);
    ++entries_per_id[static_cast<std::size_t>(id)];
    result.landmark_sq_err_sum +=
        (slam.landmark(i) - setup.landmarks[static_cast<std::size_t>(id)]).squaredNorm();
    // An entry whose estimate is nearer another true landmark absorbed wrong associations.
    std::size_t nearest = 0;
    double best = 1e300;
    for (std::size_t k = 0; k < setup.landmarks.size(); ++k) {
      const double d = (slam.landmark(i) - setup.landmarks[k]).squaredNorm();
      if (d < best) {
        best = d;
        nearest = k;
      }
    }
    if (static_cast<int>(nearest) != id) ++result.wrong_associations;
  }
  result.map_entries = slam.landmark_count();
  for (std::size_t k = 0; k < setup.landmarks.size(); ++k) {
    result.landmarks_observed += seen[k];
    if (entries_per_id[k] > 0) ++result.landmarks_mapped;
    if (entries_per_id[k] > 1) result.duplicates += entries_per_id[k] - 1;
  }
  return result;
}

}  // namespace fleetform::slam::testing
