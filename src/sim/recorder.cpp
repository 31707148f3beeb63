#include "recorder.hpp"

#include <cmath>
#include <limits>

#include "fleetform/common/types.hpp"
#include "fleetform/formation/formation_config.hpp"
#include "fleetform/model/plant.hpp"
#include "fleetform/slam/chi2.hpp"
#include "fleetform/slam/models.hpp"

namespace fleetform::sim {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

nlohmann::ordered_json number_or_null(double value) {
  return std::isfinite(value) ? nlohmann::ordered_json(value) : nlohmann::ordered_json(nullptr);
}

/// Tracking counts only robots whose p_d is not their own P by construction (direct-mode
/// followers have p_d = P, so their "error" is zero by definition and would dilute the metric).
bool has_tracking_reference(const RobotRuntime& r, const scenario::Scenario& sc) {
  if (!r.has_body()) return false;
  if (r.role == Role::follower) {
    return sc.formation.reference_mode == formation::ReferenceMode::virtual_point;
  }
  return true;
}

}  // namespace

Recorder::Recorder(const scenario::Scenario& sc, const Fleet& fleet,
                   const std::filesystem::path& dir, bool with_slam)
    : scenario_(sc), dir_(dir) {
  if (sc.output.robots_csv) {
    robots_csv_ = std::make_unique<io::CsvWriter>(
        dir / "robots.csv", "t,robot,role,x,y,theta,v,omega,px,py,pdx,pdy,tau_r,tau_l");
  }
  bool any_nn = false;
  for (const RobotRuntime& r : fleet.robots) {
    any_nn |= r.controller_type == "nn_velocity" || r.controller_type == "nn_point";
  }
  if (any_nn) nn_csv_ = std::make_unique<io::CsvWriter>(dir / "nn.csv", "t,robot,w_norm,v_norm");
  double max_body = 0.0;
  for (const RobotRuntime& r : fleet.robots) max_body = std::max(max_body, r.body_radius_m());
  axles_.resize(fleet.robots.size());
  body_radii_.resize(fleet.robots.size());
  if (!fleet.groups.empty()) {
    formation_csv_ = std::make_unique<io::CsvWriter>(
        dir / "formation.csv",
        "t,radius_error_rms_m,radius_error_max_m,spacing_error_max_m,min_robot_distance_m,"
        "in_formation");
    for (const Group& g : fleet.groups)
      trackers_.emplace_back(g.target_radius_m, sc.formation.spacing);
  }
  contacts_ =
      std::make_unique<formation::ContactMonitor>(fleet.robots.size(), std::max(max_body, 1e-3));
  if (with_slam) {
    slam_csv_ = std::make_unique<io::CsvWriter>(
        dir / "slam.csv",
        "t,x,y,theta,x_est,y_est,theta_est,cov_xx,cov_xy,cov_xtheta,cov_yy,cov_ytheta,"
        "cov_thetatheta,nees,landmarks_mapped");
  }
}

void Recorder::control_tick(const Fleet& fleet) {
  for (const RobotRuntime& r : fleet.robots) {
    if (!r.has_body() || r.ideal_kinematic) continue;
    torque_sum_sq_ += r.torques.squaredNorm();
    torque_count_ += 2;
    const double limit = r.params.max_wheel_torque * (1.0 - 1e-12);
    saturated_count_ += (std::abs(r.torques.x()) >= limit) + (std::abs(r.torques.y()) >= limit);
  }
}

void Recorder::log(double t, const Fleet& fleet, const std::optional<SlamView>& slam) {
  const bool late = t >= 0.5 * scenario_.duration;
  double tick_max = 0.0;
  for (std::size_t i = 0; i < fleet.robots.size(); ++i) {
    const RobotRuntime& r = fleet.robots[i];
    const Vec2 p = r.control_point();
    const Vec2& pd = r.reference.point;
    if (robots_csv_) {
      robots_csv_->field(t).field(static_cast<int>(i)).field(role_name(r.role));
      robots_csv_->field(r.state.x).field(r.state.y).field(r.state.theta);
      robots_csv_->field(r.state.v).field(r.state.omega).field(p.x()).field(p.y());
      robots_csv_->field(pd.x()).field(pd.y()).field(r.torques.x()).field(r.torques.y());
      robots_csv_->end_row();
    }
    if (nn_csv_ && r.controller &&
        (r.controller_type == "nn_velocity" || r.controller_type == "nn_point")) {
      const auto norms = r.controller->weight_norms();
      nn_csv_->field(t).field(static_cast<int>(i)).field(norms[0]).field(norms[1]);
      nn_csv_->end_row();
    }
    if (has_tracking_reference(r, scenario_)) {
      const double e2 = (p - pd).squaredNorm();
      track_sum_sq_ += e2;
      ++track_count_;
      if (late) {
        track_sum_sq_late_ += e2;
        ++track_count_late_;
      }
      tick_max = std::max(tick_max, std::sqrt(e2));
    }
    axles_[i] = Vec2(r.state.x, r.state.y);
    body_radii_[i] = r.body_radius_m();
  }
  track_final_max_ = tick_max;
  const formation::ContactMonitor::Tick contact = contacts_->add(axles_, body_radii_);

  if (formation_csv_) {
    double sum_sq = 0.0, radius_max = 0.0, spacing_max = 0.0;
    std::size_t n = 0;
    bool all_in = true;
    for (std::size_t g = 0; g < fleet.groups.size(); ++g) {
      const Group& group = fleet.groups[g];
      scratch_points_.clear();
      for (int f : group.followers) scratch_points_.push_back(fleet.robots[f].control_point());
      const formation::FormationSample s =
          trackers_[g].add(t, scratch_points_, fleet.robots[group.leader].control_point());
      sum_sq += s.radius_error_rms_m * s.radius_error_rms_m * group.followers.size();
      n += group.followers.size();
      radius_max = std::max(radius_max, s.radius_error_max_m);
      spacing_max = std::max(spacing_max, s.spacing_error_max_m);
      all_in = all_in && s.in_formation;
    }
    formation_csv_->field(t).field(n ? std::sqrt(sum_sq / n) : 0.0).field(radius_max);
    formation_csv_->field(spacing_max).field(contact.min_distance_m).field(all_in ? 1 : 0);
    formation_csv_->end_row();
  }

  if (slam && slam_csv_) {
    const RobotRuntime& leader = *slam->leader;
    const Vec3 est = slam->filter->pose();
    const Mat3 cov = slam->filter->pose_covariance();
    Vec3 err(leader.state.x - est.x(), leader.state.y - est.y(),
             wrap_angle(leader.state.theta - est.z()));
    // Infinite while P is singular (the start pose is known exactly): such ticks are skipped.
    const double nees =
        slam::pose_nees(Vec3(leader.state.x, leader.state.y, leader.state.theta), est, cov);
    slam_csv_->field(t).field(leader.state.x).field(leader.state.y).field(leader.state.theta);
    slam_csv_->field(est.x()).field(est.y()).field(est.z());
    slam_csv_->field(cov(0, 0)).field(cov(0, 1)).field(cov(0, 2)).field(cov(1, 1));
    slam_csv_->field(cov(1, 2)).field(cov(2, 2)).field(nees);
    slam_csv_->field(slam->filter->landmark_count());
    slam_csv_->end_row();
    pose_sum_sq_ += err.head<2>().squaredNorm();
    heading_sum_sq_ += err.z() * err.z();
    if (std::isfinite(nees)) {
      nees_sum_ += nees;
      ++slam_count_;
    }
  }
}

void Recorder::flush() {
  for (auto* w : {robots_csv_.get(), nn_csv_.get(), formation_csv_.get(), slam_csv_.get()}) {
    if (w) w->flush();
  }
}

nlohmann::ordered_json Recorder::finish(double t_end, const Fleet& fleet,
                                        const std::optional<SlamView>& slam) {
  flush();
  nlohmann::ordered_json m;
  m["scenario"] = scenario_.name;
  m["seed"] = scenario_.seed;
  m["sim_time_s"] = t_end;
  m["wall_time_s"] = 0.0;  // filled in by the caller

  if (!fleet.groups.empty()) {
    std::size_t followers = 0;
    double ttf = 0.0, sum_sq = 0.0, radius_final = 0.0, spacing_final = 0.0;
    std::size_t weight = 0;
    for (std::size_t g = 0; g < fleet.groups.size(); ++g) {
      const std::size_t n = fleet.groups[g].followers.size();
      followers += n;
      const double group_ttf = trackers_[g].time_to_formation_s();
      ttf = std::isnan(ttf) || std::isnan(group_ttf) ? kNaN : std::max(ttf, group_ttf);
      const double rms = trackers_[g].radius_error_rms_m();
      sum_sq += rms * rms * n;
      weight += n;
      radius_final = std::max(radius_final, trackers_[g].last().radius_error_max_m);
      spacing_final = std::max(spacing_final, trackers_[g].last().spacing_error_max_m);
    }
    nlohmann::ordered_json f;
    f["followers"] = followers;
    f["groups"] = fleet.groups.size();
    f["target_radius_m"] = fleet.groups.front().target_radius_m;
    f["spacing_m"] = scenario_.formation.spacing;
    f["radius_error_rms_m"] = weight ? std::sqrt(sum_sq / weight) : 0.0;
    f["radius_error_final_max_m"] = radius_final;
    f["spacing_error_final_max_m"] = spacing_final;
    f["time_to_formation_s"] = number_or_null(ttf);
    f["min_robot_distance_m"] = number_or_null(contacts_->min_distance_m());
    f["collisions"] = contacts_->collisions();
    m["formation"] = f;
  } else {
    m["formation"] = nullptr;
  }

  nlohmann::ordered_json tr;
  tr["rms_m"] = track_count_ ? std::sqrt(track_sum_sq_ / track_count_) : 0.0;
  tr["final_max_m"] = track_final_max_;
  tr["rms_second_half_m"] =
      track_count_late_ ? std::sqrt(track_sum_sq_late_ / track_count_late_) : 0.0;
  m["tracking"] = tr;

  if (slam) {
    const slam::EkfSlam& filter = *slam->filter;
    nlohmann::ordered_json s;
    s["enabled"] = true;
    s["association"] = filter.config().association;
    s["pose_rmse_m"] = slam_count_ ? std::sqrt(pose_sum_sq_ / slam_count_) : 0.0;
    s["heading_rmse_rad"] = slam_count_ ? std::sqrt(heading_sum_sq_ / slam_count_) : 0.0;
    s["nees_mean"] = slam_count_ ? nees_sum_ / slam_count_ : 0.0;
    // Two-sided 95 % band for the time average of a single run's NEES treated as independent
    // samples (3 dof each); ticks are correlated, so this band is indicative only.
    s["nees_samples"] = slam_count_;
    s["landmarks_true"] = slam->landmarks.size();
    s["landmarks_observed"] = slam->observed_landmarks;
    // landmarks.csv: one row per true landmark (with its best map entry) and per spurious entry.
    io::CsvWriter csv(dir_ / "landmarks.csv", "id,x_true,y_true,x_est,y_est,cov_xx,cov_xy,cov_yy");
    std::vector<int> map_of_true(slam->landmarks.size(), -1);
    std::vector<int> duplicates;
    int spurious = 0;
    for (int k = 0; k < filter.landmark_count(); ++k) {
      const int id = filter.landmark_true_id(k);
      if (id >= 0 && id < static_cast<int>(map_of_true.size())) {
        if (map_of_true[id] < 0) {
          map_of_true[id] = k;
        } else {
          duplicates.push_back(k);
        }
      } else {
        ++spurious;
      }
    }
    double lm_sum_sq = 0.0;
    int mapped = 0;
    for (std::size_t id = 0; id < slam->landmarks.size(); ++id) {
      const Vec2& truth = slam->landmarks[id];
      csv.field(static_cast<int>(id)).field(truth.x()).field(truth.y());
      const int k = map_of_true[id];
      if (k >= 0) {
        const Vec2 est = filter.landmark(k);
        const Mat2 c = filter.landmark_covariance(k);
        csv.field(est.x()).field(est.y()).field(c(0, 0)).field(c(0, 1)).field(c(1, 1));
        lm_sum_sq += (est - truth).squaredNorm();
        ++mapped;
      } else {
        for (int j = 0; j < 5; ++j) csv.field(kNaN);
      }
      csv.end_row();
    }
    for (int k = 0; k < filter.landmark_count(); ++k) {
      const int id = filter.landmark_true_id(k);
      const bool is_primary =
          id >= 0 && id < static_cast<int>(map_of_true.size()) && map_of_true[id] == k;
      if (is_primary) continue;
      const Vec2 est = filter.landmark(k);
      const Mat2 c = filter.landmark_covariance(k);
      csv.field(-1).field(kNaN).field(kNaN).field(est.x()).field(est.y());
      csv.field(c(0, 0)).field(c(0, 1)).field(c(1, 1));
      csv.end_row();
    }
    s["landmarks_mapped"] = mapped;
    s["map_entries"] = filter.landmark_count();
    s["duplicate_entries"] = duplicates.size() + static_cast<std::size_t>(spurious);
    s["landmark_rmse_m"] = mapped ? std::sqrt(lm_sum_sq / mapped) : 0.0;
    m["slam"] = s;
  } else {
    m["slam"] = nullptr;
  }

  nlohmann::ordered_json c;
  c["torque_rms_nm"] = torque_count_ ? std::sqrt(torque_sum_sq_ / torque_count_) : 0.0;
  c["saturation_fraction"] =
      torque_count_ ? static_cast<double>(saturated_count_) / torque_count_ : 0.0;
  m["control"] = c;
  return m;
}

}  // namespace fleetform::sim
