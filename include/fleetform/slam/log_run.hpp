#pragma once
// EKF-SLAM over a recorded log (`fleetform slam`, docs/slam.md): replays a SlamLog through
// EkfSlam, evaluates the map and trajectory against the log's truth, and fits the noise
// parameters from the innovations.
#include <vector>

#include "fleetform/slam/ekf_slam.hpp"
#include "fleetform/slam/log_format.hpp"

namespace fleetform::slam {

struct LogRunOptions {
  SlamConfig slam;             // association, noise, gates (slam.enabled is ignored)
  double half_track_m = 0.13;  // R (m); the default is an iRobot Create's (MRCLAM)
  /// Trajectory records: after every scan, and after an odometry record at least this long
  /// (s) after the last record.
  double trajectory_period_s = 0.1;
  /// Geometric evaluation (LogMetrics::geometric): an entry matches a true landmark only within
  /// this distance (m) after the alignment; keep it below half the smallest landmark spacing so
  /// that the one-to-one assignment is unambiguous.
  double match_gate_m = 0.3;
  /// Appends one error per invalid field (`half_track_m`, `trajectory_period_s`, `match_gate_m`,
  /// `slam.<key>`).
  void validate(ConfigErrors& errors) const;
};

struct TrajectoryRecord {
  double t_s = 0.0;
  Vec3 pose = Vec3::Zero();
  Mat3 covariance = Mat3::Zero();
  bool has_truth = false;
  Vec3 truth = Vec3::Zero();  // interpolated in the log's trajectory truth
};
struct TimedInnovation {
  double t_s = 0.0;
  Innovation innovation;
};
struct MapEntryEstimate {
  Vec2 xy = Vec2::Zero();
  Mat2 covariance = Mat2::Zero();
  int true_index = -1;  // SlamLog::landmark_ids index of the creating detection, or -1
};

/// A proper rigid 2-D transform p -> R(angle) p + t.
struct RigidTransform2 {
  double angle_rad = 0.0;
  Vec2 translation = Vec2::Zero();
  Vec2 apply(const Vec2& p) const;
};
/// Least-squares rigid alignment (Kabsch/Umeyama without scale, rotation without reflection):
/// the T minimising sum |T(from_k) - to_k|^2, in closed form for 2-D (angle = atan2 of the summed
/// cross and dot products of the centred points). @pre from.size() == to.size() (throws
/// std::invalid_argument otherwise); fewer than 2 points give the pure translation.
RigidTransform2 align_rigid_2d(const std::vector<Vec2>& from, const std::vector<Vec2>& to);

/// The label-free evaluation of the map (match_map_geometric): filled when the log has landmark
/// truth, whether or not its detections carry ids.
struct GeometricMetrics {
  bool evaluated = false;
  double gate_m = 0.0;
  int matched_landmarks = 0;     // true landmarks with an entry within the gate
  int extra_entries = 0;         // entries matching no true landmark
  double map_rmse_m = -1.0;      // over the matched entries; -1 if none
  RigidTransform2 alignment;     // map frame -> truth frame, found from the geometry alone
  int label_disagreements = -1;  // matched entries whose creating id is another landmark's; -1
                                 // without ids
};

struct LogMetrics {
  int scans = 0;
  int detections = 0;
  UpdateStats totals;  // summed over the scans
  int map_entries = 0;
  int true_landmarks = 0;           // in the truth (or ids seen, without truth)
  int mapped_landmarks = 0;         // true landmarks with an entry (by the ids, evaluation only)
  int extra_entries = -1;           // entries beyond one per true landmark; -1 without ids
  double map_rmse_m = -1.0;         // after the rigid alignment; -1 without truth and ids
  RigidTransform2 alignment;        // map frame -> truth frame
  double trajectory_rmse_m = -1.0;  // position, -1 without trajectory truth
  double heading_rmse_rad = -1.0;
  double mean_pose_nees = -1.0;  // over the trajectory records with truth
  double mean_nis = -1.0;        // nu^T S^-1 nu over the fused innovations (2 if consistent)
  GeometricMetrics geometric;
};

struct LogRunResult {
  SlamConfig config;  // as used (after --estimate-noise)
  std::vector<MapEntryEstimate> map;
  std::vector<TrajectoryRecord> trajectory;
  std::vector<TimedInnovation> innovations;
  LogMetrics metrics;
  Eigen::VectorXd final_mean;  // the filter's state after the last record
  Eigen::MatrixXd final_covariance;
};

/// Replays the log: an odometry record holds (v, omega) until the next one; before every
/// odometry record and every scan (the detections of one time stamp) the filter predicts with
/// the held reading up to that time (one EkfSlam::predict per interval, none of zero length),
/// then the scan is fused with EkfSlam::update. The initial pose is the trajectory truth at the
/// first record's time when the log has it (the map frame is then the truth frame), else 0.
/// @throws std::invalid_argument if options fail validate() (first error named).
LogRunResult run_slam_log(const SlamLog& log, const LogRunOptions& options);

struct NoiseEstimate {
  SlamConfig config;  // options.slam with the fitted odometry_noise and sensor noise
  int iterations = 0;
  double mean_nis = -1;  // of the last run
};
/// Fits sensor.range_noise, sensor.bearing_noise_deg and odometry_noise from the innovations by
/// iterated covariance matching: each pass replays the log; R is set to the mean of
/// nu nu^T - H P H^T over the fused innovations (diagonal, floored at 1 mm and 0.01 deg), and
/// the odometry noise is scaled by sqrt(mean NIS / 2) (clamped to [1/2, 2] per pass); at most
/// `max_iterations` passes, fewer when every parameter changes by < 2 %.
/// @throws std::invalid_argument as run_slam_log.
NoiseEstimate estimate_noise(const SlamLog& log, const LogRunOptions& options,
                             int max_iterations = 8);

}  // namespace fleetform::slam
