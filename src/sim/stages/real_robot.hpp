#pragma once
// A real robot's command and predicted motion between odometry messages (docs/ros2.md "Real
// robots"): fleetform's own (v, omega) limit, and the unicycle its base is taken to be while no
// newer odometry has come.
#include "fleetform/common/types.hpp"
#include "fleetform/model/plant.hpp"

namespace fleetform::sim {

/// `command` (v in m/s, omega in rad/s) scaled by the largest s in (0, 1] with |s v| <=
/// max_speed and |s omega| <= max_turn_rate: the limited command keeps the curvature omega / v
/// of the kinematic law's, so that the robot drives the same arc, only slower. Infinite limits
/// leave it as it is. @pre max_speed > 0 and max_turn_rate > 0 (validated scenario keys).
Vec2 limited_command(const Vec2& command, double max_speed, double max_turn_rate);

/// `state` moved along the exact unicycle arc of the constant command (v, omega) for dt_s: x +=
/// v dt chord cos(theta + omega dt / 2), y likewise with sin, theta += omega dt, where chord =
/// sin(omega dt / 2) / (omega dt / 2) (1 for omega dt = 0); v and omega become the command's.
model::RobotState unicycle_arc(const model::RobotState& state, const Vec2& command, double dt_s);

}  // namespace fleetform::sim
