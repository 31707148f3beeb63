#pragma once
// The local planner (docs/navigation.md): Fox, Burgard and Thrun's dynamic window approach ("The
// Dynamic Window Approach to Collision Avoidance", IEEE RAM 4(1), 1997). The velocities (v, omega)
// reachable within one control period from the current ones (the window, clipped to the limits)
// are sampled on a grid; each is followed at constant speed over the horizon (an arc, or a segment
// when omega = 0), and the arcs whose disc footprint comes within the safety radius
// (body + margin) of a scan point are refused. Of the others the one with the best score
//   heading_weight (1 - |bearing of the goal from the arc's end| / pi)
// + progress_weight (1 - distance from the arc's end to the goal / (initial distance + reach))
// + clearance_weight min(clearance beyond the safety radius, clearance_cap) / clearance_cap
// + velocity_weight v / v_max
// wins. The arc's distance to each point is exact (point to circle arc), not sampled in time.
#include <span>

#include "fleetform/common/config_error.hpp"
#include "fleetform/common/types.hpp"

namespace fleetform::nav {

struct DwaConfig {
  double v_max_mps = 0.5;             // > 0; v in [0, v_max] (no reversing)
  double omega_max_radps = 1.5;       // > 0; omega in [-omega_max, omega_max]
  double accel_max_mps2 = 1.0;        // > 0: the window is v +- accel dt
  double alpha_max_radps2 = 3.0;      // > 0: omega +- alpha dt
  double dt_s = 0.1;                  // control period, > 0
  double horizon_s = 2.0;             // how long each (v, omega) is followed, >= dt
  int v_samples = 7;                  // >= 1, evenly over the window, ends included (1: the
  int omega_samples = 21;             // >= 1   current value, clipped to the limits)
  double heading_weight = 1.0;        // >= 0
  double progress_weight = 2.0;       // >= 0
  double clearance_weight = 0.3;      // >= 0
  double velocity_weight = 0.2;       // >= 0
  double clearance_cap_m = 1.0;       // > 0: clearance beyond this scores no more
  double body_radius_m = 0.2;         // > 0
  double margin_m = 0.05;             // >= 0: the footprint is body_radius + margin
};

/// Every problem, keys as the fields without units (`v_max`, `omega_samples`, `body_radius`, ...).
ConfigErrors validate(const DwaConfig& config);

struct DwaCommand {
  double v_mps = 0.0;
  double omega_radps = 0.0;
  /// True when every sampled (v, omega) collides (a turn in place collides only when a point is
  /// already within the safety radius): the command is then a stop, v = 0, turning in place
  /// towards the goal as fast as the window allows (a disc footprint does not move when turning).
  /// The stop may brake harder than accel_max when the window does not reach v = 0.
  bool blocked = false;
  /// The chosen arc's least distance to a scan point minus the safety radius: exact up to
  /// clearance_cap_m, a lower bound (>= the cap) beyond it; +infinity without points, -infinity
  /// when blocked.
  double clearance_m = 0.0;
};

/// Chooses (v, omega) from the current (v_mps, omega_radps), the goal in the robot frame (x ahead,
/// y to the left; e.g. a carrot point on the global path) and the latest scan taken at the robot's
/// pose: point k at ranges[k] (cos angles[k], sin angles[k]); readings >= max_range_m, not finite
/// or < 0 are not points. No chosen (v, omega) with v > 0 brings the footprint within
/// body_radius + margin of a point over the horizon. O(samples x beams), no allocation.
/// @pre validate(config) is empty, angles.size() == ranges.size(), finite v, omega, goal,
///      max_range_m > 0. @throws std::invalid_argument otherwise.
DwaCommand dwa_choose(const DwaConfig& config, double v_mps, double omega_radps,
                      const Vec2& goal_robot, std::span<const double> angles,
                      std::span<const double> ranges, double max_range_m);

/// Least distance from point p to the footprint centre's path when (v, omega) is followed for
/// `duration_s` from the origin heading +x: exact, the distance to an arc of radius v/omega (a
/// segment when omega = 0). Exposed for tests and for checking a trajectory.
/// @pre v >= 0, duration_s >= 0 (unchecked).
double arc_distance(double v_mps, double omega_radps, double duration_s, const Vec2& p);

/// The pose (x, y, theta) reached from the origin heading +x after following (v, omega) for t.
Vec3 arc_pose(double v_mps, double omega_radps, double t_s);

}  // namespace fleetform::nav
