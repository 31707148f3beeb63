#pragma once
// Physical parameters of one differential-drive robot (docs/design.md §2.1). These are the truth
// the plant integrates; controllers see only the kinematic ones (wheel radius, half-track,
// look-ahead) and, for the oracle `computed_torque`, a nominal copy that may be wrong on purpose.
#include "fleetform/common/config_error.hpp"

namespace fleetform::model {

/// F(v) = viscous * v + coulomb * tanh(v / coulomb_smoothing); the same law acts on the forward
/// channel (N, with v in m/s) and the rotational channel (N m, with omega in rad/s).
struct FrictionParams {
  double viscous = 0.0;             // N s/m (forward), N m s/rad (rotation)
  double coulomb = 0.0;             // N (forward), N m (rotation)
  double coulomb_smoothing = 0.01;  // m/s or rad/s; tanh width replacing sign()
  /// Appends one error per invalid field (key = YAML key); never throws.
  void validate(ConfigErrors& errors) const;
};

/// tau_d(t) = amplitude * [sin(2 pi f t + phi_v), sin(2 pi f t + phi_w)], phases drawn from the
/// run's seed, so the disturbance is bounded by `amplitude` and reproducible.
struct DisturbanceParams {
  double amplitude = 0.0;  // N (forward) and N m (rotation)
  double frequency = 0.0;  // Hz
  /// Appends one error per invalid field (key = YAML key); never throws.
  void validate(ConfigErrors& errors) const;
};

/// A step change of the body's mass and inertia at `time` (payload picked up: positive, dropped:
/// negative). No controller is told. Disabled when time < 0.
struct PayloadParams {
  double time = -1.0;    // s
  double mass = 0.0;     // kg added (may be negative)
  double inertia = 0.0;  // kg m^2 added about the centre of mass (may be negative)
  /// Appends one error per invalid field (key = YAML key); never throws.
  void validate(ConfigErrors& errors) const;
};

struct RobotParams {
  double mass = 10.0;              // kg
  double inertia = 5.0;            // kg m^2 about the centre of mass (docs/model.md §1)
  double wheel_radius = 0.05;      // m
  double half_track = 0.5;         // m, axle centre to wheel
  double lookahead = 0.8;          // m, control point P ahead of the axle centre
  double com_offset = 0.0;         // m, centre of mass ahead of the axle centre (b)
  double body_radius = 0.55;       // m, disc enclosing the body, centred on the axle
  double max_wheel_torque = 50.0;  // N m per wheel (saturation)
  FrictionParams friction;
  DisturbanceParams disturbance;
  PayloadParams payload;

  /// Appends one error per problem, keys relative to the robot entry (e.g. "friction.viscous"),
  /// including the mass and inertia after a payload change; never throws.
  void validate(ConfigErrors& errors) const;
};

}  // namespace fleetform::model
