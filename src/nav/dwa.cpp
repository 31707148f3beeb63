#include "fleetform/nav/dwa.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "nav/config_check.hpp"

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

// a in [0, 2 pi).
double wrap_positive(double a) {
  a = std::fmod(a, 2.0 * kPi);
  return a < 0.0 ? a + 2.0 * kPi : a;
}

}  // namespace

ConfigErrors validate(const DwaConfig& c) {
  ConfigErrors e;
  require(e, positive(c.v_max_mps), "v_max", "must be > 0 (m/s)");
  require(e, positive(c.omega_max_radps), "omega_max", "must be > 0 (rad/s)");
  require(e, positive(c.accel_max_mps2), "accel_max", "must be > 0 (m/s^2)");
  require(e, positive(c.alpha_max_radps2), "alpha_max", "must be > 0 (rad/s^2)");
  require(e, positive(c.dt_s), "dt", "must be > 0 (s)");
  require(e, std::isfinite(c.horizon_s) && c.horizon_s >= c.dt_s && c.horizon_s <= 100.0, "horizon",
          "must be in [dt, 100] (s)");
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

double first_contact_s(double v, double omega, const Vec2& p, double radius) {
  if (p.squaredNorm() < radius * radius) return 0.0;
  if (std::abs(omega) < kStraight_radps) {
    // (v t - px)^2 + py^2 < r^2: the chord of the disc on the x axis.
    if (std::abs(p.y()) >= radius) return kInf;
    const double half = std::sqrt(radius * radius - p.y() * p.y());
    if (p.x() + half <= 0.0) return kInf;  // behind
    return std::max(p.x() - half, 0.0) / v;
  }
  // The footprint runs on the circle of radius R = |v / omega| about c = (0, v / omega), at the
  // angle phi0 + omega t (phi0 = -pi/2 turning left, +pi/2 turning right). It is within the disc
  // at the angles psi +- beta (law of cosines in the triangle c, p, footprint).
  const double rho = v / omega, R = std::abs(rho);
  const Vec2 q = p - Vec2(0.0, rho);
  const double d = q.norm();
  if (d + R <= radius) return 0.0;             // the whole circle is within the disc
  if (std::abs(d - R) >= radius) return kInf;  // the circle misses the disc
  const double cos_beta = (R * R + d * d - radius * radius) / (2.0 * R * d);
  const double beta = std::acos(std::clamp(cos_beta, -1.0, 1.0));
  const double psi = std::atan2(q.y(), q.x());
  const double phi0 = rho > 0.0 ? -0.5 * kPi : 0.5 * kPi;
  // The angle turned (|omega| t) until the near edge of the interval is reached.
  const double entry =
      omega > 0.0 ? wrap_positive(psi - beta - phi0) : wrap_positive(phi0 - psi - beta);
  // The start lies outside the disc (checked above), so it is not within the interval and the
  // entry comes first.
  return entry / std::abs(omega);
}

double stopping_time_s(const DwaConfig& c, double v, double omega) {
  const double brake = std::max(v / c.accel_max_mps2, std::abs(omega) / c.alpha_max_radps2);
  return c.dt_s + 0.5 * brake;
}

DwaPlanner::DwaPlanner(const DwaConfig& config) : config_(config) {
  detail::throw_if_invalid(validate(config), "DwaConfig");
}

DwaCommand DwaPlanner::choose(double v, double omega, const Vec2& goal,
                              std::span<const double> angles, std::span<const double> ranges,
                              double max_range_m) const {
  const DwaConfig& c = config_;
  if (angles.size() != ranges.size())
    throw std::invalid_argument("DwaPlanner::choose: angles and ranges differ in size");
  if (!std::isfinite(v) || !std::isfinite(omega) || !goal.allFinite())
    throw std::invalid_argument("DwaPlanner::choose: v, omega and the goal must be finite");
  if (!positive(max_range_m))
    throw std::invalid_argument("DwaPlanner::choose: max_range_m must be > 0 and finite");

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
  best.blocked = true;
  double best_score = -kInf;
  bool found = false;
  for (int i = 0; i < c.v_samples; ++i) {
    const double vs = sample(v_lo, v_hi, i, c.v_samples, v_now);
    for (int j = 0; j < c.omega_samples; ++j) {
      const double ws = sample(w_lo, w_hi, j, c.omega_samples, w_now);
      double contact = kInf;  // first contact time over every point
      if (vs > 0.0) {
        // A point farther than this is touched (if ever) after the horizon, the stop and an arc
        // length of clearance_cap: it changes neither admissibility nor score.
        const double reach =
            std::max(vs * std::max(T, stopping_time_s(c, vs, ws)), c.clearance_cap_m) + safety;
        for (std::size_t k = 0; k < ranges.size(); ++k) {
          const double r = ranges[k];
          if (!std::isfinite(r) || r < 0.0 || r >= max_range_m || r > reach) continue;
          const Vec2 p = r * Vec2(std::cos(angles[k]), std::sin(angles[k]));
          if (r < safety) {
            if (p.x() > 0.0) contact = 0.0;  // already too close: only moving away is allowed
            continue;
          }
          contact = std::min(contact, first_contact_s(vs, ws, p, safety));
        }
        if (stopping_time_s(c, vs, ws) > contact) continue;  // cannot stop before the contact
      }
      const Vec3 end = arc_pose(vs, ws, std::min(T, contact));
      const Vec2 to_goal = goal - end.head<2>();
      const double bearing = wrap_angle(std::atan2(to_goal.y(), to_goal.x()) - end.z());
      const double free_path = vs * contact;  // inf for turns in place and clear arcs
      const double score =
          c.heading_weight * (1.0 - std::abs(bearing) / kPi) +
          c.progress_weight * (1.0 - to_goal.norm() / (goal_distance + c.v_max_mps * T)) +
          c.clearance_weight * std::min(vs > 0.0 ? free_path : kInf, c.clearance_cap_m) /
              c.clearance_cap_m +
          c.velocity_weight * vs / c.v_max_mps;
      if (score > best_score) {
        best_score = score;
        best.v_mps = vs;
        best.omega_radps = ws;
        best.free_path_m = vs > 0.0 ? free_path : kInf;
        found = true;
      }
      if (vs > 0.0) best.blocked = false;
    }
  }
  if (found) return best;
  // Nothing admissible, and v = 0 is outside the window: stop, turning towards the goal (bearing
  // / dt would face it after one period) as far as the window allows.
  best.v_mps = 0.0;
  const double bearing = goal_distance > 0.0 ? std::atan2(goal.y(), goal.x()) : 0.0;
  best.omega_radps = std::clamp(bearing / c.dt_s, w_lo, w_hi);
  best.free_path_m = kInf;
  return best;
}

}  // namespace fleetform::nav
