#include "fleetform/model/plant.hpp"

#include <algorithm>
#include <cmath>

namespace fleetform::model {

MassProperties mass_properties(const RobotParams& params, double t_s) {
  MassProperties props{params.mass, params.inertia};
  if (params.payload.time >= 0.0 && t_s >= params.payload.time) {
    props.mass += params.payload.mass;
    props.inertia_com += params.payload.inertia;
  }
  return props;
}

double friction(const FrictionParams& f, double speed) {
  return f.viscous * speed + f.coulomb * std::tanh(speed / f.coulomb_smoothing);
}

namespace {

/// The disturbance from sin a and cos a of its common phase a:
/// sin(a + phi) = sin a cos phi + cos a sin phi.
Vec2 disturbance_from(const DisturbanceParams& params, const DisturbancePhases& phases, double sa,
                      double ca) {
  if (params.amplitude == 0.0) return Vec2::Zero();
  return params.amplitude * Vec2(sa * phases.cos_forward + ca * phases.sin_forward,
                                 sa * phases.cos_rotation + ca * phases.sin_rotation);
}

double disturbance_phase(double frequency_hz, double t_s) {
  return 2.0 * kPi * frequency_hz * t_s;
}

}  // namespace

Vec2 disturbance(const DisturbanceParams& params, const DisturbancePhases& phases, double t_s) {
  if (params.amplitude == 0.0) return Vec2::Zero();
  const double phase = disturbance_phase(params.frequency, t_s);
  return disturbance_from(params, phases, std::sin(phase), std::cos(phase));
}

DisturbanceTrig disturbance_trig(double frequency_hz, double t_s, double dt_s) {
  const double times[3] = {t_s, t_s + 0.5 * dt_s, t_s + dt_s};  // as rk4_step forms them
  DisturbanceTrig trig;
  for (int k = 0; k < 3; ++k) {
    const double phase = disturbance_phase(frequency_hz, times[k]);
    trig.sin_a[k] = std::sin(phase);
    trig.cos_a[k] = std::cos(phase);
  }
  return trig;
}

Vec2 saturate_torques(const Vec2& wheel_torques, double max_wheel_torque) {
  return Vec2(std::clamp(wheel_torques.x(), -max_wheel_torque, max_wheel_torque),
              std::clamp(wheel_torques.y(), -max_wheel_torque, max_wheel_torque));
}

Mat2 input_matrix(double wheel_radius, double half_track) {
  Mat2 b;
  b << 1.0, 1.0, half_track, -half_track;
  return b / wheel_radius;
}

Mat2 input_matrix_inverse(double wheel_radius, double half_track) {
  Mat2 b;
  b << 1.0, 1.0 / half_track, 1.0, -1.0 / half_track;
  return 0.5 * wheel_radius * b;
}

Vec2 control_point(const RobotState& s, double lookahead) {
  return Vec2(s.x + lookahead * std::cos(s.theta), s.y + lookahead * std::sin(s.theta));
}

Mat2 point_jacobian(double theta, double d) {
  const double c = std::cos(theta), s = std::sin(theta);
  Mat2 j;
  j << c, -d * s, s, d * c;
  return j;
}

Mat2 point_jacobian_inverse(double theta, double d) {
  const double c = std::cos(theta), s = std::sin(theta);
  Mat2 j;
  j << c, s, -s / d, c / d;
  return j;
}

Mat2 point_jacobian_inverse_dtheta(double theta, double d) {
  const double c = std::cos(theta), s = std::sin(theta);
  Mat2 j;
  j << -s, c, -c / d, -s / d;
  return j;
}

Vec2 control_point_velocity(const RobotState& s, double lookahead) {
  return point_jacobian(s.theta, lookahead) * Vec2(s.v, s.omega);
}

Mat2 reduced_inertia(const RobotParams& params, double t_s) {
  const MassProperties mp = mass_properties(params, t_s);
  const double b = params.com_offset;
  Mat2 m = Mat2::Zero();
  m(0, 0) = mp.mass;
  m(1, 1) = mp.inertia_com + mp.mass * b * b;  // parallel-axis theorem about the axle centre
  return m;
}

Vec2 coriolis_force(const RobotParams& params, double t_s, double v, double omega) {
  const double mb = mass_properties(params, t_s).mass * params.com_offset;
  return Vec2(-mb * omega * omega, mb * v * omega);
}

namespace {

/// Right-hand side with the time-dependent inputs (mass properties, disturbance) already
/// evaluated: RK4 needs them at only three distinct times per step, and the disturbance's sines
/// dominated the cost of a step when evaluated per stage.
StateDerivative derivative_with(const RobotParams& params, const MassProperties& mp,
                                const Vec2& dist, const RobotState& s, const Vec2& wheel_torques) {
  const double b = params.com_offset;
  const double r = params.wheel_radius;
  const double force = (wheel_torques.x() + wheel_torques.y()) / r;
  const double torque = params.half_track * (wheel_torques.x() - wheel_torques.y()) / r;
  const double mb = mp.mass * b;
  StateDerivative d;
  d.x = s.v * std::cos(s.theta);
  d.y = s.v * std::sin(s.theta);
  d.theta = s.omega;
  d.v = (force - friction(params.friction, s.v) - dist.x() + mb * s.omega * s.omega) / mp.mass;
  d.omega = (torque - friction(params.friction, s.omega) - dist.y() - mb * s.v * s.omega) /
            (mp.inertia_com + mp.mass * b * b);
  return d;
}

RobotState advance(const RobotState& s, const StateDerivative& d, double h) {
  return RobotState{s.x + h * d.x, s.y + h * d.y, s.theta + h * d.theta, s.v + h * d.v,
                    s.omega + h * d.omega};
}

}  // namespace

StateDerivative plant_derivative(const RobotParams& params, const DisturbancePhases& phases,
                                 const RobotState& s, const Vec2& wheel_torques, double t_s) {
  return derivative_with(params, mass_properties(params, t_s),
                         disturbance(params.disturbance, phases, t_s), s, wheel_torques);
}

namespace {

RobotState rk4_step_with(const RobotParams& params, const RobotState& s, const Vec2& tau,
                         double t_s, double dt_s, const Vec2& d0, const Vec2& d1, const Vec2& d2) {
  const double h = dt_s;
  const MassProperties m0 = mass_properties(params, t_s);
  const MassProperties m1 = mass_properties(params, t_s + 0.5 * h);
  const MassProperties m2 = mass_properties(params, t_s + h);
  const StateDerivative k1 = derivative_with(params, m0, d0, s, tau);
  const StateDerivative k2 = derivative_with(params, m1, d1, advance(s, k1, 0.5 * h), tau);
  const StateDerivative k3 = derivative_with(params, m1, d1, advance(s, k2, 0.5 * h), tau);
  const StateDerivative k4 = derivative_with(params, m2, d2, advance(s, k3, h), tau);
  RobotState out;
  out.x = s.x + h / 6.0 * (k1.x + 2.0 * k2.x + 2.0 * k3.x + k4.x);
  out.y = s.y + h / 6.0 * (k1.y + 2.0 * k2.y + 2.0 * k3.y + k4.y);
  out.theta = s.theta + h / 6.0 * (k1.theta + 2.0 * k2.theta + 2.0 * k3.theta + k4.theta);
  out.v = s.v + h / 6.0 * (k1.v + 2.0 * k2.v + 2.0 * k3.v + k4.v);
  out.omega = s.omega + h / 6.0 * (k1.omega + 2.0 * k2.omega + 2.0 * k3.omega + k4.omega);
  return out;
}

}  // namespace

RobotState rk4_step(const RobotParams& params, const DisturbancePhases& phases, const RobotState& s,
                    const Vec2& tau, double t_s, double dt_s) {
  const double h = dt_s;
  const Vec2 d0 = disturbance(params.disturbance, phases, t_s);
  const Vec2 d1 = disturbance(params.disturbance, phases, t_s + 0.5 * h);
  const Vec2 d2 = disturbance(params.disturbance, phases, t_s + h);
  return rk4_step_with(params, s, tau, t_s, dt_s, d0, d1, d2);
}

RobotState rk4_step(const RobotParams& params, const DisturbancePhases& phases, const RobotState& s,
                    const Vec2& tau, double t_s, double dt_s, const DisturbanceTrig& trig) {
  const DisturbanceParams& d = params.disturbance;
  return rk4_step_with(params, s, tau, t_s, dt_s,
                       disturbance_from(d, phases, trig.sin_a[0], trig.cos_a[0]),
                       disturbance_from(d, phases, trig.sin_a[1], trig.cos_a[1]),
                       disturbance_from(d, phases, trig.sin_a[2], trig.cos_a[2]));
}

double kinetic_energy(const RobotParams& params, const RobotState& s, double t_s) {
  const Mat2 m = reduced_inertia(params, t_s);
  return 0.5 * m(0, 0) * s.v * s.v + 0.5 * m(1, 1) * s.omega * s.omega;
}

bool is_finite(const RobotState& s) {
  return std::isfinite(s.x) && std::isfinite(s.y) && std::isfinite(s.theta) && std::isfinite(s.v) &&
         std::isfinite(s.omega);
}

}  // namespace fleetform::model
