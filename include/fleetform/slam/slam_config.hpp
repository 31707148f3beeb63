#pragma once
// Configuration of the leader's EKF-SLAM (docs/design.md §5) and of its two sensors. Field names
// are the scenario YAML keys under `leader.slam` (and `leader.slam.sensor`).
#include <string>
#include <vector>

#include "fleetform/common/config_error.hpp"
#include "fleetform/common/named_enum.hpp"
#include "fleetform/common/types.hpp"

namespace fleetform::slam {

/// Range-bearing landmark sensor (a 2-D lidar with landmark extraction). Landmarks closer than
/// `range` and within +-fov_deg/2 of the heading are seen, each with independent Gaussian noise.
struct RangeBearingSensorConfig {
  double range = 6.0;              // m, maximum sensing range
  double fov_deg = 360.0;          // deg, field of view centred on the heading, (0, 360]
  double range_noise = 0.05;       // m, std of the range
  double bearing_noise_deg = 1.0;  // deg, std of the bearing
  double rate = 10.0;              // Hz, scans per second (the simulation loop schedules scans)
  /// Time intervals [t0, t1] (s) in which the sensor sees nothing (a blind stretch): the filter
  /// keeps predicting from odometry alone.
  std::vector<Vec2> outages;
  /// True when t_s lies in one of the outages.
  bool in_outage(double t_s) const;

  /// Appends one error per invalid field (key = YAML key); never throws.
  void validate(ConfigErrors& errors) const;
};

/// How observations are matched to map entries (scenario key `leader.slam.association`).
enum class DataAssociation {
  known,    // the sensor reports true landmark ids
  nearest,  // ids unknown: Mahalanobis nearest neighbour with a chi-square gate
  jcbb,     // ids unknown: joint compatibility branch and bound over each scan, new landmarks
            // only after a tentative stage (JcbbConfig)
};
}  // namespace fleetform::slam

template <>
struct fleetform::EnumNames<fleetform::slam::DataAssociation> {
  static constexpr std::array values = {
      std::pair{slam::DataAssociation::known, std::string_view("known")},
      std::pair{slam::DataAssociation::nearest, std::string_view("nearest")},
      std::pair{slam::DataAssociation::jcbb, std::string_view("jcbb")}};
};

namespace fleetform::slam {

/// The `jcbb` association (scenario keys under `leader.slam.jcbb`; docs/slam.md). A scan's
/// detections are paired jointly (Neira & Tardos 2001): the hypothesis with the most pairings
/// whose stacked innovation passes the chi-square test of `joint_confidence` with 2k degrees of
/// freedom (k pairings), ties broken by the smaller joint d^2; each pair must also pass gate_chi2
/// on its own. A detection left unpaired and within new_landmark_chi2 of a map entry is discarded;
/// one far from every entry enters a tentative list (outside the filter state), and becomes a map
/// entry only when it was seen `confirmations` times (counting the first) within `window_scans`
/// scans (calls of EkfSlam::update); a tentative landmark not confirmed within the window is
/// dropped. So a spurious detection never touches the map.
struct JcbbConfig {
  double joint_confidence = 0.99;  // of the joint chi-square test, in (0, 1)
  int confirmations = 3;           // sightings (>= 1) that make a tentative landmark a map entry
  int window_scans = 20;           // scans (>= confirmations) a tentative landmark may wait
  int max_tentative = 64;          // tentative landmarks kept at once (preallocated), >= 0
  /// Bound on the search: after this many nodes the best hypothesis so far is used (the search is
  /// exponential in the worst case; individually gated candidates keep it small in practice).
  int max_nodes = 200000;
  /// Map management: after each scan, an entry the scan touched (updated or created) whose
  /// difference to an entry it did not touch has d^2 <= merge_chi2 (2 dof, the cross-covariance
  /// included) is the same landmark mapped twice and is merged into the older one (an EKF update
  /// with the constraint "equal", then marginalised). 0 switches merging off; the default is
  /// chi2_2(0.99).
  double merge_chi2 = 9.21;
  /// Innovation-driven pose covariance inflation (docs/slam.md, "Pose inflation"): when a scan
  /// leaves a detection with d^2 > new_landmark_chi2 to every entry, the pose block of P is scaled
  /// by alpha = 2, 4, 8, ... up to this bound; the smallest alpha under which JCBB pairs more
  /// detections, keeps the pairs it had and pairs each new one with its only candidate, is kept
  /// (P_rr += (alpha - 1) P_rr: extra process noise, so P stays positive definite). An unpaired
  /// detection becomes a tentative landmark only if it is farther than new_landmark_chi2 from
  /// every entry under the largest alpha tried. 1 switches it off (>= 1).
  double max_pose_inflation = 4.0;

  /// Appends one error per invalid field (key = YAML key); never throws.
  void validate(ConfigErrors& errors) const;
};

struct SlamConfig {
  bool enabled = false;
  /// "known": the sensor reports true landmark ids; "nearest": ids unknown, Mahalanobis nearest
  /// neighbour with a chi-square gate.
  DataAssociation association = DataAssociation::known;
  RangeBearingSensorConfig sensor;
  /// Parameters of the `jcbb` association (unused by `known` and `nearest`).
  JcbbConfig jcbb;
  /// Relative std of each wheel's measured speed: u_meas = u (1 + odometry_noise N(0,1)).
  double odometry_noise = 0.05;
  /// Absolute std floor of each wheel's rim speed (m/s), added in quadrature, so that a standing
  /// robot (u = 0) is not modelled as perfectly certain of standing still.
  double odometry_noise_floor = 1e-3;
  /// Time-correlated odometry error (s; 0 = white, the default). Real odometry (e.g. velocity
  /// commands) errs systematically over a stretch, so the pose error grows like T^2 instead of
  /// T while no landmark is fused. With tau > 0, the wheel noise of a reading is inflated by
  /// (1 + t_unobserved / tau), t_unobserved the time since the last scan that fused a detection:
  /// over T unobserved seconds the pose variance then grows like T (1 + T / (2 tau)) -- white for
  /// T << tau, that of a constant unknown bias for T >> tau (docs/slam.md).
  double odometry_correlation_s = 0.0;
  /// Mahalanobis gate (2 dof): an observation whose nearest landmark has d^2 <= gate_chi2 updates
  /// it. Default chi2_2(0.99) = 9.21.
  double gate_chi2 = 9.21;
  /// d^2 to every mapped landmark above this -> a new landmark. Observations with
  /// gate_chi2 < d^2 <= new_landmark_chi2 are ambiguous and discarded (no duplicates of one
  /// physical landmark). Default 25 (a correct association exceeds it with p = e^-12.5 ~ 4e-6).
  double new_landmark_chi2 = 25.0;
  /// Std of the initial pose estimate; 0 = the map frame is the start pose, known exactly.
  double initial_position_std = 0.0;     // m, for x and y
  double initial_heading_std_deg = 0.0;  // deg
  /// Capacity of the map: the state and covariance are preallocated for this many landmarks;
  /// further new landmarks are dropped (counted in UpdateStats::dropped).
  int max_landmarks = 200;

  /// Appends one error per invalid field (key = YAML key, `sensor.` for the sensor's); never
  /// throws. EkfSlam's constructor throws on the first of them.
  void validate(ConfigErrors& errors) const;
};

}  // namespace fleetform::slam
