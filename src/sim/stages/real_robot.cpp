// A real robot's limited command and predicted motion (real_robot.hpp).
#include "sim/stages/real_robot.hpp"

#include <algorithm>
#include <cmath>

namespace fleetform::sim {

Vec2 limited_command(const Vec2& command, double max_speed, double max_turn_rate) {
  double scale = 1.0;
  const double v = std::abs(command.x()), omega = std::abs(command.y());
  if (v > max_speed) scale = std::min(scale, max_speed / v);
  if (omega > max_turn_rate) scale = std::min(scale, max_turn_rate / omega);
  return command * scale;
}

model::RobotState unicycle_arc(const model::RobotState& state, const Vec2& command, double dt_s) {
  model::RobotState out = state;
  const double dtheta = command.y() * dt_s;
  const double mid = state.theta + 0.5 * dtheta;
  const double chord = std::abs(dtheta) > 1e-12 ? std::sin(0.5 * dtheta) / (0.5 * dtheta) : 1.0;
  out.x += command.x() * dt_s * chord * std::cos(mid);
  out.y += command.x() * dt_s * chord * std::sin(mid);
  out.theta += dtheta;
  out.v = command.x();
  out.omega = command.y();
  return out;
}

}  // namespace fleetform::sim
