#include "sim/metrics_recorder.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "fleetform/common/types.hpp"
#include "fleetform/formation/formation_config.hpp"
#include "fleetform/model/plant.hpp"
#include "fleetform/slam/map_match.hpp"
#include "fleetform/slam/models.hpp"

namespace fleetform::sim {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::optional<double> finite_or_empty(double value) {
  return std::isfinite(value) ? std::optional<double>(value) : std::nullopt;
}

/// Tracking counts only robots whose p_d is not their own P by construction (direct-mode
/// followers have p_d = P, so their "error" is zero by definition and would dilute the metric).
bool has_tracking_reference(const Model& m, const Data& d, std::size_t i) {
  const RobotData& r = d.robots[i];
  const scenario::Scenario& sc = m.scenario;
  // A robot stopped by a fault tracks nothing any more: its path going on without it is not a
  // tracking error (the fault's own metrics say how the fleet coped).
  if (!m.robots[i].has_body() || r.halted) return false;
  if (r.role == Role::follower) {
    return sc.formation.reference_mode == formation::ReferenceMode::virtual_point;
  }
  return true;
}

/// Robots per chunk of a log tick's per-robot pass.
constexpr std::size_t kLogGrain = 256;

/// Robot i's control point now: the one the tick's sensing computed from the same state (the
/// same bits), except for a real robot, whose state a measurement may have replaced since.
Vec2 logged_point(const Model& m, const Data& d, std::size_t i) {
  return m.robots[i].is_hardware() ? control_point(m, d, i) : d.control_points[i];
}

}  // namespace

MetricsRecorder::MetricsRecorder(const Model& model, const Data& data)
    : scenario_(&model.scenario),
      min_obstacle_clearance_(std::numeric_limits<double>::infinity()),
      last_nees_(kNaN) {
  const std::size_t n = data.robots.size();
  double max_body = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    max_body = std::max(max_body, world_body_radius_m(model, data, i));
  }
  axles_.resize(n);
  body_radii_.resize(n);
  track_e2_.resize(n);
  tracked_.resize(n);
  for (const GroupData& g : data.groups) {
    trackers_.emplace_back(g.target_radius_m, model.scenario.formation.spacing);
  }
  group_in_formation_.assign(data.groups.size(), 0);
  contacts_ = std::make_unique<formation::ContactMonitor>(n, std::max(max_body, 1e-3));
}

void MetricsRecorder::check_obstacles(const Model& model, const Data& data) {
  const std::vector<scenario::Obstacle>& obstacles = scenario_->world.obstacles;
  const world::World* geometry = model.geometry ? &*model.geometry : nullptr;
  if (obstacles.empty() && !geometry) return;
  std::swap(prev_obstacle_contacts_, obstacle_contacts_);
  obstacle_contacts_.clear();
  for (std::size_t i = 0; i < data.robots.size(); ++i) {
    if (!model.robots[i].has_body()) continue;
    const model::RobotState& s = data.robots[i].state;
    const Vec2 axle(s.x, s.y);
    const double body_radius_m = world_body_radius_m(model, data, i);
    for (std::size_t k = 0; k < obstacles.size(); ++k) {
      const double gap =
          (axle - obstacles[k].center).norm() - obstacles[k].radius_m - body_radius_m;
      min_obstacle_clearance_ = std::min(min_obstacle_clearance_, gap);
      if (gap < 0.0) obstacle_contacts_.emplace_back(static_cast<int>(i), static_cast<int>(k));
    }
    // Polygons, walls, bounds and map: one contact per robot with all of them (obstacle number
    // obstacles.size()), the gap from the signed distance to their nearest surface.
    if (geometry) {
      const double gap = geometry->signed_distance(axle) - body_radius_m;
      min_obstacle_clearance_ = std::min(min_obstacle_clearance_, gap);
      if (gap < 0.0) {
        obstacle_contacts_.emplace_back(static_cast<int>(i), static_cast<int>(obstacles.size()));
      }
    }
  }
  // New contacts: pairs overlapping now that did not at the last check (both lists sorted).
  std::size_t p = 0;
  for (const auto& pair : obstacle_contacts_) {
    while (p < prev_obstacle_contacts_.size() && prev_obstacle_contacts_[p] < pair) ++p;
    if (p == prev_obstacle_contacts_.size() || prev_obstacle_contacts_[p] != pair) {
      ++obstacle_collisions_;
    }
  }
}

void MetricsRecorder::set_target_radius(std::size_t g, double target_radius_m) {
  if (g < trackers_.size()) trackers_[g].set_target_radius(target_radius_m);
}

void MetricsRecorder::set_polygon(std::size_t g, double target_radius_m, double spacing_m) {
  if (g < trackers_.size()) trackers_[g].set_polygon(target_radius_m, spacing_m);
}

void MetricsRecorder::add_fault(double t_s, const scenario::Fault& fault, int group) {
  // A later fault of the same formation starts a new recovery; one outside any formation, or a
  // fault of every formation's concern (group -1), ends them all.
  for (FaultRecord& f : faults_) {
    if (group < 0 || f.group < 0 || f.group == group) f.watching = false;
  }
  faults_.push_back({fault, t_s, kNaN, true, group});
}

void MetricsRecorder::control_tick(const Model& model, const Data& data) {
  check_obstacles(model, data);
  // What note_torques took of each robot's torques, summed in robot order.
  for (std::size_t i = 0; i < data.robots.size(); ++i) {
    const int tally = data.torque_tally[i];
    if (tally == 0) continue;
    torque_sum_sq_ += data.torque_sq[i];
    torque_count_ += 2;
    saturated_count_ += tally - 1;
  }
}

void MetricsRecorder::log(double t, const Model& model, const Data& data,
                          const RangeRunner* runner) {
  const bool late = t >= 0.5 * scenario_->duration;
  // Every robot on its own first (in parallel: a sine and cosine each), then the sums in robot
  // order.
  for_ranges(runner, data.robots.size(), kLogGrain, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      const RobotData& r = data.robots[i];
      tracked_[i] = has_tracking_reference(model, data, i) ? 1 : 0;
      if (tracked_[i]) {
        track_e2_[i] = (logged_point(model, data, i) - r.reference.point).squaredNorm();
      }
      axles_[i] = Vec2(r.state.x, r.state.y);
      body_radii_[i] = world_body_radius_m(model, data, i);
    }
  });
  double tick_max = 0.0;
  for (std::size_t i = 0; i < data.robots.size(); ++i) {
    if (tracked_[i]) {
      const double e2 = track_e2_[i];
      track_sum_sq_ += e2;
      ++track_count_;
      if (late) {
        track_sum_sq_late_ += e2;
        ++track_count_late_;
      }
      tick_max = std::max(tick_max, std::sqrt(e2));
    }
  }
  track_final_max_ = tick_max;
  const formation::ContactMonitor::Tick contact = contacts_->add(axles_, body_radii_, runner);
  check_obstacles(model, data);  // also here: no control tick sees the final state

  if (!data.groups.empty()) {
    double sum_sq = 0.0;
    std::size_t n = 0;
    FormationTick tick;
    tick.in_formation = true;
    for (std::size_t g = 0; g < data.groups.size(); ++g) {
      const GroupData& group = data.groups[g];
      scratch_points_.clear();
      for (int f : group.followers) {
        scratch_points_.push_back(logged_point(model, data, static_cast<std::size_t>(f)));
      }
      const formation::FormationSample s = trackers_[g].add(
          t, scratch_points_, logged_point(model, data, static_cast<std::size_t>(group.leader)));
      sum_sq += s.radius_error_rms_m * s.radius_error_rms_m * group.followers.size();
      n += group.followers.size();
      tick.radius_error_max_m = std::max(tick.radius_error_max_m, s.radius_error_max_m);
      tick.spacing_error_max_m = std::max(tick.spacing_error_max_m, s.spacing_error_max_m);
      tick.in_formation = tick.in_formation && s.in_formation;
      group_in_formation_[g] = s.in_formation ? 1 : 0;
    }
    tick.radius_error_rms_m = n ? std::sqrt(sum_sq / n) : 0.0;
    for (FaultRecord& f : faults_) {
      if (!f.watching || t < f.at_s) continue;
      const bool in_formation =
          f.group < 0 ? tick.in_formation : group_in_formation_[static_cast<std::size_t>(f.group)];
      if (!in_formation) {
        f.recovered_s = kNaN;
      } else if (std::isnan(f.recovered_s)) {
        f.recovered_s = t;
      }
    }
    tick.min_robot_distance_m = contact.min_distance_m;
    if (!data.groups.empty()) {
      tick.target_radius_m = data.groups.front().target_radius_m;
      tick.spacing_m = data.groups.front().spacing_m;
      if (tick.target_radius_m < data.groups.front().nominal_radius_m)
        tick.mode = FormationMode::shrunk;
    }
    if (data.adapt.in_column) {
      // In line there is no polygon to hold: what is measured is how far each follower is from
      // its point on the leader's driven path.
      tick.in_column = true;
      tick.mode = FormationMode::column;
      tick.in_formation = false;
      for (const int f : data.groups.front().followers) {
        const auto i = static_cast<std::size_t>(f);
        tick.column_error_max_m =
            std::max(tick.column_error_max_m,
                     (control_point(model, data, i) - data.adapt.path_points[i]).norm());
      }
      column_error_max_m_ = std::max(column_error_max_m_.value_or(0.0), tick.column_error_max_m);
    }
    last_formation_ = tick;
  }

  if (data.slam.filter) {
    const slam::EkfSlam& filter = *data.slam.filter;
    const model::RobotState& leader = data.robots[model.slam_leader.index()].state;
    const Vec3 truth(leader.x, leader.y, leader.theta);
    const Vec3 est = filter.pose();
    const Vec3 err(truth.x() - est.x(), truth.y() - est.y(), wrap_angle(truth.z() - est.z()));
    // Infinite while P is singular (the start pose is known exactly): such ticks are skipped.
    last_nees_ = slam::pose_nees(truth, est, filter.pose_covariance());
    pose_sum_sq_ += err.head<2>().squaredNorm();
    heading_sum_sq_ += err.z() * err.z();
    if (std::isfinite(last_nees_)) {
      nees_sum_ += last_nees_;
      ++slam_count_;
    }
  }
}

Metrics MetricsRecorder::metrics(double t_end, const Model& model, const Data& data) const {
  Metrics m;
  m.scenario = scenario_->name;
  m.seed = scenario_->seed;
  m.sim_time_s = t_end;

  const std::vector<GroupData>& groups = data.groups;
  if (!groups.empty()) {
    FormationMetrics f;
    double ttf = 0.0, sum_sq = 0.0;
    std::size_t weight = 0;
    for (std::size_t g = 0; g < groups.size(); ++g) {
      const std::size_t n = groups[g].followers.size();
      f.followers += static_cast<int>(n);
      const double group_ttf = trackers_[g].time_to_formation_s();
      ttf = std::isnan(ttf) || std::isnan(group_ttf) ? kNaN : std::max(ttf, group_ttf);
      const double rms = trackers_[g].radius_error_rms_m();
      sum_sq += rms * rms * n;
      weight += n;
      f.radius_error_final_max_m =
          std::max(f.radius_error_final_max_m, trackers_[g].last().radius_error_max_m);
      f.spacing_error_final_max_m =
          std::max(f.spacing_error_final_max_m, trackers_[g].last().spacing_error_max_m);
    }
    f.groups = static_cast<int>(groups.size());
    f.target_radius_m = groups.front().target_radius_m;
    f.spacing_m = scenario_->formation.spacing;
    f.radius_error_rms_m = weight ? std::sqrt(sum_sq / weight) : 0.0;
    f.time_to_formation_s = finite_or_empty(ttf);
    f.min_robot_distance_m = finite_or_empty(contacts_->min_distance_m());
    f.collisions = contacts_->collisions();
    m.formation = f;
  }

  for (const FaultRecord& f : faults_) {
    FaultMetrics fm;
    fm.robot = f.fault.robot;
    fm.at_s = f.at_s;
    fm.kind = std::string(to_string(f.fault.kind));
    fm.successor = f.fault.successor;
    if (!groups.empty() && std::isfinite(f.recovered_s)) {
      fm.reformation_time_s = f.recovered_s - f.at_s;
    }
    m.faults.push_back(fm);
  }
  // A run with real robots lists its faults too: one may be lost (kind `lost`).
  m.has_faults = !scenario_->faults.empty() ||
                 std::any_of(model.robots.begin(), model.robots.end(),
                             [](const RobotModel& r) { return r.is_hardware(); });

  m.tracking.rms_m = track_count_ ? std::sqrt(track_sum_sq_ / track_count_) : 0.0;
  m.tracking.final_max_m = track_final_max_;
  m.tracking.rms_second_half_m =
      track_count_late_ ? std::sqrt(track_sum_sq_late_ / track_count_late_) : 0.0;

  if (data.slam.filter) {
    const slam::EkfSlam& filter = *data.slam.filter;
    const std::vector<Vec2>& landmarks = model.landmarks;
    SlamMetrics s;
    s.association = filter.config().association;
    s.pose_rmse_m = slam_count_ ? std::sqrt(pose_sum_sq_ / slam_count_) : 0.0;
    s.heading_rmse_rad = slam_count_ ? std::sqrt(heading_sum_sq_ / slam_count_) : 0.0;
    s.nees_mean = slam_count_ ? nees_sum_ / slam_count_ : 0.0;
    s.nees_samples = slam_count_;
    s.landmarks_true = static_cast<int>(landmarks.size());
    s.landmarks_observed = data.slam.observed_count;
    const slam::MapMatch match = slam::match_map(filter, landmarks.size());
    double lm_sum_sq = 0.0;
    for (std::size_t id = 0; id < landmarks.size(); ++id) {
      const int k = match.entry_of_true[id];
      if (k >= 0) lm_sum_sq += (filter.landmark(k) - landmarks[id]).squaredNorm();
    }
    s.landmarks_mapped = match.mapped();
    s.map_entries = filter.landmark_count();
    s.duplicate_entries = static_cast<int>(match.extra_entries.size());
    s.landmark_rmse_m = s.landmarks_mapped ? std::sqrt(lm_sum_sq / s.landmarks_mapped) : 0.0;
    m.slam = s;
  }

  m.control.torque_rms_nm = torque_count_ ? std::sqrt(torque_sum_sq_ / torque_count_) : 0.0;
  m.control.saturation_fraction =
      torque_count_ ? static_cast<double>(saturated_count_) / torque_count_ : 0.0;
  m.safety.obstacle_collisions = obstacle_collisions_;
  m.safety.min_obstacle_clearance_m = finite_or_empty(min_obstacle_clearance_);
  return m;
}

}  // namespace fleetform::sim
