#include "fleetform/sim/metrics.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

#include "fleetform/common/named_enum.hpp"
#include "fleetform/io/json_number.hpp"

namespace fleetform::sim {
namespace {

using Json = nlohmann::ordered_json;

using io::number_or_null;

Json formation_json(const FormationMetrics& f) {
  Json j;
  j["followers"] = f.followers;
  j["groups"] = f.groups;
  j["target_radius_m"] = number_or_null(f.target_radius_m);
  j["spacing_m"] = number_or_null(f.spacing_m);
  j["radius_error_rms_m"] = number_or_null(f.radius_error_rms_m);
  j["radius_error_final_max_m"] = number_or_null(f.radius_error_final_max_m);
  j["spacing_error_final_max_m"] = number_or_null(f.spacing_error_final_max_m);
  j["time_to_formation_s"] = number_or_null(f.time_to_formation_s);
  j["min_robot_distance_m"] = number_or_null(f.min_robot_distance_m);
  j["collisions"] = f.collisions;
  if (f.adapted_time_s) j["adapted_time_s"] = number_or_null(f.adapted_time_s);
  if (f.min_radius_in_force_m) j["min_radius_in_force_m"] = number_or_null(f.min_radius_in_force_m);
  if (f.column_time_s) j["column_time_s"] = number_or_null(f.column_time_s);
  if (f.column_time_s) j["column_error_max_m"] = number_or_null(f.column_error_max_m);
  return j;
}

Json slam_json(const SlamMetrics& s) {
  Json j;
  j["enabled"] = true;
  j["association"] = std::string(to_string(s.association));
  j["pose_rmse_m"] = number_or_null(s.pose_rmse_m);
  j["heading_rmse_rad"] = number_or_null(s.heading_rmse_rad);
  j["nees_mean"] = number_or_null(s.nees_mean);
  j["nees_samples"] = s.nees_samples;
  j["landmarks_true"] = s.landmarks_true;
  j["landmarks_observed"] = s.landmarks_observed;
  j["landmarks_mapped"] = s.landmarks_mapped;
  j["map_entries"] = s.map_entries;
  j["duplicate_entries"] = s.duplicate_entries;
  j["landmark_rmse_m"] = number_or_null(s.landmark_rmse_m);
  return j;
}

Json navigation_json(const NavigationMetrics& n) {
  Json j;
  j["goals"] = n.goals;
  j["goals_reached"] = n.goals_reached;
  j["time_to_goal_s"] = number_or_null(n.time_to_goal_s);
  j["path_length_m"] = number_or_null(n.path_length_m);
  j["replans"] = n.replans;
  j["min_clearance_m"] = number_or_null(n.min_clearance_m);
  j["map_iou"] = number_or_null(n.map_iou);
  return j;
}

}  // namespace

std::string to_json(const Metrics& m) {
  Json j;
  j["scenario"] = m.scenario;
  j["seed"] = m.seed;
  j["sim_time_s"] = number_or_null(m.sim_time_s);
  j["wall_time_s"] = number_or_null(m.wall_time_s);
  j["formation"] = m.formation ? formation_json(*m.formation) : Json(nullptr);
  Json tracking;
  tracking["rms_m"] = number_or_null(m.tracking.rms_m);
  tracking["final_max_m"] = number_or_null(m.tracking.final_max_m);
  tracking["rms_second_half_m"] = number_or_null(m.tracking.rms_second_half_m);
  j["tracking"] = tracking;
  j["slam"] = m.slam ? slam_json(*m.slam) : Json(nullptr);
  if (m.navigation) j["navigation"] = navigation_json(*m.navigation);
  Json control;
  control["torque_rms_nm"] = number_or_null(m.control.torque_rms_nm);
  control["saturation_fraction"] = number_or_null(m.control.saturation_fraction);
  j["control"] = control;
  Json safety;
  safety["obstacle_collisions"] = m.safety.obstacle_collisions;
  safety["min_obstacle_clearance_m"] = number_or_null(m.safety.min_obstacle_clearance_m);
  j["safety"] = safety;
  if (m.has_faults) {
    Json faults = Json::array();
    for (const FaultMetrics& f : m.faults) {
      Json e;
      e["robot"] = f.robot;
      e["at"] = number_or_null(f.at_s);
      e["kind"] = f.kind;
      if (!f.successor.empty()) e["successor"] = f.successor;
      e["reformation_time_s"] = number_or_null(f.reformation_time_s);
      faults.push_back(e);
    }
    j["faults"] = faults;
  }
  if (m.diverged) {
    j["diverged"] = true;
    j["divergence"] = m.divergence;
  }
  if (!m.stopped.empty()) j["stopped"] = m.stopped;
  if (!m.stuck.empty()) j["stuck"] = m.stuck;
  return j.dump(2) + "\n";
}

}  // namespace fleetform::sim
