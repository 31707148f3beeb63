// The sensing and reference stages: what each robot knows of itself at the current tick, the
// references that do not depend on the others (paths, virtual leaders), and the points the
// followers' field reads of everyone (docs/design.md §1).
#include "sim/stages/stages.hpp"

namespace fleetform::sim {
namespace {

/// Robot i's own pose: a halted robot holds its pose; every robot but the SLAM leader knows its
/// own (the SLAM leader's estimate came from its filter, in the estimation stage).
void sense(const Model& m, Data& d, std::size_t i) {
  RobotData& r = d.robots[i];
  if (r.halted) r.state = r.halt_state;  // halts where it is
  if (!m.slam_leader.valid() || m.slam_leader.index() != i) r.estimate = r.state;
}

/// Robot i's path reference (or virtual leader's point), control point and axle.
void refer(const Model& m, Data& d, std::size_t i, double t_s) {
  RobotData& r = d.robots[i];
  if (r.role == Role::virtual_leader) {
    update_virtual_leader(r, t_s);
  } else if (m.robots[i].source == scenario::ReferenceSource::ros2) {
    r.reference = velocity_input_reference(m.robots[i], r, velocity_input(m.robots[i], r, t_s));
  } else if (r.path) {
    r.reference = r.path->sample(t_s);  // leaders, standalone robots
  }
  d.control_points[i] = control_point(m, d, i);
  d.axles[i] = Vec2(r.state.x, r.state.y);
}

/// Without lidars nothing between the two stages reads the robots (the lidar stage scans the
/// others' bodies), and each robot's sensing and reference are its own: one parallel pass does
/// both (one fork and join per tick fewer), with the same results.
bool fused(const Model& m) {
  return m.lidar_robots.empty();
}

}  // namespace

namespace stages {

bool sensing(const Model& m, Data& d, const StageContext& ctx) {
  const double t_s = static_cast<double>(d.tick) * m.scenario.dt.control;
  const bool and_reference = fused(m);
  ctx.for_ranges(d.robots.size(), ctx.grain_or(kPrepareGrain),
                 [&](std::size_t begin, std::size_t end) {
                   for (std::size_t i = begin; i < end; ++i) {
                     sense(m, d, i);
                     if (and_reference) refer(m, d, i, t_s);
                   }
                 });
  return true;
}

bool reference(const Model& m, Data& d, const StageContext& ctx) {
  if (fused(m)) return true;  // done with the sensing
  const double t_s = static_cast<double>(d.tick) * m.scenario.dt.control;
  ctx.for_ranges(d.robots.size(), ctx.grain_or(kPrepareGrain),
                 [&](std::size_t begin, std::size_t end) {
                   for (std::size_t i = begin; i < end; ++i) refer(m, d, i, t_s);
                 });
  return true;
}

}  // namespace stages
}  // namespace fleetform::sim
