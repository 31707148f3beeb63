#pragma once
// The "record" stage in memory: the running sums behind metrics.json, and the per-log-tick
// formation and SLAM quality that observers (formation.csv, slam.csv) read. Writes nothing.
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include "fleetform/common/range_runner.hpp"
#include "fleetform/formation/metrics.hpp"
#include "fleetform/scenario/scenario.hpp"
#include "fleetform/sim/metrics.hpp"
#include "fleetform/sim/model.hpp"
#include "fleetform/sim/simulation.hpp"
#include "sim/data.hpp"

namespace fleetform::sim {

class MetricsRecorder {
 public:
  /// For `model` with its data at t = 0 (the formations and bodies at the start).
  MetricsRecorder(const Model& model, const Data& data);

  /// One log tick at time t_s: formation, tracking and SLAM sums. The per-robot work and the
  /// contact search run in fixed chunks on `runner` (null: serially); the sums are taken in robot
  /// order, so the result does not depend on the runner.
  void log(double t_s, const Model& model, const Data& data, const RangeRunner* runner = nullptr);
  /// Every control tick: torque statistics.
  void control_tick(const Model& model, const Data& data);
  /// The metrics so far, at simulated time t_end_s (wall time and divergence left to the caller).
  Metrics metrics(double t_end_s, const Model& model, const Data& data) const;

  /// The polygon of group g changed (a fault): measure against the new radius from now on.
  void set_target_radius(std::size_t g, double target_radius_m);
  /// The polygon in force of group g changed size (formation.adapt): radius and spacing.
  void set_polygon(std::size_t g, double target_radius_m, double spacing_m);
  /// A fault took effect at t_s in formation `group` (-1: a robot outside any formation): from
  /// now on the recovery of that formation is watched (of every formation for group -1; see
  /// FaultMetrics), so a fault in one squad is not timed by the others.
  void add_fault(double t_s, const scenario::Fault& fault, int group);

  const std::optional<FormationTick>& last_formation() const { return last_formation_; }
  /// The largest FormationTick::column_error_max_m of the run; nullopt if never in line.
  std::optional<double> column_error_max_m() const { return column_error_max_m_; }
  double last_nees() const { return last_nees_; }

 private:
  const scenario::Scenario* scenario_;
  // formation
  std::vector<formation::FormationTracker> trackers_;
  std::unique_ptr<formation::ContactMonitor> contacts_;
  std::vector<Vec2> scratch_points_, axles_;
  std::vector<double> body_radii_;
  // Per robot at a log tick: the squared tracking error, when it has a tracking reference.
  std::vector<double> track_e2_;
  std::vector<std::uint8_t> tracked_;
  std::optional<FormationTick> last_formation_;
  std::optional<double> column_error_max_m_;
  // tracking: robots whose desired point is a genuine reference (not p_d = P)
  double track_sum_sq_ = 0.0, track_sum_sq_late_ = 0.0;
  long long track_count_ = 0, track_count_late_ = 0;
  double track_final_max_ = 0.0;
  // safety: robot-obstacle overlaps, sorted (robot, obstacle) pairs of this and the last check
  void check_obstacles(const Model& model, const Data& data);
  std::vector<std::pair<int, int>> obstacle_contacts_, prev_obstacle_contacts_;
  int obstacle_collisions_ = 0;
  double min_obstacle_clearance_;
  // control
  double torque_sum_sq_ = 0.0;
  long long torque_count_ = 0, saturated_count_ = 0;
  // slam
  double pose_sum_sq_ = 0.0, heading_sum_sq_ = 0.0, nees_sum_ = 0.0;
  long long slam_count_ = 0;
  double last_nees_;
  // faults: when "in formation" started to hold again after each (NaN: not yet / not now)
  struct FaultRecord {
    scenario::Fault fault;
    double at_s = 0.0;
    double recovered_s = 0.0;
    bool watching = true;  // until the next fault of the same formation
    int group = -1;
  };
  std::vector<FaultRecord> faults_;
  std::vector<std::uint8_t> group_in_formation_;  // per group, at the last log tick
};

}  // namespace fleetform::sim
