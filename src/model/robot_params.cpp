#include "fleetform/model/robot_params.hpp"

#include <cmath>

namespace fleetform::model {
void FrictionParams::validate(ConfigErrors& errors) const {
  require(errors, std::isfinite(viscous) && viscous >= 0.0, "viscous", "must be >= 0");
  require(errors, std::isfinite(coulomb) && coulomb >= 0.0, "coulomb", "must be >= 0");
  require(errors, std::isfinite(coulomb_smoothing) && coulomb_smoothing > 0.0, "coulomb_smoothing",
          "must be > 0");
}

void DisturbanceParams::validate(ConfigErrors& errors) const {
  require(errors, std::isfinite(amplitude) && amplitude >= 0.0, "amplitude", "must be >= 0");
  require(errors, std::isfinite(frequency) && frequency >= 0.0, "frequency", "must be >= 0");
}

void PayloadParams::validate(ConfigErrors& errors) const {
  require(errors, std::isfinite(time), "time", "must be a finite number (negative disables)");
  require(errors, std::isfinite(mass), "mass", "must be finite");
  require(errors, std::isfinite(inertia), "inertia", "must be finite");
}

void RobotParams::validate(ConfigErrors& errors) const {
  require(errors, std::isfinite(mass) && mass > 0.0, "mass", "must be > 0 kg");
  require(errors, std::isfinite(inertia) && inertia > 0.0, "inertia",
          "must be > 0 kg m^2 (inertia about the centre of mass)");
  require(errors, std::isfinite(wheel_radius) && wheel_radius > 0.0, "wheel_radius",
          "must be > 0 m");
  require(errors, std::isfinite(half_track) && half_track > 0.0, "half_track", "must be > 0 m");
  require(errors, std::isfinite(lookahead) && lookahead > 0.0, "lookahead",
          "must be > 0 m (J(theta) is singular at d = 0)");
  require(errors, std::isfinite(com_offset), "com_offset", "must be finite");
  require(errors, std::isfinite(body_radius) && body_radius > 0.0, "body_radius", "must be > 0 m");
  require(errors, std::isfinite(body_radius) && body_radius >= half_track, "body_radius",
          "must be >= half_track (the wheels are inside the body disc)");
  require(errors, std::isfinite(max_wheel_torque) && max_wheel_torque > 0.0, "max_wheel_torque",
          "must be > 0 N m");
  std::size_t first = errors.size();
  friction.validate(errors);
  prefix_errors(errors, first, "friction");
  first = errors.size();
  disturbance.validate(errors);
  prefix_errors(errors, first, "disturbance");
  first = errors.size();
  payload.validate(errors);
  if (payload.time >= 0.0) {
    require(errors, mass + payload.mass > 0.0, "mass", "mass after the payload change must be > 0");
    require(errors, inertia + payload.inertia > 0.0, "inertia",
            "inertia after the payload change must be > 0");
  }
  prefix_errors(errors, first, "payload");
}

}  // namespace fleetform::model
