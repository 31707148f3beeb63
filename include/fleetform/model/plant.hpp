#pragma once
// The true robot: reduced Euler-Lagrange dynamics in body velocities (docs/design.md §2).
//   m v' - m b w^2            = (tau_R + tau_L)/r - F(v) - tau_d,v
//   (I + m b^2) w' + m b v w  = R (tau_R - tau_L)/r - F(w) - tau_d,w
//   x' = v cos(theta), y' = v sin(theta), theta' = w
// Units are SI (m, rad, s, kg, N, N m). Nothing here throws, and no precondition is checked
// (these run in the RK4 inner loop): a violated @pre gives inf or NaN, which the simulation loop
// reports as a diverging run.
#include <cmath>

#include "fleetform/common/types.hpp"
#include "fleetform/model/robot_params.hpp"

namespace fleetform::model {

/// Axle-centre pose and body velocities.
struct RobotState {
  double x = 0.0;      // m
  double y = 0.0;      // m
  double theta = 0.0;  // rad
  double v = 0.0;      // m/s, forward speed of the axle centre
  double omega = 0.0;  // rad/s
};

/// Time derivative of RobotState, same layout.
struct StateDerivative {
  double x = 0.0, y = 0.0, theta = 0.0, v = 0.0, omega = 0.0;
};

/// Phases of the seeded sinusoidal disturbance of one robot, with their sines and cosines kept
/// so that the disturbance costs one sin/cos pair per evaluation.
struct DisturbancePhases {
  DisturbancePhases(double forward = 0.0, double rotation = 0.0)
      : forward_rad(forward),
        rotation_rad(rotation),
        cos_forward(std::cos(forward)),
        sin_forward(std::sin(forward)),
        cos_rotation(std::cos(rotation)),
        sin_rotation(std::sin(rotation)) {}
  double forward_rad, rotation_rad;
  double cos_forward, sin_forward, cos_rotation, sin_rotation;
};

/// Mass and inertia in effect at time t (payload step included).
struct MassProperties {
  double mass = 0.0;         // kg
  double inertia_com = 0.0;  // kg m^2 about the centre of mass
};
MassProperties mass_properties(const RobotParams& params, double t_s);

/// Friction force/torque of one channel: viscous * s + coulomb * tanh(s / smoothing); N for a speed
/// in m/s, N m for a rate in rad/s. @pre friction.coulomb_smoothing > 0.
double friction(const FrictionParams& friction, double speed);

/// Disturbance (forward N, rotation N m) at time t_s (s), bounded by params.amplitude.
Vec2 disturbance(const DisturbanceParams& params, const DisturbancePhases& phases, double t_s);

/// Wheel torques (N m) clipped to +-max_wheel_torque each. @pre max_wheel_torque >= 0.
Vec2 saturate_torques(const Vec2& wheel_torques, double max_wheel_torque);

/// Input matrix of the reduced dynamics, B_bar = (1/r) [[1, 1], [R, -R]]: body force/torque
/// from wheel torques (tau_R, tau_L). Lengths in m. @pre wheel_radius > 0.
Mat2 input_matrix(double wheel_radius, double half_track);
/// B_bar^-1 = (r/2) [[1, 1/R], [1, -1/R]]: wheel torques from body force/torque.
/// @pre half_track > 0.
Mat2 input_matrix_inverse(double wheel_radius, double half_track);

/// Control point P = (x + d cos(theta), y + d sin(theta)) in m; d = lookahead (m).
Vec2 control_point(const RobotState& state, double lookahead);
/// J(theta) with P' = J (v, w)^T: [[cos, -d sin], [sin, d cos]] (top block of the paper's S(q), eq.
/// 5).
Mat2 point_jacobian(double theta, double lookahead);
/// J^-1 = [[cos, sin], [-sin/d, cos/d]]. @pre lookahead != 0 (J is singular at d = 0).
Mat2 point_jacobian_inverse(double theta, double lookahead);
/// dJ^-1/dtheta (per rad), for the analytic derivative of commands built on J^-1.
/// @pre lookahead != 0.
Mat2 point_jacobian_inverse_dtheta(double theta, double lookahead);
/// P' = J(theta) (v, w) in m/s.
Vec2 control_point_velocity(const RobotState& state, double lookahead);

/// Reduced inertia M_bar = diag(m, I + m b^2) at time t_s (kg, kg m^2).
Mat2 reduced_inertia(const RobotParams& params, double t_s);
/// Velocity-dependent (Coriolis/centripetal) term V_bar(v) v = (-m b w^2, m b v w) in N and N m,
/// for v in m/s and omega in rad/s.
Vec2 coriolis_force(const RobotParams& params, double t_s, double v, double omega);

/// Right-hand side of the plant (m/s, m/s, rad/s, m/s^2, rad/s^2) for wheel torques (N m) that
/// are already saturated, at time t_s. @pre params pass RobotParams::validate (m > 0,
/// I + m b^2 > 0, r > 0, coulomb_smoothing > 0).
StateDerivative plant_derivative(const RobotParams& params, const DisturbancePhases& phases,
                                 const RobotState& state, const Vec2& wheel_torques, double t_s);

/// One classical RK4 step from t_s to t_s + dt_s (s) with the torques (N m) held constant.
/// @pre as plant_derivative.
RobotState rk4_step(const RobotParams& params, const DisturbancePhases& phases,
                    const RobotState& state, const Vec2& wheel_torques, double t_s, double dt_s);

/// sin a and cos a of the disturbance's common phase a = 2 pi f t at the three times an RK4 step
/// from t_s evaluates it (t_s, t_s + dt_s/2, t_s + dt_s), computed exactly as rk4_step does. The
/// phase depends only on the frequency f (Hz) and the time, so robots that share f share these.
struct DisturbanceTrig {
  double sin_a[3] = {0.0, 0.0, 0.0};
  double cos_a[3] = {1.0, 1.0, 1.0};
};
DisturbanceTrig disturbance_trig(double frequency_hz, double t_s, double dt_s);

/// rk4_step with the disturbance's sines and cosines given: bit for bit the result of
/// rk4_step(params, phases, state, wheel_torques, t_s, dt_s) when
/// trig == disturbance_trig(params.disturbance.frequency, t_s, dt_s) (trig is unused when the
/// amplitude is 0). The fleet steppers compute trig once per sub-step and frequency.
/// @pre as plant_derivative.
RobotState rk4_step(const RobotParams& params, const DisturbancePhases& phases,
                    const RobotState& state, const Vec2& wheel_torques, double t_s, double dt_s,
                    const DisturbanceTrig& trig);

/// Kinetic energy 1/2 m v^2 + 1/2 (I + m b^2) w^2 in J (conserved without torque and friction).
double kinetic_energy(const RobotParams& params, const RobotState& state, double t_s);

/// True if every component of the state is finite.
bool is_finite(const RobotState& state);

}  // namespace fleetform::model
