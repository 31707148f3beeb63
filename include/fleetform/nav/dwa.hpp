#pragma once
// The local planner (docs/navigation.md): Fox, Burgard and Thrun's dynamic window approach ("The
// Dynamic Window Approach to Collision Avoidance", IEEE RAM 4(1), 1997). The velocities (v, omega)
// reachable within one control period from the current ones (the window, clipped to the limits)
// are sampled on a grid. Each is admissible when the robot, commanded (v, omega) for one period dt
// and then braking at the limits along the same arc, stops before its disc footprint comes within
// the safety radius (body + margin) of a scan point (Fox's v <= sqrt(2 dist a) for both axes);
// contact along an arc is computed exactly (circle against disc), not sampled in time. Of the
// admissible ones, the best score
//   heading_weight   (1 - |bearing of the goal from the end| / pi)
// + progress_weight  (1 - |goal - end| / (|goal| + v_max horizon))
// + clearance_weight min(free path, clearance_cap) / clearance_cap
// + velocity_weight  v / v_max
// wins, where `end` is the pose after following (v, omega) for the horizon, or until the footprint
// would touch the safety radius when that comes first, and the free path is the arc length
// before that contact (Fox's `dist`).
#include <span>

#include "fleetform/common/config_error.hpp"
#include "fleetform/common/types.hpp"

namespace fleetform::nav {

struct DwaConfig {
  double v_max_mps = 0.5;         // > 0; v in [0, v_max] (no reversing)
  double omega_max_radps = 1.5;   // > 0; omega in [-omega_max, omega_max]
  double accel_max_mps2 = 1.0;    // > 0: the window is v +- accel dt, braking at accel
  double alpha_max_radps2 = 3.0;  // > 0: omega +- alpha dt, braking at alpha
  double dt_s = 0.1;              // control period, > 0
  double horizon_s = 2.0;         // how far ahead arcs are scored, in [dt, 100]
  int v_samples = 7;              // in [1, 1000], evenly over the window, ends included (1: the
  int omega_samples = 21;         // in [1, 1000]   current value, clipped to the limits)
  // Weights >= 0. A heading weight well below the progress weight keeps the robot from turning
  // back to face a goal behind a wall it is driving along (the tests' wall case).
  double heading_weight = 0.3;
  double progress_weight = 2.0;
  double clearance_weight = 0.5;
  double velocity_weight = 0.5;
  double clearance_cap_m = 1.0;  // > 0: a free path longer than this scores no more
  double body_radius_m = 0.2;    // > 0
  double margin_m = 0.05;        // >= 0: the safety radius is body_radius + margin
};

/// Every problem, keys as the fields without units (`v_max`, `omega_samples`, `body_radius`, ...).
ConfigErrors validate(const DwaConfig& config);

struct DwaCommand {
  double v_mps = 0.0;
  double omega_radps = 0.0;
  /// True when no admissible (v, omega) has v > 0: the command is then a turn in place (v = 0; a
  /// disc footprint does not move when turning) -- the best scored one when the window holds
  /// v = 0, else a stop braking harder than accel_max, turning towards the goal as far as the
  /// window allows.
  bool blocked = false;
  /// Arc length before the chosen arc's footprint would touch the safety radius (+infinity when
  /// it never does, and for turns in place).
  double free_path_m = 0.0;
};

/// The dynamic window for one robot. Const and allocation-free after construction, so one planner
/// can serve many calls (and threads) at once.
class DwaPlanner {
 public:
  /// @throws std::invalid_argument listing validate(config)'s problems.
  explicit DwaPlanner(const DwaConfig& config);
  const DwaConfig& config() const { return config_; }

  /// Chooses (v, omega) from the current (v_mps, omega_radps), the goal in the robot frame (x
  /// ahead, y to the left; e.g. a carrot point on the global path) and the latest scan taken at
  /// the robot's pose: point k at ranges[k] (cos angles[k], sin angles[k]); readings >=
  /// max_range_m, not finite or < 0 are not points. A point already within the safety radius
  /// (seen too late, or moving) forbids only arcs heading towards it (x > 0), so that the robot
  /// can leave. O(samples x beams), no allocation.
  /// @pre angles.size() == ranges.size(), finite v, omega and goal, max_range_m > 0 and finite.
  /// @throws std::invalid_argument otherwise.
  DwaCommand choose(double v_mps, double omega_radps, const Vec2& goal_robot,
                    std::span<const double> angles, std::span<const double> ranges,
                    double max_range_m) const;

 private:
  DwaConfig config_;
};

/// The pose (x, y, theta) reached from the origin heading +x after following (v, omega) for t.
Vec3 arc_pose(double v_mps, double omega_radps, double t_s);

/// The first time t >= 0 at which the footprint centre, following (v, omega) from the origin
/// heading +x, comes within `radius_m` of p (0 when it starts within; +infinity when never, at
/// any time). Exact: the arc's circle against the disc, or the line for omega = 0.
/// @pre v > 0, radius_m > 0 (unchecked).
double first_contact_s(double v_mps, double omega_radps, const Vec2& p, double radius_m);

/// How long, at constant speed, the path of "(v, omega) for dt, then braking at accel_max and
/// alpha_max along the same arc" takes: dt + t_brake / 2, t_brake = max(v / accel, |omega| /
/// alpha) (both decelerate linearly over t_brake, keeping the curvature). The path is the arc of
/// length v times this.
double stopping_time_s(const DwaConfig& config, double v_mps, double omega_radps);

}  // namespace fleetform::nav
