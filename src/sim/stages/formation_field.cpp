// The formation field: every follower's reference from the potential field and its leader's
// feed-forward (docs/design.md §4). Reads the shared inputs of the tick (grid, points, axles,
// group fields, halted bodies) and the follower's own data only, and nothing the control stage
// writes, so it runs in the control stage's parallel pass, block by block just before the
// block's controllers (one fork and join per tick fewer, the robots' data still in the cache).
#include "fleetform/formation/fields.hpp"
#include "sim/stages/stages.hpp"

namespace fleetform::sim {
namespace {

/// Time constant of the filter that turns the follower's field velocity into p_d'' (s). The field
/// has no analytic time derivative (it depends on every neighbour's motion), so p_d'' is a
/// first-order filtered difference -- never a raw one (docs/design.md §4).
constexpr double kAccelerationFilter_s = 0.05;

formation::FieldContext field_context(const Model& m, const Data& d, const GroupData& g,
                                      const GroupField& field) {
  formation::FieldContext ctx;
  ctx.config = &m.scenario.formation;
  ctx.target_radius_m = g.target_radius_m;
  ctx.spacing_m = g.spacing_m;
  ctx.group_size = static_cast<int>(g.followers.size());
  ctx.centre_velocity = field.broadcast_velocity;
  ctx.control_points = d.control_points;
  ctx.axles = d.axles;
  ctx.body_radii_m = d.body_radii;
  ctx.pair_repulsive = d.pair_repulsive;
  ctx.grid = &d.grid;
  ctx.obstacles = m.obstacles;
  ctx.halted_bodies = d.halted_bodies;
  ctx.geometry = m.geometry ? &*m.geometry : nullptr;
  ctx.max_lookahead_m = m.max_lookahead_m;
  return ctx;
}

/// Follower f's desired point and its derivatives.
void follower_reference(const Model& m, Data& d, std::size_t f) {
  RobotData& r = d.robots[f];
  const double dt = m.scenario.dt.control;
  const formation::FormationConfig& config = m.scenario.formation;
  const auto group = static_cast<std::size_t>(m.robots[f].group);
  const GroupField& field = d.group_fields[group];
  formation::FieldContext ctx = field_context(m, d, d.groups[group], field);
  Rng* noise = d.noise_rngs.empty() ? nullptr : &d.noise_rngs[f];
  const Vec2 own = d.control_points[f];
  // Relative sensing of the leader when it is within S_r, else its broadcast.
  const bool sees_leader = (field.true_centre - own).norm() <= config.sensing_range;
  ctx.centre = sees_leader ? field.true_centre : field.broadcast_point;
  if (group == 0 && d.adapt.in_column) ctx.path_points = d.adapt.path_points;  // in line
  const bool virtual_mode = config.reference_mode == formation::ReferenceMode::virtual_point;
  if (virtual_mode && !r.reference_started) r.virtual_point = own;
  const Vec2 eval = virtual_mode ? r.virtual_point : own;
  const Vec2 velocity =
      formation::desired_point_velocity(ctx, static_cast<int>(f), eval, d.axles[f], r.slot, noise);
  if (r.reference_started) {
    const Vec2 raw = (velocity - r.previous_desired_velocity) / dt;
    r.filtered_acceleration +=
        (dt / (kAccelerationFilter_s + dt)) * (raw - r.filtered_acceleration);
  }
  r.previous_desired_velocity = velocity;
  r.reference_started = true;
  r.reference.point = eval;
  r.reference.point_velocity = velocity;
  r.reference.point_acceleration = r.filtered_acceleration;
  r.reference.point_jerk = Vec2::Zero();
  if (virtual_mode) r.virtual_point += dt * velocity;  // holonomic point under the field
}

}  // namespace

void formation_field(const Model& m, Data& d, std::size_t begin, std::size_t end) {
  if (d.groups.empty()) return;
  for (std::size_t i = begin; i < end; ++i) {
    const RobotData& r = d.robots[i];
    if (!r.halted && r.role == Role::follower) follower_reference(m, d, i);
  }
}

}  // namespace fleetform::sim
