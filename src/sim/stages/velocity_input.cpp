// Robots driven by velocity commands from outside (scenario key `control.source: ros2`): the
// command in force at a tick, and the reference of the control point that goes with it, so that
// the dynamic controller tracks the commanded (v, omega) as a robot base tracks cmd_vel.
#include <cmath>

#include "sim/stages/stages.hpp"

namespace fleetform::sim {

Vec2 velocity_input(const RobotModel& m, const RobotData& r, double t_s) {
  // A silent source stops the robot: a command older than the timeout counts as (0, 0).
  if (!(t_s - r.velocity_input_stamp_s <= m.command_timeout_s)) return Vec2::Zero();
  return r.velocity_input;
}

reference::Reference velocity_input_reference(const RobotModel& m, const RobotData& r,
                                              const Vec2& velocity) {
  // P = (x + d cos theta, y + d sin theta) moves at P' = J(theta) (v, omega) (docs/design.md
  // §3.1); the command is held over the tick, so the reference has no acceleration.
  const double theta = r.estimate.theta;
  const double d = m.params.lookahead;
  reference::Reference ref;
  ref.point = model::control_point(r.estimate, d);
  ref.point_velocity = Vec2(std::cos(theta) * velocity.x() - d * std::sin(theta) * velocity.y(),
                            std::sin(theta) * velocity.x() + d * std::cos(theta) * velocity.y());
  return ref;
}

}  // namespace fleetform::sim
