#pragma once
// EKF-SLAM of the leader (docs/design.md §5). State [x, y, theta, m1x, m1y, m2x, ...]; the mean
// and the full covariance are preallocated for `max_landmarks` at construction, and predict() /
// update() do not allocate.
//
// Cost: predict() is O(n) (only the robot block and the robot-map cross-covariance change);
// every observation costs O(n) to associate and O(n^2) to fuse (H touches 5 columns, the Joseph
// form is applied as rank-2 corrections, never as dense n x n products).
#include <span>
#include <vector>

#include "fleetform/common/types.hpp"
#include "fleetform/slam/models.hpp"
#include "fleetform/slam/sensors.hpp"
#include "fleetform/slam/slam_config.hpp"

namespace fleetform::slam {

/// What one call of EkfSlam::update did with its observations.
struct UpdateStats {
  int updated = 0;    // fused into an existing landmark
  int created = 0;    // initialised a new landmark
  int discarded = 0;  // ambiguous (gate_chi2 < d^2 <= new_landmark_chi2), or degenerate range
  int dropped = 0;    // would have been new, but the map is full (max_landmarks)
  int tentative = 0;  // jcbb: started or re-observed a tentative landmark (not in the map yet)
  int merged = 0;     // jcbb: map entries merged into a jointly compatible older one
  int inflated = 0;   // jcbb: 1 if the pose covariance was inflated to explain the scan
};

/// One fused innovation, recorded when EkfSlam::record_innovations was given a log: the map entry,
/// nu = z - h(x) (bearing wrapped; m, rad) and S = H P H^T + R before the update.
struct Innovation {
  int entry = -1;
  Vec2 nu = Vec2::Zero();
  Mat2 S = Mat2::Zero();
};

class EkfSlam {
 public:
  /// initial_pose = (x, y, theta) in m, m, rad; half_track_m = R (m). Allocates the state and
  /// covariance for config.max_landmarks. The initial pose covariance is
  /// diag(initial_position_std^2, initial_position_std^2, initial_heading_std^2).
  /// @throws std::invalid_argument "EkfSlam: config.<key>: <message>" if `config` fails
  ///         SlamConfig::validate, or if half_track_m is not > 0.
  EkfSlam(const SlamConfig& config, double half_track_m, const Vec3& initial_pose);

  /// Propagates the pose with the odometry reading over dt (motion_model, the exact arc). The
  /// process noise is the wheel noise of the reading, diag((odometry_noise u_i)^2 +
  /// odometry_noise_floor^2) for the measured rim speeds u_R,L, mapped through
  /// d pose/d(v, omega) * d(v, omega)/d(u_R, u_L) -- the same model measure_odometry() draws from,
  /// so call predict() once per odometry reading. odometry in m/s and rad/s, dt_s in s. With
  /// odometry_correlation_s = tau > 0 that noise is inflated by (1 + t_unobserved / tau)
  /// (t_unobserved: time since the last scan that fused a detection, at the reading's start).
  /// O(n), no allocation, never throws.
  void predict(const OdometryReading& odometry, double dt_s);

  /// Fuses one scan, observation by observation in the given order. Association: `known` uses
  /// true_id; `nearest` takes the mapped landmark of smallest Mahalanobis distance d^2 (each map
  /// entry at most once per scan), updates it if d^2 <= gate_chi2, creates a new landmark if
  /// d^2 > new_landmark_chi2 (or the map is empty), and otherwise discards the observation.
  /// `jcbb` pairs the whole scan at once (associate_jcbb), fuses the pairs in the given order, and
  /// passes the detections far from every map entry through the tentative stage (JcbbConfig).
  /// Ranges (m) <= 1e-6 are discarded. O(n^2) per observation, no allocation (jcbb: except when a
  /// scan holds more detections than any before, which grows the search workspace); never throws
  /// except std::bad_alloc.
  UpdateStats update(std::span<const LandmarkObservation> observations);

  /// Joint compatibility branch and bound (Neira & Tardos 2001) of one scan against the current
  /// map, without changing the estimate: `out[i]` = the map entry paired with observation i, or
  /// -1. The hypothesis has the most pairings among those whose every pair passes gate_chi2 and
  /// whose stacked innovation nu_H passes nu_H^T S_H^-1 nu_H <= chi2_quantile(joint_confidence,
  /// 2k) (S_H = H P H^T + R of the k pairs, the cross terms included); ties go to the smaller
  /// joint d^2. Usable in every association mode (the search reads only the map).
  /// @throws std::invalid_argument if out.size() != observations.size().
  void associate_jcbb(std::span<const LandmarkObservation> observations, std::span<int> out);
  /// Joint d^2 of the last associate_jcbb hypothesis (0 when nothing was paired).
  double last_joint_d2() const { return best_d2_; }

  /// d^2 of the difference of map entries a and b: delta^T (P_aa + P_bb - P_ab - P_ba)^-1 delta
  /// with delta = m_a - m_b (the cross-covariance included); +inf if that covariance is not
  /// positive definite. @pre 0 <= a, b < landmark_count(), a != b (not checked).
  double entry_difference_d2(int a, int b) const;
  /// Merges map entry `drop` into `keep` (one landmark mapped twice): the EKF update with the
  /// noise-free constraint m_keep - m_drop = 0, then `drop` is marginalised out (its rows and
  /// columns removed; the entries after it move down by one). O(n^2), no allocation.
  /// @throws std::invalid_argument unless keep and drop are distinct entries.
  void merge_entries(int keep, int drop);

  /// Tentative landmarks waiting for confirmation (jcbb) and their positions (m).
  int tentative_count() const { return tentative_count_; }
  Vec2 tentative_position(int index) const {
    return tentative_[static_cast<std::size_t>(index)].xy;
  }

  /// Appends every fused innovation to `log` from now on (nullptr stops it; appending allocates:
  /// for evaluation and noise estimation, not for the per-tick path).
  void record_innovations(std::vector<Innovation>* log) { innovations_ = log; }

  /// Estimated axle pose (m, m, rad, heading in (-pi, pi]) and its 3x3 covariance.
  Vec3 pose() const { return mean_.head<3>(); }
  Mat3 pose_covariance() const;
  int landmark_count() const { return count_; }
  int capacity() const { return capacity_; }
  /// Map entry `index` (m) and its 2x2 covariance (m^2). @pre 0 <= index < landmark_count()
  /// (not checked).
  Vec2 landmark(int index) const { return mean_.segment<2>(3 + 2 * index); }
  Mat2 landmark_covariance(int index) const;
  /// For evaluation only: the true id of the observation that created map entry `index`.
  /// @pre 0 <= index < landmark_count() (not checked).
  int landmark_true_id(int index) const { return true_ids_[static_cast<std::size_t>(index)]; }

  /// Active part of the state (3 + 2 landmark_count()).
  int state_size() const { return 3 + 2 * count_; }
  Eigen::Ref<const Eigen::VectorXd> mean() const { return mean_.head(state_size()); }
  /// The full active covariance, assembled from the stored upper triangle (allocates: for tests
  /// and evaluation, not for the per-tick path).
  Eigen::MatrixXd covariance() const;
  const SlamConfig& config() const { return config_; }

 private:
  // Ranges below this (m) make the bearing Jacobian singular; such observations are discarded.
  static constexpr double kMinRange = 1e-6;
  /// d^2 of the innovation of observation z against map entry `index`.
  double mahalanobis(const Vec2& z, int index) const;
  /// EKF update of map entry `index` with observation z (Joseph form, O(n^2)).
  void fuse(const Vec2& z, int index);
  /// Appends a landmark initialised from z with the inverse-measurement Jacobians.
  void add_landmark(const Vec2& z, int true_id);

  // jcbb map management (map_merge.cpp).
  void remove_entry(int index);
  /// Merges entries touched by this scan into a jointly compatible untouched one
  /// (JcbbConfig::merge_chi2); returns the number of merges.
  int merge_compatible_entries();

  // jcbb (jcbb.cpp).
  struct Tentative {
    Vec2 xy = Vec2::Zero();
    Mat2 cov = Mat2::Identity();
    int count = 0;
    int first_scan = 0;
    int last_scan = 0;
  };
  UpdateStats update_jcbb(std::span<const LandmarkObservation> observations);
  void ensure_scan_capacity(int observations);
  void jcbb_search(int obs, int pairs, double d2);
  /// Adds pair (obs, entry) at depth `pairs` of the incremental Cholesky factor of S_H; returns
  /// the joint d^2 with it, or +inf if S_H is not positive definite.
  double extend_joint(int obs, int entry, int pairs, double d2);
  /// Pose inflation (pose_inflation.cpp, JcbbConfig::max_pose_inflation): after the first
  /// associate_jcbb of the scan (its pairs in assign_, `pairs` of them), retries with the pose
  /// covariance scaled up; returns true if an inflation was kept (P, assign_ and d2_min_ then
  /// hold the inflated search), else restores P and assign_ (d2_min_ then holds the distances
  /// under the largest inflation tried).
  bool inflate_to_explain(std::span<const LandmarkObservation> observations, int pairs);
  /// Tentative stage of an unpaired detection far from every map entry.
  void handle_unpaired(const LandmarkObservation& obs, UpdateStats& stats);

  SlamConfig config_;
  double half_track_m_;
  Mat2 meas_cov_;  // R = diag(range_noise^2, bearing_noise^2)
  bool nearest_;
  int capacity_;
  int count_ = 0;
  Eigen::VectorXd mean_;
  Eigen::MatrixXd cov_;  // only the upper triangle (i <= j) is kept up to date and ever read
  std::vector<int> true_ids_;
  std::vector<int> used_in_scan_;  // scan stamp per map entry (nearest: one use per scan)
  int scan_ = 0;
  Eigen::Matrix<double, Eigen::Dynamic, 2> work_w_;  // P H^T
  Eigen::Matrix<double, Eigen::Dynamic, 2> work_k_;  // gain
  Eigen::Matrix<double, Eigen::Dynamic, 2> work_c_;  // P H^T - K S / 2
  std::vector<Innovation>* innovations_ = nullptr;
  double t_unobserved_s_ = 0.0;  // since the last scan that fused a detection

  // jcbb workspace: per map entry the predicted measurement and its Jacobians; per observation
  // its candidates (entry, individual d^2, sorted by d^2); the search path and its Cholesky
  // factor L of S_H with y = L^-1 nu_H, so that d^2 = |y|^2 grows by O(k^2) per node.
  std::vector<Vec2> jc_zhat_;
  std::vector<Mat23> jc_Hr_;
  std::vector<Mat2> jc_Hm_;
  std::vector<char> jc_used_;
  std::vector<int> cand_begin_;
  std::vector<std::pair<int, double>> cand_;
  std::vector<double> d2_min_;
  std::vector<Vec2> jc_z_;
  std::vector<int> path_entry_;  // per observation: the entry on the current path or -1
  std::vector<int> path_obs_;    // per depth: the observation of that pairing
  std::vector<int> best_;
  std::vector<int> assign_;
  std::vector<int> trial_;          // pose inflation: the hypothesis under the inflated covariance
  std::vector<double> chi2_joint_;  // per pairing count k: chi2_quantile(confidence, 2k)
  Eigen::MatrixXd jc_L_;
  Eigen::VectorXd jc_y_;
  Eigen::Matrix<double, Eigen::Dynamic, 2> jc_X_;
  Mat3 jc_Prr_ = Mat3::Zero();
  int jc_scan_size_ = 0;
  int jc_m_ = 0;  // observations of the scan being searched
  int best_pairs_ = 0;
  double best_d2_ = 0.0;
  long nodes_ = 0;
  std::vector<Tentative> tentative_;
  int tentative_count_ = 0;
};

}  // namespace fleetform::slam
