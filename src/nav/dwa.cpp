#include "fleetform/nav/dwa.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace fleetform::nav {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Below this |omega| (rad/s) an arc is a segment (its sagitta over 10 m is below 1e-8 m).
constexpr double kStraight_radps = 1e-10;

bool positive(double x) {
  return std::isfinite(x) && x > 0.0;
}
bool non_negative(double x) {
  return std::isfinite(x) && x >= 0.0;
}

// Sample i of n evenly over [lo, hi], ends included; n == 1 gives `single`.
double sample(double lo, double hi, int i, int n, double single) {
  if (n == 1) return single;
  return lo + (hi - lo) * static_cast<double>(i) / static_cast<double>(n - 1);
}

}  // namespace

ConfigErrors validate(const DwaConfig& c) {
  ConfigErrors e;
  require(e, positive(c.v_max_mps), "v_max", "must be > 0 (m/s)");
  require(e, positive(c.omega_max_radps), "omega_max", "must be > 0 (rad/s)");
  require(e, positive(c.accel_max_mps2), "accel_max", "must be > 0 (m/s^2)");
  require(e, positive(c.alpha_max_radps2), "alpha_max", "must be > 0 (rad/s^2)");
  require(e, positive(c.dt_s), "dt", "must be > 0 (s)");
  require(e, std::isfinite(c.horizon_s) && c.horizon_s >= c.dt_s && c.horizon_s <= 100.0,
          "horizon", "must be in [dt, 100] (s)");
  require(e, c.v_samples >= 1 && c.v_samples <= 1000, "v_samples", "must be in [1, 1000]");
  require(e, c.omega_samples >= 1 && c.omega_samples <= 1000, "omega_samples",
          "must be in [1, 1000]");
  require(e, non_negative(c.heading_weight), "heading_weight", "must be >= 0");
  require(e, non_negative(c.progress_weight), "progress_weight", "must be >= 0");
  require(e, non_negative(c.clearance_weight), "clearance_weight", "must be >= 0");
  require(e, non_negative(c.velocity_weight), "velocity_weight", "must be >= 0");
  require(e, positive(c.clearance_cap_m), "clearance_cap", "must be > 0 (m)");
  require(e, positive(c.body_radius_m), "body_radius", "must be > 0 (m)");
  require(e, non_negative(c.margin_m), "margin", "must be >= 0 (m)");
  return e;
}

Vec3 arc_pose(double v, double omega, double t) {
  if (std::abs(omega) < kStraight_radps) return Vec3(v * t, 0.0, omega * t);
  const double a = omega * t, rho = v / omega;
  const double s = std::sin(0.5 * a);
  // 1 - cos a = 2 sin^2(a / 2), without the cancellation of 1 - cos for small a.
  return Vec3(rho * std::sin(a), 2.0 * rho * s * s, a);
}

double arc_distance(double v, double omega, double duration, const Vec2& p) {
  const double length = v * duration;
  if (length <= 0.0) return p.norm();
  if (std::abs(omega) < kStraight_radps) {  // the segment [0, length] of the x axis
    const double x = std::clamp(p.x(), 0.0, length);
    return std::hypot(p.x() - x, p.y());
  }
  // The centre of the turn is (0, rho), rho = v / omega; the footprint's angle about it is
  // phi0 + omega t with phi0 = -pi/2 (left turns) or +pi/2 (right turns).
  const double rho = v / omega, radius = std::abs(rho);
  const Vec2 c(0.0, rho);
  const Vec2 q = p - c;
  const double sweep = omega * duration;
  const double from_centre = q.norm();
  if (std::abs(sweep) >= 2.0 * kPi) return std::abs(from_centre - radius);
  const double phi0 = rho > 0.0 ? -0.5 * kPi : 0.5 * kPi;
  double psi = std::atan2(q.y(), q.x()) - phi0;
  bool on_arc = false;
  if (from_centre == 0.0) {
    on_arc = true;  // the centre: every point of the arc is at the radius
  } else if (sweep > 0.0) {
    psi = std::fmod(psi + 4.0 * kPi, 2.0 * kPi);  // [0, 2 pi)
    on_arc = psi <= sweep;
  } else {
    psi = -std::fmod(-psi + 4.0 * kPi, 2.0 * kPi);  // (-2 pi, 0]
    on_arc = psi >= sweep;
  }
  if (on_arc) return std::abs(from_centre - radius);
  const Vec3 end = arc_pose(v, omega, duration);
  return std::min(p.norm(), (p - end.head<2>()).norm());
}

DwaCommand dwa_choose(const DwaConfig& c, double v, double omega, const Vec2& goal,
                      std::span<const double> angles, std::span<const double> ranges,
                      double max_range_m) {
  const ConfigErrors errors = validate(c);
  if (!errors.empty())
    throw std::invalid_argument("dwa_choose: " + errors.front().key + ": " +
                                errors.front().message);
  if (angles.size() != ranges.size())
    throw std::invalid_argument("dwa_choose: angles and ranges differ in size");
  if (!std::isfinite(v) || !std::isfinite(omega) || !goal.allFinite())
    throw std::invalid_argument("dwa_choose: v, omega and the goal must be finite");
  if (!positive(max_range_m))
    throw std::invalid_argument("dwa_choose: max_range_m must be > 0 and finite");

  // The dynamic window: what one period's acceleration reaches, within the limits.
  const double v_lo = std::clamp(v - c.accel_max_mps2 * c.dt_s, 0.0, c.v_max_mps);
  const double v_hi = std::clamp(v + c.accel_max_mps2 * c.dt_s, 0.0, c.v_max_mps);
  const double w_lo =
      std::clamp(omega - c.alpha_max_radps2 * c.dt_s, -c.omega_max_radps, c.omega_max_radps);
  const double w_hi =
      std::clamp(omega + c.alpha_max_radps2 * c.dt_s, -c.omega_max_radps, c.omega_max_radps);
  const double v_now = std::clamp(v, 0.0, c.v_max_mps);
  const double w_now = std::clamp(omega, -c.omega_max_radps, c.omega_max_radps);

  const double safety = c.body_radius_m + c.margin_m;
  const double goal_distance = goal.norm();
  const double T = c.horizon_s;
  DwaCommand best;
  double best_score = -kInf;
  bool found = false;
  for (int i = 0; i < c.v_samples; ++i) {
    const double vs = sample(v_lo, v_hi, i, c.v_samples, v_now);
    const double reach = vs * T;  // no point of the path is farther than this from the robot
    for (int j = 0; j < c.omega_samples; ++j) {
      const double ws = sample(w_lo, w_hi, j, c.omega_samples, w_now);
      double nearest = kInf;
      for (std::size_t k = 0; k < ranges.size(); ++k) {
        const double r = ranges[k];
        if (!std::isfinite(r) || r < 0.0 || r >= max_range_m) continue;
        // A point at least `safety + cap` beyond the reach can neither collide nor lower the
        // (capped) clearance score.
        if (r - reach >= safety + c.clearance_cap_m) {
          nearest = std::min(nearest, r - reach);
          continue;
        }
        const Vec2 p = r * Vec2(std::cos(angles[k]), std::sin(angles[k]));
        nearest = std::min(nearest, arc_distance(vs, ws, T, p));
        if (nearest < safety) break;  // collides: no need to look further
      }
      if (nearest < safety) continue;
      const Vec3 end = arc_pose(vs, ws, T);
      const Vec2 to_goal = goal - end.head<2>();
      const double bearing = wrap_angle(std::atan2(to_goal.y(), to_goal.x()) - end.z());
      const double clearance = std::min(nearest - safety, c.clearance_cap_m);
      const double score =
          c.heading_weight * (1.0 - std::abs(bearing) / kPi) +
          c.progress_weight * (1.0 - to_goal.norm() / (goal_distance + c.v_max_mps * T)) +
          c.clearance_weight * clearance / c.clearance_cap_m +
          c.velocity_weight * vs / c.v_max_mps;
      if (score > best_score) {
        best_score = score;
        best.v_mps = vs;
        best.omega_radps = ws;
        best.clearance_m = nearest - safety;
        found = true;
      }
    }
  }
  if (found) return best;
  // Every arc collides: stop and turn in place towards the goal (bearing / dt would face it
  // after one period), as far as the window allows.
  best.blocked = true;
  best.v_mps = 0.0;
  const double bearing = goal_distance > 0.0 ? std::atan2(goal.y(), goal.x()) : 0.0;
  best.omega_radps = std::clamp(bearing / c.dt_s, w_lo, w_hi);
  best.clearance_m = -kInf;
  return best;
}

}  // namespace fleetform::nav
