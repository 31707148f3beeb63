#include "fleetform/control/kinematic_law.hpp"

#include <cmath>

namespace fleetform::control {
namespace {

// Below this reference speed the reference heading atan2(p_d') is undefined; backstepping then
// holds the robot's own heading as reference (e3 = 0) and drops the curvature feed-forward.
constexpr double kMinReferenceSpeed = 1e-6;  // m/s
}  // namespace

void KinematicLawConfig::validate(ConfigErrors& errors) const {
  require(errors, !to_string(type).empty(), "type",
          "unknown kinematic law; valid: " + enum_choices<KinematicLawType>());
  // K_p = 0 is legitimate: the `direct` formation mode evaluates the field at P itself.
  require(errors, std::isfinite(kp) && kp >= 0.0, "kp", "must be >= 0 1/s");
  require(errors, std::isfinite(k1) && k1 > 0.0, "k1", "must be > 0 1/s (Kanayama stability)");
  require(errors, std::isfinite(k2) && k2 > 0.0, "k2", "must be > 0 1/m^2 (Kanayama stability)");
  require(errors, std::isfinite(k3) && k3 > 0.0, "k3", "must be > 0 1/m (Kanayama stability)");
}

KinematicCommand lookahead_law(const KinematicLawConfig& config, double lookahead_m,
                               const model::RobotState& state, const Reference& reference) {
  // docs/design.md §3.1: u = p_d' + K_p (p_d - P), v_c = J^-1(theta) u.
  const Vec2 p = model::control_point(state, lookahead_m);
  const Vec2 body_velocity(state.v, state.omega);
  const Vec2 u = reference.point_velocity + config.kp * (reference.point - p);
  const Mat2 j_inv = model::point_jacobian_inverse(state.theta, lookahead_m);

  // v_c' = d(J^-1)/dtheta * theta' * u + J^-1 u', with theta' = w and P' = J v of the measured
  // state: u' = p_d'' + K_p (p_d' - J v).
  const Vec2 p_dot = model::point_jacobian(state.theta, lookahead_m) * body_velocity;
  const Vec2 u_dot = reference.point_acceleration + config.kp * (reference.point_velocity - p_dot);
  KinematicCommand command;
  command.velocity = j_inv * u;
  command.acceleration =
      model::point_jacobian_inverse_dtheta(state.theta, lookahead_m) * (state.omega * u) +
      j_inv * u_dot;
  return command;
}

KinematicCommand backstepping_law(const KinematicLawConfig& config, const model::RobotState& state,
                                  const Reference& reference) {
  // Reference axle motion from the reference point's motion (a unicycle moving along p_d(t)):
  // theta_r = atan2(p_d'), v_r = |p_d'|, w_r = (x' y'' - y' x'') / v_r^2.
  const Vec2& pv = reference.point_velocity;
  const Vec2& pa = reference.point_acceleration;
  const Vec2& pj = reference.point_jerk;
  const double v_r = pv.norm();
  double theta_r = state.theta;
  double w_r = 0.0, v_r_dot = 0.0, w_r_dot = 0.0;
  if (v_r > kMinReferenceSpeed) {
    const double v_r2 = v_r * v_r;
    const double cross = pv.x() * pa.y() - pv.y() * pa.x();  // x' y'' - y' x''
    const double dot = pv.dot(pa);                           // x' x'' + y' y''
    theta_r = std::atan2(pv.y(), pv.x());
    w_r = cross / v_r2;
    v_r_dot = dot / v_r;
    // d/dt (cross / v_r^2) = (x' y''' - y' x''') / v_r^2 - 2 cross (p'.p'') / v_r^4
    w_r_dot = (pv.x() * pj.y() - pv.y() * pj.x()) / v_r2 - 2.0 * cross * dot / (v_r2 * v_r2);
  }

  // Tracking error in the robot frame, e = T_e (q_r - q) (Kanayama 1990; Fierro & Lewis 1997).
  const double c = std::cos(state.theta), s = std::sin(state.theta);
  const double dx = reference.point.x() - state.x, dy = reference.point.y() - state.y;
  const double e1 = c * dx + s * dy;
  const double e2 = -s * dx + c * dy;
  const double e3 = wrap_angle(theta_r - state.theta);
  const double sin_e3 = std::sin(e3), cos_e3 = std::cos(e3);

  KinematicCommand command;
  command.velocity =
      Vec2(v_r * cos_e3 + config.k1 * e1, w_r + config.k2 * v_r * e2 + config.k3 * v_r * sin_e3);

  // Error dynamics with the measured (v, w): e1' = w e2 - v + v_r cos e3,
  // e2' = -w e1 + v_r sin e3, e3' = w_r - w; then differentiate v_c analytically.
  const double e1_dot = state.omega * e2 - state.v + v_r * cos_e3;
  const double e2_dot = -state.omega * e1 + v_r * sin_e3;
  const double e3_dot = w_r - state.omega;
  command.acceleration = Vec2(v_r_dot * cos_e3 - v_r * sin_e3 * e3_dot + config.k1 * e1_dot,
                              w_r_dot + config.k2 * (v_r_dot * e2 + v_r * e2_dot) +
                                  config.k3 * (v_r_dot * sin_e3 + v_r * cos_e3 * e3_dot));
  return command;
}

KinematicCommand kinematic_command(const KinematicLawConfig& config, double lookahead_m,
                                   const model::RobotState& state, const Reference& reference) {
  if (config.type == KinematicLawType::backstepping)
    return backstepping_law(config, state, reference);
  return lookahead_law(config, lookahead_m, state, reference);
}

}  // namespace fleetform::control
