#pragma once
// Typed results of a run: what metrics.json holds (docs/outputs.md), available in memory at any
// time of a simulation ("so far") and at its end ("final").
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "fleetform/slam/slam_config.hpp"

namespace fleetform::sim {

/// Formation quality of all groups together (docs/design.md §6). Errors use true control points.
struct FormationMetrics {
  int followers = 0;
  int groups = 0;
  double target_radius_m = 0.0;  // rho of the first group
  double spacing_m = 0.0;        // L
  double radius_error_rms_m = 0.0;
  double radius_error_final_max_m = 0.0;
  double spacing_error_final_max_m = 0.0;
  /// When "in formation" (radius errors < 5 % of rho, spacing errors < 5 % of L) started to hold
  /// for good; empty if it does not hold at the last log tick.
  std::optional<double> time_to_formation_s;
  /// Smallest distance between two robots' axle centres over the run; empty with fewer than two.
  std::optional<double> min_robot_distance_m;
  int collisions = 0;  // contact events between bodies
  /// Under `formation.adapt` only (else empty, and absent from metrics.json): how long the polygon
  /// in force was smaller than the nominal one, and the least radius it had.
  std::optional<double> adapted_time_s;
  std::optional<double> min_radius_in_force_m;
  /// Under `formation.adapt: {mode: column}` only: how long the followers were in line (s, part
  /// of adapted_time_s), and the largest distance of a follower from its point on the leader's
  /// path at a log tick in line (m; null if never in line).
  std::optional<double> column_time_s;
  std::optional<double> column_error_max_m;
};

struct TrackingMetrics {
  double rms_m = 0.0;              // RMS of |P - p_d| over robots with a genuine reference
  double final_max_m = 0.0;        // largest |P - p_d| at the last log tick
  double rms_second_half_m = 0.0;  // RMS over the second half of the duration
};

/// The navigating leader (docs/navigation.md "In a scenario").
struct NavigationMetrics {
  int goals = 0;  // goals listed
  int goals_reached = 0;
  double time_to_goal_s = -1.0;  // when the last goal was reached; NaN (null) when it was not
  double path_length_m = 0.0;    // driven by the leader's axle
  int replans = 0;               // plans after the first to each goal (blocked path, period)
  double min_clearance_m = 0.0;  // least distance of the leader's body to the world
  double map_iou = 0.0;          // learned map vs the world rasterised on it; NaN: map known
};

struct SlamMetrics {
  slam::DataAssociation association = slam::DataAssociation::known;
  double pose_rmse_m = 0.0;
  double heading_rmse_rad = 0.0;
  double nees_mean = 0.0;  // average pose NEES (3 dof) over the ticks where P is invertible
  long long nees_samples = 0;
  int landmarks_true = 0;
  int landmarks_observed = 0;  // true landmarks seen at least once
  int landmarks_mapped = 0;    // true landmarks with a map entry
  int map_entries = 0;
  int duplicate_entries = 0;  // map entries that are a second copy or match no true landmark
  double landmark_rmse_m = 0.0;
};

struct ControlMetrics {
  double torque_rms_nm = 0.0;
  double saturation_fraction = 0.0;  // share of wheel torques at the limit
};

/// Robot bodies against the world's obstacles, in every run (with or without a formation),
/// checked every control tick. A collision is a body disc overlapping an obstacle disc, counted
/// once per contact event (a robot-obstacle pair that newly overlaps), as for robot pairs.
struct SafetyMetrics {
  int obstacle_collisions = 0;
  /// Smallest gap between a body and an obstacle's surface over the run (m, negative while they
  /// overlap); empty without obstacles or without bodies.
  std::optional<double> min_obstacle_clearance_m;
};

/// One fault and the formation's recovery from it.
struct FaultMetrics {
  std::string robot;
  double at_s = 0.0;      // when it took effect (the first control tick at or after `at`)
  std::string kind;       // stop | remove | join
  std::string successor;  // leader faults with a successor
  /// Time from the fault until "in formation" (5 % rule, against the polygon in force) held again
  /// and kept holding until the next fault or the end; empty if it never did.
  std::optional<double> reformation_time_s;
};

struct Metrics {
  std::string scenario;
  std::uint64_t seed = 0;
  double sim_time_s = 0.0;                    // simulated time reached
  double wall_time_s = 0.0;                   // wall-clock time spent stepping
  std::optional<FormationMetrics> formation;  // only with a formation
  TrackingMetrics tracking;
  std::optional<SlamMetrics> slam;              // only with a SLAM leader
  std::optional<NavigationMetrics> navigation;  // only with a navigating leader
  ControlMetrics control;
  bool has_faults = false;  // the scenario has faults: metrics.json then lists them
  std::vector<FaultMetrics> faults;
  SafetyMetrics safety;
  bool diverged = false;
  std::string divergence;  // the message, when diverged
  std::string stopped;     // the reason, when stopped by request_stop() (e.g. "interrupted")
  std::string stuck;       // why, when a navigating leader found no path (Status::stuck)
};

/// The exact text of metrics.json (two-space indented JSON and a final newline). Values that are
/// not finite and empty optionals are written as null.
std::string to_json(const Metrics& metrics);

}  // namespace fleetform::sim
