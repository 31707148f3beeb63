// The control stage: the kinematic law turns each robot's reference into a commanded body
// velocity, its dynamic controller into wheel torques, saturated at the motors' limit
// (docs/design.md §3). Every robot on its own, in parallel; a non-finite command stops the run.
#include <cmath>

#include "fleetform/control/kinematic_law.hpp"
#include "sim/stages/stages.hpp"

namespace fleetform::sim {
namespace {

bool finite(const Vec2& v) {
  return std::isfinite(v.x()) && std::isfinite(v.y());
}

/// Kinematic law + dynamic controller + saturation of robot i. False if not finite.
bool track_and_actuate(const Model& m, RobotData& r, std::size_t i, double t_s) {
  const model::RobotParams& params = m.robots[i].params;
  control::KinematicCommand command;
  if (m.robots[i].source == scenario::ReferenceSource::ros2) {
    // The commanded body velocity is v_c itself (held over the tick: no v_c').
    command.velocity = velocity_input(m.robots[i], r, t_s);
  } else {
    command = control::kinematic_command(m.robots[i].kinematic, params.lookahead, r.estimate,
                                         r.reference);
  }
  control::ControlInput input;
  input.t_s = t_s;
  input.dt_s = m.scenario.dt.control;
  input.state = r.estimate;
  input.command = command;
  input.reference = r.reference;
  const control::ControlOutput out = r.controller->compute(input);
  if (r.ideal_kinematic) {
    r.velocity_command = out.velocity;
    r.torques = Vec2::Zero();
  } else {
    r.torques = model::saturate_torques(out.wheel_torques, params.max_wheel_torque);
  }
  return finite(r.torques) && finite(r.velocity_command) && finite(command.velocity);
}

}  // namespace

namespace stages {

bool control(const Model& m, Data& d, const StageContext& ctx) {
  const double t_s = static_cast<double>(d.tick) * m.scenario.dt.control;
  ctx.for_ranges(d.robots.size(), ctx.grain_or(kControlGrain),
                 [&](std::size_t begin, std::size_t end) {
                   for (std::size_t i = begin; i < end; ++i) {
                     RobotData& r = d.robots[i];
                     d.failed[i] = 0;
                     if (r.halted || !m.robots[i].has_body()) continue;  // no torque
                     d.failed[i] = track_and_actuate(m, r, i, t_s) ? 0 : 1;
                   }
                 });
  const int bad = first_failed(d);
  if (bad < 0) return true;
  d.divergence = {bad, t_s, "produced a non-finite command"};
  return false;
}

}  // namespace stages
}  // namespace fleetform::sim
