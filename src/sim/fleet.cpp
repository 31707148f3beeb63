#include "fleet.hpp"

#include <cmath>

#include "fleetform/formation/formation_config.hpp"

namespace fleetform::sim {

namespace {

reference::PathConfig shifted(reference::PathConfig path, const Vec2& offset) {
  for (Vec2& w : path.waypoints) w += offset;
  path.center += offset;
  return path;
}

RobotRuntime make_robot(const scenario::RobotSpec& spec, Role role, int group, const Vec2& offset,
                        std::uint64_t seed, int index) {
  RobotRuntime r;
  r.name = spec.name;
  r.role = role;
  r.group = group;
  r.params = spec.params;
  r.state = model::RobotState{spec.start.x() + offset.x(), spec.start.y() + offset.y(),
                              spec.start.z(), 0.0, 0.0};
  r.estimate = r.state;
  r.kinematic = spec.control.kinematic;
  r.controller_name = spec.control.dynamic.type;
  if (spec.path) r.path.emplace(shifted(*spec.path, offset));
  if (role != Role::virtual_leader) {
    control::ControllerModel model;
    model.wheel_radius = spec.params.wheel_radius;
    model.half_track = spec.params.half_track;
    model.lookahead = spec.params.lookahead;
    model.nominal = spec.control.nominal;
    const std::uint64_t robot_seed = Rng::derive_seed(seed, 2 * static_cast<std::uint64_t>(index));
    r.controller = control::make_controller(spec.control.dynamic, model, robot_seed);
    r.ideal_kinematic = r.controller->sets_velocity();
    Rng phase_rng(Rng::derive_seed(seed, 2 * static_cast<std::uint64_t>(index) + 1));
    const double forward = phase_rng.uniform(0.0, 2.0 * kPi);
    r.phases = model::DisturbancePhases(forward, phase_rng.uniform(0.0, 2.0 * kPi));
  }
  return r;
}

}  // namespace

Vec2 RobotRuntime::control_point() const {
  return has_body() ? model::control_point(state, params.lookahead) : Vec2(state.x, state.y);
}

void update_virtual_leader(RobotRuntime& leader, double t_s) {
  leader.reference = leader.path->sample(t_s);
  const Vec2& p = leader.reference.point;
  const Vec2& v = leader.reference.point_velocity;
  // A virtual leader is a point: its "axle" and control point coincide (lookahead 0 in effect).
  leader.state.x = p.x();
  leader.state.y = p.y();
  if (v.norm() > 1e-9) leader.state.theta = std::atan2(v.y(), v.x());
  leader.state.v = 0.0;
  leader.state.omega = 0.0;
  leader.estimate = leader.state;
}

Fleet build_fleet(const scenario::Scenario& sc) {
  Fleet fleet;
  int index = 0;
  for (const scenario::RobotSpec& spec : sc.robots) {
    fleet.robots.push_back(make_robot(spec, Role::robot, -1, Vec2::Zero(), sc.seed, index++));
  }
  if (sc.leader) {
    for (int squad = 0; squad < sc.squads.count; ++squad) {
      const int column = squad % sc.squads.columns;
      const int row = squad / sc.squads.columns;
      const Vec2 offset(column * sc.squads.offset.x(), row * sc.squads.offset.y());
      Group group;
      group.leader = index;
      const Role leader_role = sc.leader->type == scenario::LeaderType::virtual_point
                                   ? Role::virtual_leader
                                   : Role::leader;
      scenario::RobotSpec leader_spec = sc.leader->robot;
      if (!leader_spec.path) {
        reference::PathConfig hold;
        hold.type = reference::PathType::hold;
        model::RobotState start{leader_spec.start.x(), leader_spec.start.y(), leader_spec.start.z(),
                                0.0, 0.0};
        hold.center = leader_role == Role::virtual_leader
                          ? Vec2(start.x, start.y)
                          : model::control_point(start, leader_spec.params.lookahead);
        leader_spec.path = hold;
      }
      if (sc.squads.count > 1) leader_spec.name.append("-").append(std::to_string(squad + 1));
      fleet.robots.push_back(make_robot(leader_spec, leader_role, squad, offset, sc.seed, index++));
      if (leader_role == Role::virtual_leader) {
        RobotRuntime& leader = fleet.robots.back();
        leader.params.body_radius = 0.0;
        leader.params.lookahead = 0.0;
        update_virtual_leader(leader, 0.0);
      }
      for (const scenario::RobotSpec& spec : sc.followers) {
        scenario::RobotSpec follower = spec;
        if (sc.squads.count > 1) follower.name.append("-").append(std::to_string(squad + 1));
        group.followers.push_back(index);
        fleet.robots.push_back(
            make_robot(follower, Role::follower, squad, offset, sc.seed, index++));
      }
      group.target_radius_m =
          formation::target_radius(sc.formation.spacing, static_cast<int>(group.followers.size()));
      fleet.groups.push_back(std::move(group));
    }
  }
  return fleet;
}

}  // namespace fleetform::sim
