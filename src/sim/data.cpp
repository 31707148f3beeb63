// Data at t = 0 for a Model: the robots at their start, their controllers, the formations, the
// random streams, SLAM after its first scan, the radio channels and the metrics' sums.
#include "sim/data.hpp"

#include <algorithm>
#include <cmath>

#include "sim/metrics_recorder.hpp"
#include "sim/stages/stages.hpp"

namespace fleetform::sim {
namespace {

RobotData make_robot(const RobotModel& m) {
  RobotData r;
  r.role = m.role;
  r.state = m.start;
  r.estimate = r.state;
  r.controller_name = m.controller.type;
  if (m.path) r.path.emplace(*m.path);
  if (m.is_hardware()) {
    // A real robot: its own base tracks the command; no dynamic controller runs for it.
    r.controller_name = "hardware";
  } else if (m.has_body()) {
    control::ControllerModel model;
    model.wheel_radius = m.params.wheel_radius;
    model.half_track = m.params.half_track;
    model.lookahead = m.params.lookahead;
    model.nominal = m.nominal;
    r.controller = control::make_controller(m.controller, model, m.controller_seed);
    r.ideal_kinematic = r.controller->sets_velocity();
  } else {
    update_virtual_leader(r, 0.0);
  }
  return r;
}

/// The leader's filter from its exact start pose; the first scan at t = 0 so that the map starts
/// from the initial view.
void setup_slam(const Model& m, Data& d) {
  if (!m.slam_leader.valid()) return;
  const scenario::Scenario& sc = m.scenario;
  SlamRuntime& slam = d.slam;
  slam.observations.reserve(m.landmarks.size());
  slam.observed.assign(m.landmarks.size(), 0);
  slam.rng = Rng(Rng::derive_seed(sc.seed, 1u << 22));
  const std::size_t leader = m.slam_leader.index();
  const model::RobotState& s = d.robots[leader].state;
  slam.filter = std::make_unique<slam::EkfSlam>(sc.leader->slam, m.robots[leader].params.half_track,
                                                Vec3(s.x, s.y, s.theta));
  scan_landmarks(m, d);
}

/// The lidars' buffers and noise streams (stream 2^26 + i: apart from every other stream), and
/// the body index with cells of half the longest range (at least twice the largest body radius).
void setup_lidars(const Model& m, Data& d) {
  if (m.lidar_robots.empty()) return;
  const std::size_t n = m.robots.size();
  d.scans.assign(m.scan_angles.size(), 0.0);
  d.lidar_rngs.reserve(n);
  double range = 0.0, body = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    d.lidar_rngs.emplace_back(Rng::derive_seed(m.scenario.seed, (std::uint64_t{1} << 26) + i));
    if (m.robots[i].lidar) range = std::max(range, m.robots[i].lidar->range_m);
    body = std::max(body, m.robots[i].params.body_radius);
  }
  d.bodies = world::BodyIndex(std::max(0.5 * range, 2.0 * body));
  d.bodies.reserve(n);
  d.body_centres.resize(n);
  d.body_radii_m.resize(n);
}

void setup_communication(const Model& m, Data& d) {
  const scenario::Scenario& sc = m.scenario;
  if (sc.communication.ideal()) return;
  for (std::size_t g = 0; g < d.groups.size(); ++g) {
    d.channels.emplace_back(
        sc.communication,
        Rng::derive_seed(sc.seed + sc.communication.seed_offset, (std::uint64_t{1} << 25) + g),
        sc.dt.control);
  }
  d.message_events.reserve(d.channels.size());
}

}  // namespace

Data::Data(const Model& m) {
  const scenario::Scenario& sc = m.scenario;
  const std::size_t n = m.robots.size();
  robots.reserve(n);
  for (const RobotModel& r : m.robots) robots.push_back(make_robot(r));
  for (const GroupModel& g : m.groups) {
    groups.push_back(
        {g.leader, g.followers, g.target_radius_m, g.target_radius_m, sc.formation.spacing});
  }
  body_radii.resize(n);
  pair_repulsive.resize(n);
  for (std::size_t i = 0; i < n; ++i) refresh_membership(m, *this, i);
  control_points.resize(n);
  axles.resize(n);
  failed.assign(n, 0);
  torque_sq.assign(n, 0.0);
  torque_tally.assign(n, 0);
  if (sc.formation.sensing_noise > 0.0) {
    noise_rngs.reserve(n);
    for (std::size_t i = 0; i < n; ++i) {
      noise_rngs.emplace_back(Rng::derive_seed(sc.seed, (std::uint64_t{1} << 24) + i));
    }
  }
  grid.set_cell_size(sc.formation.sensing_range);
  grid.reserve(n);
  group_fields.resize(groups.size());
  trig.resize(m.disturbance_frequencies_hz.size() * static_cast<std::size_t>(m.substeps));
  setup_slam(m, *this);
  setup_lidars(m, *this);
  setup_navigation(m, *this);
  setup_formation_adapt(m, *this);
  for (std::size_t g = 0; g < groups.size(); ++g) assign_group_slots(m, *this, g);
  recorder = std::make_unique<MetricsRecorder>(m, *this);
  setup_communication(m, *this);
  // Every scheduled fault and every real robot's loss may fall on one tick.
  fault_events.reserve(m.faults.size() + static_cast<std::size_t>(std::count_if(
                                             m.robots.begin(), m.robots.end(),
                                             [](const RobotModel& r) { return r.is_hardware(); })));
}

Data::~Data() = default;
Data::Data(Data&&) noexcept = default;
Data& Data::operator=(Data&&) noexcept = default;

void refresh_membership(const Model& m, Data& d, std::size_t i) {
  const RobotData& r = d.robots[i];
  // A stopped robot is a fixed disc of halted_bodies (the faults stage says why), one out of the
  // world is nowhere: neither is a moving neighbour of the field any more.
  const bool moving_body = m.robots[i].has_body() && r.in_world && !r.halted;
  d.body_radii[i] = moving_body ? m.robots[i].params.body_radius : 0.0;
  d.pair_repulsive[i] = moving_body && r.role == Role::follower ? 1 : 0;
}

void update_virtual_leader(RobotData& leader, double t_s) {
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

void assign_group_slots(const Model& m, Data& d, std::size_t g) {
  const formation::FormationConfig& config = m.scenario.formation;
  if (!config.fixed_orientation) return;
  const GroupData& group = d.groups[g];
  std::vector<Vec2> points;
  for (int f : group.followers) points.push_back(control_point(m, d, static_cast<std::size_t>(f)));
  std::vector<int> slots(points.size());
  formation::assign_slots(points, control_point(m, d, static_cast<std::size_t>(group.leader)),
                          group.target_radius_m, config.orientation, slots);
  for (std::size_t k = 0; k < group.followers.size(); ++k) {
    d.robots[static_cast<std::size_t>(group.followers[k])].slot = slots[k];
  }
}

}  // namespace fleetform::sim
