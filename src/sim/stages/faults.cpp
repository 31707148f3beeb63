// The faults stage (scenario key `faults`, docs/scenario.md "Faults"): the faults due at the
// current tick change who is in which formation, who leads it and which bodies are fixed discs.
// Adding a fault kind: a case in apply() below (and its checks in scenario validation). Real
// robots (`hardware: ros2`) whose odometry stops are lost here too (kind `lost`).
#include <algorithm>

#include "fleetform/formation/formation_config.hpp"
#include "sim/metrics_recorder.hpp"
#include "sim/stages/stages.hpp"

namespace fleetform::sim {
namespace {

/// The polygon in force for group g with its n followers now, spacing L: rho =
/// formation::target_radius(L, n) (paper eq. 13; L itself for one follower), the same rule as at
/// the start.
void reform(const Model& m, Data& d, std::size_t g) {
  GroupData& group = d.groups[g];
  group.nominal_radius_m = formation::target_radius(m.scenario.formation.spacing,
                                                    static_cast<int>(group.followers.size()));
  // An adapted polygon keeps its scale factor (the adapt stage revises it next tick).
  const double scale =
      group.nominal_radius_m > 0.0 ? group.spacing_m / m.scenario.formation.spacing : 1.0;
  group.target_radius_m = scale * group.nominal_radius_m;
  d.recorder->set_target_radius(g, group.target_radius_m);
  assign_group_slots(m, d, g);
}

void leave_group(const Model& m, Data& d, std::size_t i) {
  const int g = m.robots[i].group;
  if (g < 0) return;
  auto& followers = d.groups[static_cast<std::size_t>(g)].followers;
  const auto it = std::find(followers.begin(), followers.end(), static_cast<int>(i));
  if (it == followers.end()) return;
  followers.erase(it);
  reform(m, d, static_cast<std::size_t>(g));
}

/// Stops where it is: no reference, no torque, no formation any more.
void halt(const Model& m, Data& d, std::size_t i) {
  RobotData& r = d.robots[i];
  r.halted = true;
  r.halt_state = r.state;
  r.halt_state.v = r.halt_state.omega = 0.0;
  r.state = r.halt_state;
  r.torques = Vec2::Zero();
  r.velocity_command = Vec2::Zero();
  leave_group(m, d, i);
  refresh_membership(m, d, i);
}

/// A stopped robot is no longer a member of any formation but a fixed disc in the world, so
/// the others treat it like a known obstacle (docs/scenario.md "Faults"): the shell of
/// obstacle_safety_distance around its body on their control points, body protection on their
/// axles, and they walk around it (formation::FieldContext::halted_bodies). It no longer takes
/// part in pair repulsion: as a member it kept every follower a whole spacing L away from it (2.6
/// m in the tests), so while the moving formation passed over it a stretch of the new ring some 5
/// m long was barred, the neighbours there were held outside the 5 % band for tens of seconds,
/// and the large push next to the body contact put the field at the circulation's side tie (|t.u|
/// = c), where the side flips from tick to tick (observed with 6 followers: one pinned against
/// the stopped body for 18 s). Its robot-robot body term is dropped (refresh_membership), since
/// the obstacle's body term has the same reach r_o + r_i + body_margin.
void become_obstacle(const Model& m, Data& d, std::size_t i) {
  if (!m.robots[i].has_body()) return;
  const model::RobotState& s = d.robots[i].state;
  d.halted_bodies.push_back({Vec2(s.x, s.y), m.robots[i].params.body_radius});
}

/// Removed, or not joined yet: no body, no neighbour, no contact; its last pose is kept.
void leave_world(const Model& m, Data& d, std::size_t i) {
  d.robots[i].in_world = false;
  halt(m, d, i);
}

void join(const Model& m, Data& d, std::size_t i) {
  RobotData& r = d.robots[i];
  r.in_world = true;
  r.halted = false;
  refresh_membership(m, d, i);
  const auto g = static_cast<std::size_t>(m.robots[i].group);
  auto& followers = d.groups[g].followers;
  followers.insert(std::upper_bound(followers.begin(), followers.end(), static_cast<int>(i)),
                   static_cast<int>(i));
  reform(m, d, g);
}

/// Whether robot i can take over a formation: a follower in the world, moving, a member.
bool can_lead(const Model& m, const Data& d, std::size_t i) {
  const RobotData& r = d.robots[i];
  if (r.role != Role::follower || !r.in_world || r.halted || m.robots[i].group < 0) return false;
  const auto& followers = d.groups[static_cast<std::size_t>(m.robots[i].group)].followers;
  return std::find(followers.begin(), followers.end(), static_cast<int>(i)) != followers.end();
}

/// A follower takes over its fallen leader's path; the others re-form around it.
void promote(const Model& m, Data& d, std::size_t successor, std::size_t old_leader) {
  leave_group(m, d, successor);
  RobotData& s = d.robots[successor];
  const RobotData& old = d.robots[old_leader];
  const auto g = static_cast<std::size_t>(m.robots[successor].group);
  d.groups[g].leader = static_cast<int>(successor);
  s.role = Role::leader;
  refresh_membership(m, d, successor);
  if (old.path) {
    // The same path, shifted so that it passes through the successor's control point now:
    // the successor drives parallel to the route and never through the fallen leader.
    const Vec2 offset = control_point(m, d, successor) - old.reference.point;
    reference::PathConfig shifted = old.path->config();
    for (Vec2& w : shifted.waypoints) w += offset;
    shifted.center += offset;
    s.path.emplace(shifted);
  }
  reform(m, d, g);
}

/// One fault: the table of fault kinds.
void apply(const Model& m, Data& d, const ScheduledFault& f, double t_s) {
  const std::size_t i = f.robot.index();
  const Role role = d.robots[i].role;
  const bool leader = role == Role::leader || role == Role::virtual_leader;
  switch (f.fault.kind) {
    case scenario::FaultKind::stop:
    case scenario::FaultKind::lost:  // a real robot gone silent: where it was last seen
      halt(m, d, i);
      become_obstacle(m, d, i);
      break;
    case scenario::FaultKind::remove:
      leave_world(m, d, i);
      break;
    case scenario::FaultKind::join:
      join(m, d, i);
      break;
  }
  // Validation refuses an absent successor up front; this check keeps one that is absent at run
  // time (removed, not joined yet, stopped) from taking over all the same.
  const bool promoted = leader && f.successor.valid() && f.successor != f.robot &&
                        can_lead(m, d, f.successor.index());
  if (promoted) promote(m, d, f.successor.index(), i);
  FaultEvent e;
  e.t_s = t_s;
  e.robot = f.robot.as_int();
  e.kind = f.fault.kind;
  e.successor = promoted ? f.successor.as_int() : -1;
  e.robot_id = f.robot;
  e.successor_id = promoted ? f.successor : RobotId();
  d.fault_events.push_back(e);
  d.recorder->add_fault(t_s, f.fault, m.robots[i].group);
}

}  // namespace

void schedule_joins(const Model& m, Data& d) {
  for (const ScheduledFault& f : m.faults) {
    if (f.fault.kind == scenario::FaultKind::join) leave_world(m, d, f.robot.index());
  }
}

namespace stages {

bool faults(const Model& m, Data& d, const StageContext&) {
  const double t_s = static_cast<double>(d.tick) * m.scenario.dt.control;
  while (d.next_fault < m.faults.size() && m.faults[d.next_fault].tick <= d.tick) {
    apply(m, d, m.faults[d.next_fault++], t_s);
  }
  // Real robots whose odometry has been silent for longer than their timeout (from t = 0 until
  // the first one) are lost: stopped where they were last seen, as by a `stop` fault, so that
  // the formation re-forms without them.
  for (std::size_t i = 0; i < m.robots.size(); ++i) {
    const RobotData& r = d.robots[i];
    if (!m.robots[i].is_hardware() || r.halted || !r.in_world) continue;
    if (t_s - r.measured_stamp_s <= m.robots[i].hardware_timeout_s) continue;
    ScheduledFault lost;
    lost.tick = d.tick;
    lost.fault.robot = m.robots[i].name;
    lost.fault.at = t_s;
    lost.fault.kind = scenario::FaultKind::lost;
    lost.robot = RobotId(i);
    apply(m, d, lost, t_s);
  }
  return true;
}

}  // namespace stages
}  // namespace fleetform::sim
