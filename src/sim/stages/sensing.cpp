// The sensing and reference stages: what each robot knows of itself at the current tick, the
// references that do not depend on the others (paths, virtual leaders), and the points the
// followers' field reads of everyone (docs/design.md §1).
#include "sim/stages/stages.hpp"

namespace fleetform::sim::stages {

bool sensing(const Model& m, Data& d, const StageContext& ctx) {
  ctx.for_ranges(d.robots.size(), ctx.grain_or(kPrepareGrain),
                 [&](std::size_t begin, std::size_t end) {
                   for (std::size_t i = begin; i < end; ++i) {
                     RobotData& r = d.robots[i];
                     if (r.halted) r.state = r.halt_state;  // halts where it is
                     // The SLAM leader's estimate comes from its filter (estimation stage).
                     if (!m.slam_leader.valid() || m.slam_leader.index() != i) r.estimate = r.state;
                   }
                 });
  return true;
}

bool reference(const Model& m, Data& d, const StageContext& ctx) {
  const double t_s = static_cast<double>(d.tick) * m.scenario.dt.control;
  ctx.for_ranges(
      d.robots.size(), ctx.grain_or(kPrepareGrain), [&](std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; ++i) {
          RobotData& r = d.robots[i];
          if (r.role == Role::virtual_leader) {
            update_virtual_leader(r, t_s);
          } else if (m.robots[i].source == scenario::ReferenceSource::ros2) {
            r.reference =
                velocity_input_reference(m.robots[i], r, velocity_input(m.robots[i], r, t_s));
          } else if (r.path) {
            r.reference = r.path->sample(t_s);  // leaders, standalone robots
          }
          d.control_points[i] = control_point(m, d, i);
          d.axles[i] = Vec2(r.state.x, r.state.y);
        }
      });
  return true;
}

}  // namespace fleetform::sim::stages
