// Model::compile: the squads expanded into robots, the world, the fault schedule and the tick
// counts of a validated scenario, computed once.
#include "fleetform/sim/model.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "fleetform/common/rng.hpp"
#include "fleetform/formation/formation_config.hpp"
#include "fleetform/slam/sensors.hpp"

namespace fleetform::sim {
namespace {

reference::PathConfig shifted(reference::PathConfig path, const Vec2& offset) {
  for (Vec2& w : path.waypoints) w += offset;
  path.center += offset;
  return path;
}

/// One robot; its controller seed and disturbance phases come from the scenario seed and its
/// index (2 i and 2 i + 1), so they do not depend on how the fleet is stepped.
RobotModel make_robot(const scenario::RobotSpec& spec, Role role, int group, const Vec2& offset,
                      std::uint64_t seed, int index) {
  RobotModel r;
  r.name = spec.name;
  r.role = role;
  r.group = group;
  r.params = spec.params;
  r.start = model::RobotState{spec.start.x() + offset.x(), spec.start.y() + offset.y(),
                              spec.start.z(), 0.0, 0.0};
  r.kinematic = spec.control.kinematic;
  r.controller = spec.control.dynamic;
  r.nominal = spec.control.nominal;
  r.source = spec.control.source;
  r.command_timeout_s = spec.control.command_timeout;
  if (spec.path) r.path = shifted(*spec.path, offset);
  r.lidar = spec.lidar;
  r.hardware = spec.hardware;
  r.hardware_timeout_s = spec.hardware_timeout;
  if (spec.hardware_max_speed) r.hardware_max_speed_mps = *spec.hardware_max_speed;
  if (spec.hardware_max_turn_rate) r.hardware_max_turn_rate_radps = *spec.hardware_max_turn_rate;
  if (role != Role::virtual_leader) {
    r.controller_seed = Rng::derive_seed(seed, 2 * static_cast<std::uint64_t>(index));
    Rng phase_rng(Rng::derive_seed(seed, 2 * static_cast<std::uint64_t>(index) + 1));
    const double forward = phase_rng.uniform(0.0, 2.0 * kPi);
    r.phases = model::DisturbancePhases(forward, phase_rng.uniform(0.0, 2.0 * kPi));
  } else {
    r.params.body_radius = 0.0;  // a point: no body, control point = position
    r.params.lookahead = 0.0;
  }
  return r;
}

/// The leader of one squad: without a path it holds its start (its control point; a virtual
/// leader's position).
scenario::RobotSpec squad_leader_spec(const scenario::Scenario& sc, Role role, int squad) {
  scenario::RobotSpec spec = sc.leader->robot;
  if (!spec.path) {
    reference::PathConfig hold;
    hold.type = reference::PathType::hold;
    const model::RobotState start{spec.start.x(), spec.start.y(), spec.start.z(), 0.0, 0.0};
    hold.center = role == Role::virtual_leader ? Vec2(start.x, start.y)
                                               : model::control_point(start, spec.params.lookahead);
    spec.path = hold;
  }
  if (sc.squads.count > 1) spec.name.append("-").append(std::to_string(squad + 1));
  return spec;
}

void add_robots(const scenario::Scenario& sc, Model& m) {
  int index = 0;
  for (const scenario::RobotSpec& spec : sc.robots) {
    m.robots.push_back(make_robot(spec, Role::robot, -1, Vec2::Zero(), sc.seed, index++));
  }
  if (!sc.leader) return;
  const Role leader_role =
      sc.leader->type == scenario::LeaderType::virtual_point ? Role::virtual_leader : Role::leader;
  for (int squad = 0; squad < sc.squads.count; ++squad) {
    const int column = squad % sc.squads.columns;
    const int row = squad / sc.squads.columns;
    const Vec2 offset(column * sc.squads.offset.x(), row * sc.squads.offset.y());
    GroupModel group;
    group.leader = index;
    m.robots.push_back(make_robot(squad_leader_spec(sc, leader_role, squad), leader_role, squad,
                                  offset, sc.seed, index++));
    for (const scenario::RobotSpec& spec : sc.followers) {
      scenario::RobotSpec follower = spec;
      if (sc.squads.count > 1) follower.name.append("-").append(std::to_string(squad + 1));
      group.followers.push_back(index);
      m.robots.push_back(make_robot(follower, Role::follower, squad, offset, sc.seed, index++));
    }
    group.target_radius_m =
        formation::target_radius(sc.formation.spacing, static_cast<int>(group.followers.size()));
    m.groups.push_back(std::move(group));
  }
}

/// Robots with the same disturbance frequency share one slot of sines.
void add_disturbance_slots(Model& m) {
  for (RobotModel& r : m.robots) {
    m.max_lookahead_m = std::max(m.max_lookahead_m, r.params.lookahead);
    const model::DisturbanceParams& d = r.params.disturbance;
    if (!r.has_body() || d.amplitude == 0.0) continue;
    auto& f = m.disturbance_frequencies_hz;
    const auto same = std::find(f.begin(), f.end(), d.frequency);
    r.disturbance_slot = static_cast<int>(same - f.begin());
    if (same == f.end()) f.push_back(d.frequency);
  }
}

/// The listed landmarks, then with SLAM the generated ones (their own random stream).
void add_landmarks(const scenario::Scenario& sc, Model& m) {
  m.landmarks = sc.world.landmarks;
  if (!sc.leader || !sc.leader->slam.enabled) return;
  const scenario::LandmarkField& g = sc.world.generate_landmarks;
  if (g.count <= 0) return;
  Rng landmark_rng(Rng::derive_seed(sc.seed, 1u << 21));
  const std::vector<Vec2> generated =
      slam::generate_landmarks(g.count, g.min_corner, g.max_corner, g.min_separation, landmark_rng);
  if (static_cast<int>(generated.size()) < g.count) {
    throw std::runtime_error("world.generate_landmarks: only " + std::to_string(generated.size()) +
                             " of " + std::to_string(g.count) +
                             " landmarks fit the rectangle at that min_separation");
  }
  m.landmarks.insert(m.landmarks.end(), generated.begin(), generated.end());
}

/// The static geometry, and the lidars' scan layout and periods (as the SLAM sensor's).
void add_world(const scenario::Scenario& sc, Model& m) {
  m.world = scenario::build_world(sc.world, /*with_discs=*/true);
  const scenario::World& w = sc.world;
  if (!w.shapes.empty() || w.bounds || !w.map.empty()) {
    m.geometry = scenario::build_world(w, /*with_discs=*/false);
  }
  m.scan_offset.assign(1, 0);
  for (std::size_t i = 0; i < m.robots.size(); ++i) {
    RobotModel& r = m.robots[i];
    if (r.lidar && r.has_body()) {
      r.lidar_ticks =
          std::max<long long>(1, std::llround(1.0 / (r.lidar->rate_hz * sc.dt.control)));
      m.lidar_robots.push_back(static_cast<int>(i));
      for (int k = 0; k < r.lidar->beams; ++k) {
        m.scan_angles.push_back(world::beam_angle_rad(*r.lidar, k));
      }
    } else {
      r.lidar.reset();
    }
    m.scan_offset.push_back(m.scan_angles.size());
  }
}

/// The faults in time order (a stable sort: equal ticks keep the scenario's order).
void add_faults(const scenario::Scenario& sc, Model& m) {
  for (const scenario::Fault& f : sc.faults) {
    ScheduledFault s;
    s.fault = f;
    s.tick = static_cast<long long>(std::ceil(f.at / sc.dt.control - 1e-9));
    const std::optional<RobotId> robot = m.find_robot(f.robot);
    if (!robot) continue;  // validated: cannot happen
    s.robot = *robot;
    if (!f.successor.empty()) s.successor = m.find_robot(f.successor).value_or(RobotId());
    m.faults.push_back(s);
  }
  std::stable_sort(
      m.faults.begin(), m.faults.end(),
      [](const ScheduledFault& a, const ScheduledFault& b) { return a.tick < b.tick; });
}

}  // namespace

std::optional<RobotId> Model::find_robot(std::string_view name) const {
  for (std::size_t i = 0; i < robots.size(); ++i) {
    if (robots[i].name == name) return RobotId(i);
  }
  return std::nullopt;
}

std::shared_ptr<const Model> Model::compile(const scenario::Scenario& sc) {
  const std::vector<scenario::Diagnostic> problems = scenario::validate(sc);
  if (!problems.empty()) throw scenario::ScenarioError(problems);
  std::shared_ptr<Model> m(new Model());
  m->scenario = sc;
  add_robots(sc, *m);
  add_disturbance_slots(*m);
  m->obstacles = sc.world.obstacles;
  add_world(sc, *m);
  add_landmarks(sc, *m);
  add_faults(sc, *m);
  m->substeps = std::lround(sc.dt.control / sc.dt.physics);
  m->log_every = std::lround(sc.dt.log / sc.dt.control);
  m->total_ticks = std::llround(sc.duration / sc.dt.control);
  if (sc.leader && sc.leader->slam.enabled) {
    m->slam_leader = RobotId(static_cast<std::size_t>(m->groups.front().leader));
    m->ticks_per_scan =
        std::max<long long>(1, std::llround(1.0 / (sc.leader->slam.sensor.rate * sc.dt.control)));
  }
  return m;
}

}  // namespace fleetform::sim
