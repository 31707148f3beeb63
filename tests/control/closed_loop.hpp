#pragma once
// Closed-loop test fixture: the true plant (RK4 at 1 ms) under a kinematic law and a dynamic
// controller (10 ms control period, torques saturated), tracking an analytic circle. Kept in the
// tests so that the control area is checked without the simulation loop.
#include <cmath>
#include <memory>

#include "fleetform/common/types.hpp"
#include "fleetform/control/dynamic_controller.hpp"
#include "fleetform/control/kinematic_law.hpp"
#include "fleetform/model/plant.hpp"

namespace fleetform::control::testing {

/// p_d(t) on a circle about the origin, counter-clockwise, with all analytic derivatives.
struct Circle {
  double radius_m = 3.0;
  double speed_mps = 0.5;

  double rate() const { return speed_mps / radius_m; }
  double lap_s() const { return 2.0 * kPi * radius_m / speed_mps; }
  Reference at(double t_s) const {
    const double w = rate(), a = w * t_s, c = std::cos(a), s = std::sin(a);
    Reference ref;
    ref.point = radius_m * Vec2(c, s);
    ref.point_velocity = radius_m * w * Vec2(-s, c);
    ref.point_acceleration = -radius_m * w * w * Vec2(c, s);
    ref.point_jerk = radius_m * w * w * w * Vec2(s, -c);
    return ref;
  }
};

struct ClosedLoopSetup {
  model::RobotParams plant;  // the truth
  model::DisturbancePhases phases{0.0, kPi / 3.0};
  KinematicLawConfig law;
  DynamicControllerConfig controller;
  ControllerModel model;  // what the controller is told
  Circle circle;
  int laps = 2;
  double physics_dt_s = 0.001;
  int substeps = 10;  // control period = substeps * physics_dt_s
  /// Backstepping tracks the axle: measure the axle centre instead of the control point.
  bool measure_axle = false;
  /// Start offset of the measured point from p_d(0) (the robot starts at rest, tangent heading).
  Vec2 start_offset{0.3, -0.2};
};

struct ClosedLoopResult {
  double last_lap_rms_m = 0.0;
  double last_lap_max_m = 0.0;
  double torque_rms_nm = 0.0;
  bool finite = true;
  WeightNorms weight_norms;  // zeros for a controller without weights
};

/// Unicycle pose advanced exactly over dt with (v, w) held (the `kinematic` robot).
inline model::RobotState kinematic_step(model::RobotState s, double dt_s) {
  if (std::abs(s.omega) < 1e-12) {
    s.x += s.v * std::cos(s.theta) * dt_s;
    s.y += s.v * std::sin(s.theta) * dt_s;
    return s;
  }
  const double theta1 = s.theta + s.omega * dt_s, k = s.v / s.omega;
  s.x += k * (std::sin(theta1) - std::sin(s.theta));
  s.y -= k * (std::cos(theta1) - std::cos(s.theta));
  s.theta = theta1;
  return s;
}

inline ClosedLoopResult run_closed_loop(const ClosedLoopSetup& setup, std::uint64_t seed = 7) {
  std::unique_ptr<DynamicController> controller =
      make_controller(setup.controller, setup.model, seed);
  const double d = setup.plant.lookahead;
  const double control_dt = setup.physics_dt_s * setup.substeps;
  const Reference ref0 = setup.circle.at(0.0);
  const Vec2 start = ref0.point + setup.start_offset;
  model::RobotState state;
  state.theta = kPi / 2.0;  // tangent to the counter-clockwise circle at (R, 0)
  const double back = setup.measure_axle ? 0.0 : d;
  state.x = start.x() - back * std::cos(state.theta);
  state.y = start.y() - back * std::sin(state.theta);

  const long ticks = std::lround(setup.laps * setup.circle.lap_s() / control_dt);
  const long last_lap_start = ticks - std::lround(setup.circle.lap_s() / control_dt);
  ClosedLoopResult result;
  double sum_sq = 0.0, torque_sq = 0.0;
  long samples = 0;
  for (long k = 0; k < ticks; ++k) {
    const double t = k * control_dt;
    const Reference ref = setup.circle.at(t);
    const Vec2 measured =
        setup.measure_axle ? Vec2(state.x, state.y) : model::control_point(state, d);
    if (k >= last_lap_start) {
      const double err = (ref.point - measured).norm();
      sum_sq += err * err;
      result.last_lap_max_m = std::max(result.last_lap_max_m, err);
      ++samples;
    }
    ControlInput input;
    input.t_s = t;
    input.dt_s = control_dt;
    input.state = state;
    input.command = kinematic_command(setup.law, d, state, ref);
    input.reference = ref;
    const ControlOutput out = controller->compute(input);
    if (controller->sets_velocity()) {
      state.v = out.velocity.x();
      state.omega = out.velocity.y();
      state = kinematic_step(state, control_dt);
    } else {
      const Vec2 tau = model::saturate_torques(out.wheel_torques, setup.plant.max_wheel_torque);
      torque_sq += tau.squaredNorm() / 2.0;
      for (int i = 0; i < setup.substeps; ++i) {
        state = model::rk4_step(setup.plant, setup.phases, state, tau, t + i * setup.physics_dt_s,
                                setup.physics_dt_s);
      }
    }
    if (!model::is_finite(state)) {
      result.finite = false;
      return result;
    }
  }
  result.last_lap_rms_m = std::sqrt(sum_sq / static_cast<double>(samples));
  result.torque_rms_nm = std::sqrt(torque_sq / static_cast<double>(ticks));
  result.weight_norms = controller->weight_norms().value_or(WeightNorms{});
  return result;
}

}  // namespace fleetform::control::testing
