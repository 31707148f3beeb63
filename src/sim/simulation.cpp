// The simulation engine: it only wires the stages of docs/design.md §1 together, in memory.
#include "fleetform/sim/simulation.hpp"

#include <tbb/blocked_range.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <stdexcept>

#include "fleet.hpp"
#include "fleetform/formation/communication.hpp"
#include "fleetform/formation/fields.hpp"
#include "fleetform/formation/formation_config.hpp"
#include "fleetform/formation/neighbor_grid.hpp"
#include "fleetform/model/plant.hpp"
#include "fleetform/model/plant_batch.hpp"
#include "fleetform/slam/ekf_slam.hpp"
#include "fleetform/slam/sensors.hpp"
#include "metrics_recorder.hpp"

namespace fleetform::sim {
namespace {

/// Time constant of the filter that turns the follower's field velocity into p_d'' (s). The field
/// has no analytic time derivative (it depends on every neighbour's motion), so p_d'' is a
/// first-order filtered difference -- never a raw one (docs/design.md §4).
constexpr double kAccelerationFilter_s = 0.05;

/// Speeds beyond this are treated as divergence (m/s, rad/s): no robot of this kind moves so.
constexpr double kAbsurdSpeed = 1e6;

bool finite(const Vec2& v) {
  return std::isfinite(v.x()) && std::isfinite(v.y());
}

struct SlamRuntime {
  slam::SlamConfig config;
  std::unique_ptr<slam::EkfSlam> filter;
  std::vector<Vec2> landmarks;
  std::vector<slam::LandmarkObservation> observations;
  Rng rng{1};
  int leader = -1;
  long long ticks_per_scan = 1;
  slam::OdometryReading last_odometry;
  std::vector<std::uint8_t> observed;  // per true landmark: seen at least once
  int observed_count = 0;
};

/// What the followers of one group read of it, built once per tick (docs/design.md §4).
struct GroupField {
  Vec2 broadcast_point = Vec2::Zero();     // the leader's own estimate of its control point
  Vec2 broadcast_velocity = Vec2::Zero();  // ... and of its velocity
  Vec2 true_centre = Vec2::Zero();         // its true control point (relative sensing)
};

// Robots per parallel task (at least): a task should cost tens of microseconds, so that the
// scheduling (about a microsecond per task) stays small next to it. The physics goes by blocks of
// model::kPlantLanes consecutive robots (the batches of the batched plant).
constexpr std::size_t kPrepareGrain = 256;      // estimate copy, paths, control points
constexpr std::size_t kControlGrain = 16;       // field + controller: about 1 us per robot
constexpr std::size_t kPhysicsBlockSteps = 32;  // block sub-steps (RK4 step: 0.05-0.2 us)

/// The divergence test of the state after the physics.
bool state_failed(const model::RobotState& s) {
  return !model::is_finite(s) || std::abs(s.v) > kAbsurdSpeed || std::abs(s.omega) > kAbsurdSpeed;
}

}  // namespace

struct Simulation::Impl {
  scenario::Scenario sc;
  SimulationOptions options;
  std::unique_ptr<tbb::task_arena> arena;  // null when serial
  Fleet fleet;
  // Sensing noise of the followers: one stream per robot (index = robot), so that the draws do
  // not depend on the order in which robots are computed. Empty without noise.
  std::vector<Rng> noise_rngs;
  SlamRuntime slam;
  std::vector<Vec2> control_points, axles;
  std::vector<double> body_radii;
  std::vector<std::uint8_t> pair_repulsive;
  std::vector<formation::CircleObstacle> obstacles;
  std::vector<formation::CircleObstacle> halted_bodies;  // robots stopped by a fault
  double max_lookahead = 0.0;
  formation::NeighborGrid grid;
  std::vector<GroupField> group_fields;
  // The leader's broadcast over the radio, one channel per group; empty when the radio is ideal.
  std::vector<formation::BroadcastChannel> channels;
  // Faults in time order: the control tick they take effect at, the robot, a successor (-1).
  struct ScheduledFault {
    long long tick = 0;
    scenario::Fault fault;
    int robot = -1;
    int successor = -1;
  };
  std::vector<ScheduledFault> faults;
  std::size_t next_fault = 0;
  // Events of the current tick (fault_events(), message_events()); reserved for the most a tick
  // can hold, so recording them does not allocate.
  std::vector<FaultEvent> fault_events;
  std::vector<MessageEvent> message_events;
  // Per robot: set by the parallel stages when the robot's state or command is not finite; read
  // in robot order, so the first divergence reported is the lowest index's.
  std::vector<std::uint8_t> failed;
  // Disturbance: robots with the same frequency share the sines of its phase (index -1: no
  // disturbance); trig[slot * substeps + s] for sub-step s of the current tick.
  std::vector<double> frequencies;
  std::vector<int> frequency_slot;
  std::vector<model::DisturbanceTrig> trig;
  double slam_v_sum = 0.0, slam_w_sum = 0.0;  // the SLAM leader's sums over the sub-steps
  long long substeps = 1;
  long long log_every = 1;
  long long total_ticks = 0;
  std::unique_ptr<MetricsRecorder> recorder;

  // Progress of the run.
  long long tick = 0;
  bool started = false;
  Status status = Status::running;
  std::string stop_reason;
  double wall_time_s = 0.0;
  std::vector<Observer*> observers;
  std::atomic<bool> stop_requested{false};
  std::mutex stop_mutex;
  std::string requested_reason;

  // robots(): refreshed lazily when the state changed since the last call.
  mutable std::vector<RobotView> views;
  mutable long long views_version = -1;
  long long version = 0;

  Impl(scenario::Scenario scenario, SimulationOptions opts)
      : sc(std::move(scenario)), options(opts), fleet(build_fleet(sc)) {
    // More threads than the cores oneTBB may use would only be refused (with a warning on
    // stderr): the count is capped there.
    const int cores = std::max(1, tbb::info::default_concurrency());
    options.threads = options.threads == 0 ? cores : std::min(options.threads, cores);
    if (options.threads > 1) arena = std::make_unique<tbb::task_arena>(options.threads);
    const std::size_t n = fleet.robots.size();
    control_points.resize(n);
    axles.resize(n);
    body_radii.resize(n);
    pair_repulsive.resize(n);
    failed.assign(n, 0);
    obstacles = sc.world.obstacles;
    if (sc.formation.sensing_noise > 0.0) {
      noise_rngs.reserve(n);
      for (std::size_t i = 0; i < n; ++i) {
        noise_rngs.emplace_back(Rng::derive_seed(sc.seed, (std::uint64_t{1} << 24) + i));
      }
    }
    frequency_slot.assign(n, -1);
    for (std::size_t i = 0; i < n; ++i) {
      const RobotRuntime& r = fleet.robots[i];
      body_radii[i] = r.body_radius_m();
      pair_repulsive[i] = r.role == Role::follower ? 1 : 0;
      max_lookahead = std::max(max_lookahead, r.params.lookahead);
      const model::DisturbanceParams& d = r.params.disturbance;
      if (!r.has_body() || d.amplitude == 0.0) continue;
      const auto same = std::find(frequencies.begin(), frequencies.end(), d.frequency);
      frequency_slot[i] = static_cast<int>(same - frequencies.begin());
      if (same == frequencies.end()) frequencies.push_back(d.frequency);
    }
    grid.set_cell_size(sc.formation.sensing_range);
    grid.reserve(n);
    group_fields.resize(fleet.groups.size());
    substeps = std::lround(sc.dt.control / sc.dt.physics);
    trig.resize(frequencies.size() * static_cast<std::size_t>(substeps));
    log_every = std::lround(sc.dt.log / sc.dt.control);
    total_ticks = std::llround(sc.duration / sc.dt.control);
    setup_slam();
    setup_slots();
    recorder = std::make_unique<MetricsRecorder>(sc, fleet);
    setup_communication();
    setup_faults();
    views.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const RobotRuntime& r = fleet.robots[i];
      RobotView& v = views[i];
      v.name = r.name;
      v.role = r.role;
      v.group = r.group;
      v.controller = r.has_body() ? r.controller_name : "none";
      v.body_radius_m = r.body_radius_m();
      v.lookahead_m = r.params.lookahead;
    }
    control_stage(0.0);  // a divergence here leaves status = diverged
  }

  double t() const { return tick * sc.dt.control; }

  void setup_communication() {
    if (sc.communication.ideal()) return;
    for (std::size_t g = 0; g < fleet.groups.size(); ++g) {
      channels.emplace_back(
          sc.communication,
          Rng::derive_seed(sc.seed + sc.communication.seed_offset, (std::uint64_t{1} << 25) + g),
          sc.dt.control);
    }
    message_events.reserve(channels.size());
  }

  int robot_index(const std::string& name) const {
    for (std::size_t i = 0; i < fleet.robots.size(); ++i) {
      if (fleet.robots[i].name == name) return static_cast<int>(i);
    }
    return -1;
  }

  /// The faults of the scenario in time order; robots that join later leave the world first.
  void setup_faults() {
    for (const scenario::Fault& f : sc.faults) {
      ScheduledFault s;
      s.fault = f;
      s.tick = static_cast<long long>(std::ceil(f.at / sc.dt.control - 1e-9));
      s.robot = robot_index(f.robot);
      s.successor = f.successor.empty() ? -1 : robot_index(f.successor);
      if (s.robot < 0) continue;  // validated: cannot happen
      faults.push_back(s);
    }
    fault_events.reserve(faults.size());
    std::stable_sort(
        faults.begin(), faults.end(),
        [](const ScheduledFault& a, const ScheduledFault& b) { return a.tick < b.tick; });
    for (const ScheduledFault& s : faults) {
      if (s.fault.kind == scenario::FaultKind::join) leave_world(s.robot);
    }
  }

  /// The polygon in force for group g: n followers, spacing L (paper eq. 13).
  void reform(std::size_t g) {
    Group& group = fleet.groups[g];
    group.target_radius_m = formation::target_radius(
        sc.formation.spacing, std::max<int>(2, static_cast<int>(group.followers.size())));
    recorder->set_target_radius(g, group.target_radius_m);
    assign_group_slots(group);
  }

  void leave_group(int i) {
    RobotRuntime& r = fleet.robots[i];
    if (r.group < 0) return;
    auto& followers = fleet.groups[r.group].followers;
    const auto it = std::find(followers.begin(), followers.end(), i);
    if (it == followers.end()) return;
    followers.erase(it);
    reform(static_cast<std::size_t>(r.group));
  }

  void halt(int i) {
    RobotRuntime& r = fleet.robots[i];
    r.halted = true;
    r.halt_state = r.state;
    r.halt_state.v = r.halt_state.omega = 0.0;
    r.state = r.halt_state;
    r.torques = Vec2::Zero();
    r.velocity_command = Vec2::Zero();
    leave_group(i);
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
  /// the stopped body for 18 s). Its robot-robot body term is dropped, since the obstacle's body
  /// term has the same reach r_o + r_i + body_margin.
  void become_obstacle(int i) {
    const RobotRuntime& r = fleet.robots[i];
    if (!r.has_body()) return;
    halted_bodies.push_back({Vec2(r.state.x, r.state.y), r.params.body_radius});
    body_radii[i] = 0.0;
    pair_repulsive[i] = 0;
  }

  /// Removed, or not joined yet: no body, no neighbour, no contact; its last pose is kept.
  void leave_world(int i) {
    halt(i);
    fleet.robots[i].active = false;
    body_radii[i] = 0.0;
    pair_repulsive[i] = 0;
  }

  void join(int i) {
    RobotRuntime& r = fleet.robots[i];
    r.active = true;
    r.halted = false;
    body_radii[i] = r.params.body_radius;
    pair_repulsive[i] = 1;
    auto& followers = fleet.groups[r.group].followers;
    followers.insert(std::upper_bound(followers.begin(), followers.end(), i), i);
    reform(static_cast<std::size_t>(r.group));
  }

  /// A follower takes over its fallen leader's path; the others re-form around it.
  void promote(int successor, int old_leader) {
    RobotRuntime& s = fleet.robots[successor];
    const RobotRuntime& old = fleet.robots[old_leader];
    leave_group(successor);
    Group& group = fleet.groups[s.group];
    group.leader = successor;
    s.role = Role::leader;
    pair_repulsive[successor] = 0;
    if (old.path) {
      // The same path, shifted so that it passes through the successor's control point now:
      // the successor drives parallel to the route and never through the fallen leader.
      const Vec2 offset = s.control_point() - old.reference.point;
      reference::PathConfig shifted = old.path->config();
      for (Vec2& w : shifted.waypoints) w += offset;
      shifted.center += offset;
      s.path.emplace(shifted);
    }
    reform(static_cast<std::size_t>(s.group));
  }

  /// Faults due at this tick, in time order (serial: they change the groups).
  void apply_faults(double t_s) {
    while (next_fault < faults.size() && faults[next_fault].tick <= tick) {
      const ScheduledFault& f = faults[next_fault++];
      const bool leader = fleet.robots[f.robot].role == Role::leader ||
                          fleet.robots[f.robot].role == Role::virtual_leader;
      switch (f.fault.kind) {
        case scenario::FaultKind::stop:
          halt(f.robot);
          become_obstacle(f.robot);
          break;
        case scenario::FaultKind::remove:
          leave_world(f.robot);
          break;
        case scenario::FaultKind::join:
          join(f.robot);
          break;
      }
      const bool promoted = leader && f.successor >= 0;
      if (promoted) promote(f.successor, f.robot);
      fault_events.push_back({t_s, f.robot, f.fault.kind, promoted ? f.successor : -1});
      recorder->add_fault(t_s, f.fault, fleet.robots[f.robot].group);
      ++version;
    }
  }

  void diverge(double t_s, const RobotRuntime& r, const char* what) {
    status = Status::diverged;
    stop_reason = "simulation diverged at t = " + std::to_string(t_s) + " s: robot '" + r.name +
                  "' " + what + " (controller " + r.controller_name + ")";
  }

  void setup_slam() {
    if (!sc.leader || !sc.leader->slam.enabled) return;
    slam.config = sc.leader->slam;
    slam.landmarks = sc.world.landmarks;
    const scenario::LandmarkField& g = sc.world.generate_landmarks;
    if (g.count > 0) {
      Rng landmark_rng(Rng::derive_seed(sc.seed, 1u << 21));
      const std::vector<Vec2> generated = slam::generate_landmarks(
          g.count, g.min_corner, g.max_corner, g.min_separation, landmark_rng);
      if (static_cast<int>(generated.size()) < g.count) {
        throw std::runtime_error(
            "world.generate_landmarks: only " + std::to_string(generated.size()) + " of " +
            std::to_string(g.count) + " landmarks fit the rectangle at that min_separation");
      }
      slam.landmarks.insert(slam.landmarks.end(), generated.begin(), generated.end());
    }
    slam.observations.reserve(slam.landmarks.size());
    slam.observed.assign(slam.landmarks.size(), 0);
    slam.rng = Rng(Rng::derive_seed(sc.seed, 1u << 22));
    slam.leader = fleet.groups.front().leader;  // squads share one SLAM leader: the first
    const RobotRuntime& leader = fleet.robots[slam.leader];
    slam.filter =
        std::make_unique<slam::EkfSlam>(slam.config, leader.params.half_track,
                                        Vec3(leader.state.x, leader.state.y, leader.state.theta));
    slam.ticks_per_scan =
        std::max<long long>(1, std::llround(1.0 / (slam.config.sensor.rate * sc.dt.control)));
    // First scan at t = 0 so the map starts from the initial view.
    scan();
  }

  void setup_slots() {
    for (const Group& g : fleet.groups) assign_group_slots(g);
  }

  /// fixed_orientation mode: the slots 0..n-1 of the polygon in force, assigned by angle (the
  /// cyclic shift with the least squared travel, so no paths cross; formation::assign_slots). Also
  /// after a fault: the slot numbers of n followers mean nothing for n - 1 (slot n - 1 would
  /// coincide with slot 0). Ring mode has no slots: the followers spread by pair repulsion.
  void assign_group_slots(const Group& g) {
    if (!sc.formation.fixed_orientation) return;
    std::vector<Vec2> points;
    for (int f : g.followers) points.push_back(fleet.robots[f].control_point());
    std::vector<int> slots(points.size());
    const RobotRuntime& leader = fleet.robots[g.leader];
    formation::assign_slots(points, leader.control_point(), g.target_radius_m,
                            sc.formation.orientation, slots);
    for (std::size_t k = 0; k < g.followers.size(); ++k)
      fleet.robots[g.followers[k]].slot = slots[k];
  }

  std::optional<SlamView> slam_view() const {
    if (!slam.filter) return std::nullopt;
    return SlamView{slam.filter.get(), &fleet.robots[slam.leader], slam.landmarks,
                    slam.observed_count};
  }

  /// Runs f(begin, end) over [0, count): in parallel chunks of at least `grain` in the arena,
  /// or at once on this thread when serial or when there is too little work to share.
  /// The grain of a stage: its own, or the one of the options.
  std::size_t grain_or(std::size_t stage_grain) const {
    return options.grain > 0 ? static_cast<std::size_t>(options.grain) : stage_grain;
  }

  template <class F>
  void for_ranges(std::size_t count, std::size_t grain, F&& f) const {
    if (!arena || count <= grain) {
      if (count > 0) f(std::size_t{0}, count);
      return;
    }
    arena->execute([&] {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, count, grain),
                        [&](const tbb::blocked_range<std::size_t>& r) { f(r.begin(), r.end()); });
    });
  }

  /// The lowest robot index flagged in `failed`, or -1.
  int first_failed() const {
    const auto it = std::find(failed.begin(), failed.end(), std::uint8_t{1});
    return it == failed.end() ? -1 : static_cast<int>(it - failed.begin());
  }

  /// Sense + estimate + reference + track + actuate at time t. False if the run must stop.
  bool control_stage(double t_s) {
    fault_events.clear();
    message_events.clear();
    if (next_fault < faults.size()) apply_faults(t_s);
    // Per robot: the estimate of every robot that knows its own pose (the SLAM leader's comes
    // from its filter), the virtual leaders' and path references, the points the field reads.
    for_ranges(fleet.robots.size(), grain_or(kPrepareGrain),
               [&](std::size_t begin, std::size_t end) {
                 for (std::size_t i = begin; i < end; ++i) {
                   RobotRuntime& r = fleet.robots[i];
                   if (r.halted) r.state = r.halt_state;  // halts where it is
                   if (static_cast<int>(i) != slam.leader) r.estimate = r.state;
                   if (r.role == Role::virtual_leader) {
                     update_virtual_leader(r, t_s);
                   } else if (r.path) {
                     r.reference = r.path->sample(t_s);  // leaders, standalone robots
                   }
                   control_points[i] = r.control_point();
                   axles[i] = Vec2(r.state.x, r.state.y);
                 }
               });
    // Shared inputs of the followers, built once and then only read.
    if (!fleet.groups.empty()) {
      grid.build(control_points);
      for (std::size_t g = 0; g < fleet.groups.size(); ++g) {
        const RobotRuntime& leader = fleet.robots[fleet.groups[g].leader];
        GroupField& field = group_fields[g];
        // Broadcast: the leader's own estimate of its control point and of its velocity.
        if (leader.role == Role::virtual_leader) {
          field.broadcast_point = leader.reference.point;
          field.broadcast_velocity = leader.reference.point_velocity;
        } else {
          field.broadcast_point = model::control_point(leader.estimate, leader.params.lookahead);
          field.broadcast_velocity =
              model::control_point_velocity(leader.estimate, leader.params.lookahead);
        }
        field.true_centre = control_points[fleet.groups[g].leader];
        if (!channels.empty()) {  // the followers hear the leader over an imperfect radio
          const formation::OfferResult sent =
              channels[g].offer(t_s, field.broadcast_point, field.broadcast_velocity);
          if (sent != formation::OfferResult::not_sent) record_message(g, t_s, sent);
          const formation::LeaderBelief belief = channels[g].belief(t_s);
          field.broadcast_point = belief.point;
          field.broadcast_velocity = belief.velocity;
        }
      }
    }
    // Reference (followers) + track + actuate, every robot on its own.
    for_ranges(fleet.robots.size(), grain_or(kControlGrain),
               [&](std::size_t begin, std::size_t end) {
                 for (std::size_t i = begin; i < end; ++i) {
                   RobotRuntime& r = fleet.robots[i];
                   failed[i] = 0;
                   if (r.halted) continue;  // no reference, no torque
                   if (r.role == Role::follower) follower_reference(r, static_cast<int>(i));
                   if (r.has_body()) failed[i] = track_and_actuate(r, t_s) ? 0 : 1;
                 }
               });
    const int bad = first_failed();
    if (bad >= 0) {
      diverge(t_s, fleet.robots[bad], "produced a non-finite command");
      return false;
    }
    return true;
  }

  /// One message_events() entry for a message group g's leader sent at t_s.
  void record_message(std::size_t g, double t_s, formation::OfferResult sent) {
    MessageEvent m;
    m.sent_s = t_s;
    m.group = static_cast<int>(g);
    m.leader = fleet.groups[g].leader;
    if (sent == formation::OfferResult::lost) {
      m.status = MessageStatus::lost;
    } else {
      m.arrival_s = t_s + channels[g].latency_s();
    }
    message_events.push_back(m);
  }

  /// Kinematic law + dynamic controller + saturation of one robot. False if not finite.
  bool track_and_actuate(RobotRuntime& r, double t_s) {
    const control::KinematicCommand command =
        control::kinematic_command(r.kinematic, r.params.lookahead, r.estimate, r.reference);
    control::ControlInput input;
    input.t_s = t_s;
    input.dt_s = sc.dt.control;
    input.state = r.estimate;
    input.command = command;
    input.reference = r.reference;
    const control::ControlOutput out = r.controller->compute(input);
    if (r.ideal_kinematic) {
      r.velocity_command = out.velocity;
      r.torques = Vec2::Zero();
    } else {
      r.torques = model::saturate_torques(out.wheel_torques, r.params.max_wheel_torque);
    }
    return finite(r.torques) && finite(r.velocity_command) && finite(command.velocity);
  }

  /// Reference stage of follower f: potential field + leader feed-forward (docs/design.md §4).
  /// Reads the shared inputs of the tick (grid, control points, axles, group fields) only.
  void follower_reference(RobotRuntime& r, int f) {
    const double dt = sc.dt.control;
    const Group& g = fleet.groups[static_cast<std::size_t>(r.group)];
    const GroupField& field = group_fields[static_cast<std::size_t>(r.group)];
    formation::FieldContext ctx;
    ctx.config = &sc.formation;
    ctx.target_radius_m = g.target_radius_m;
    ctx.group_size = static_cast<int>(g.followers.size());
    ctx.centre_velocity = field.broadcast_velocity;
    ctx.control_points = control_points;
    ctx.axles = axles;
    ctx.body_radii_m = body_radii;
    ctx.pair_repulsive = pair_repulsive;
    ctx.grid = &grid;
    ctx.obstacles = obstacles;
    ctx.halted_bodies = halted_bodies;
    ctx.max_lookahead_m = max_lookahead;
    Rng* noise = noise_rngs.empty() ? nullptr : &noise_rngs[static_cast<std::size_t>(f)];
    const Vec2 own = control_points[f];
    // Relative sensing of the leader when it is within S_r, else its broadcast.
    const bool sees_leader = (field.true_centre - own).norm() <= sc.formation.sensing_range;
    ctx.centre = sees_leader ? field.true_centre : field.broadcast_point;
    const bool virtual_mode =
        sc.formation.reference_mode == formation::ReferenceMode::virtual_point;
    if (virtual_mode && !r.reference_started) r.virtual_point = own;
    const Vec2 eval = virtual_mode ? r.virtual_point : own;
    const Vec2 velocity = formation::desired_point_velocity(ctx, f, eval, axles[f], r.slot, noise);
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

  /// RK4 over the physics sub-steps with the torques held (docs/design.md §2), every robot on
  /// its own; flags the robots whose new state diverged.
  void physics(double t_s) {
    const double h = sc.dt.physics;
    const std::size_t n = fleet.robots.size();
    const auto steps = static_cast<std::size_t>(substeps);
    // The disturbance's sines of every frequency at every sub-step, shared by the robots.
    for_ranges(frequencies.size(), std::max<std::size_t>(1, 256 / steps),
               [&](std::size_t begin, std::size_t end) {
                 for (std::size_t f = begin; f < end; ++f) {
                   for (std::size_t s = 0; s < steps; ++s) {
                     trig[f * steps + s] = model::disturbance_trig(
                         frequencies[f], t_s + static_cast<double>(s) * h, h);
                   }
                 }
               });
    const std::size_t lanes = model::kPlantLanes;
    const std::size_t blocks = (n + lanes - 1) / lanes;
    const std::size_t grain = options.grain > 0
                                  ? (static_cast<std::size_t>(options.grain) + lanes - 1) / lanes
                                  : std::max<std::size_t>(1, kPhysicsBlockSteps / steps);
    for_ranges(blocks, grain, [&](std::size_t begin, std::size_t end) {
      for (std::size_t b = begin; b < end; ++b) {
        const std::size_t first = b * lanes, last = std::min(n, first + lanes);
        if (options.batched_plant) {
          physics_batched(t_s, first, last);
        } else {
          for (std::size_t i = first; i < last; ++i) physics_scalar(t_s, i);
        }
        for (std::size_t i = first; i < last; ++i) failed[i] = state_failed(fleet.robots[i].state);
      }
    });
    if (slam.leader >= 0) {
      // Encoder increments over the control period give the mean body velocities.
      const RobotRuntime& leader = fleet.robots[slam.leader];
      slam.last_odometry = slam::measure_odometry(slam_v_sum / substeps, slam_w_sum / substeps,
                                                  leader.params.half_track, slam.config, slam.rng);
    }
  }

  const model::DisturbanceTrig* trig_of(std::size_t i) const {
    const int slot = frequency_slot[i];
    return slot < 0 ? nullptr : &trig[static_cast<std::size_t>(slot * substeps)];
  }

  /// One robot's sub-steps: the idealised robot's exact arc or the plant's RK4 (model::rk4_step,
  /// with the shared disturbance sines: the same bits).
  void physics_scalar(double t_s, std::size_t i) {
    RobotRuntime& r = fleet.robots[i];
    if (!r.has_body()) return;
    const double h = sc.dt.physics;
    double v_sum = 0.0, w_sum = 0.0;
    if (r.ideal_kinematic) {
      // The idealised robot: v = v_c instantly, pose integrated exactly along the arc.
      r.state.v = r.velocity_command.x();
      r.state.omega = r.velocity_command.y();
    }
    const model::DisturbanceTrig* trig_i = trig_of(i);
    static const model::DisturbanceTrig kNoTrig;
    for (long long s = 0; s < substeps; ++s) {
      const double ts = t_s + s * h;
      if (r.ideal_kinematic) {
        const double dtheta = r.state.omega * h;
        const double mid = r.state.theta + 0.5 * dtheta;
        const double chord = std::abs(dtheta) > 1e-12 ? 2.0 * std::sin(0.5 * dtheta) / dtheta : 1.0;
        r.state.x += r.state.v * h * chord * std::cos(mid);
        r.state.y += r.state.v * h * chord * std::sin(mid);
        r.state.theta += dtheta;
      } else {
        r.state = model::rk4_step(r.params, r.phases, r.state, r.torques, ts, h,
                                  trig_i ? trig_i[s] : kNoTrig);
      }
      v_sum += r.state.v;
      w_sum += r.state.omega;
    }
    if (static_cast<int>(i) == slam.leader) {
      slam_v_sum = v_sum;
      slam_w_sum = w_sum;
    }
  }

  /// Robots [first, last) (at most kPlantLanes): the plants in one PlantBatch, the idealised
  /// robots as in physics_scalar.
  void physics_batched(double t_s, std::size_t first, std::size_t last) {
    model::PlantBatch batch;
    int lane_of[model::kPlantLanes];
    int lanes = 0;
    for (std::size_t i = first; i < last; ++i) {
      RobotRuntime& r = fleet.robots[i];
      lane_of[i - first] = -1;
      if (!r.has_body()) continue;
      if (r.ideal_kinematic) {
        physics_scalar(t_s, i);
        continue;
      }
      lane_of[i - first] = lanes;
      batch.set_lane(lanes++, r.params, r.phases, r.state, r.torques, trig_of(i));
    }
    if (lanes == 0) return;
    model::rk4_substeps(batch, t_s, sc.dt.physics, static_cast<int>(substeps));
    for (std::size_t i = first; i < last; ++i) {
      const int lane = lane_of[i - first];
      if (lane < 0) continue;
      fleet.robots[i].state = batch.state(lane);
      if (static_cast<int>(i) == slam.leader) {
        slam_v_sum = batch.v_sum[lane];
        slam_w_sum = batch.omega_sum[lane];
      }
    }
  }

  bool check_finite(double t_s) {
    const int bad = first_failed();
    if (bad >= 0) {
      diverge(t_s, fleet.robots[bad], "state is not finite");
      return false;
    }
    return true;
  }

  void scan() {
    const RobotRuntime& leader = fleet.robots[slam.leader];
    slam::sense_landmarks(Vec3(leader.state.x, leader.state.y, leader.state.theta), slam.landmarks,
                          slam.config.sensor, slam.rng, slam.observations);
    for (const slam::LandmarkObservation& o : slam.observations) {
      if (o.true_id >= 0 && !slam.observed[o.true_id]) {
        slam.observed[o.true_id] = 1;
        ++slam.observed_count;
      }
    }
    slam.filter->update(slam.observations);
  }

  /// Estimate stage after the physics: the SLAM leader predicts with its odometry and fuses a
  /// scan when one is due (serial: one filter); every other robot knows its own pose, which
  /// control_stage copies in parallel (docs/design.md §1).
  void estimate(long long next_tick) {
    if (slam.leader < 0) return;
    RobotRuntime& r = fleet.robots[slam.leader];
    slam.filter->predict(slam.last_odometry, sc.dt.control);
    // During a sensor outage the filter only predicts: its covariance grows until the landmarks
    // are seen again.
    if (next_tick % slam.ticks_per_scan == 0 &&
        !slam.config.sensor.in_outage(next_tick * sc.dt.control)) {
      scan();
    }
    const Vec3 pose = slam.filter->pose();
    r.estimate = model::RobotState{pose.x(), pose.y(), pose.z(), slam.last_odometry.v,
                                   slam.last_odometry.omega};
  }

  void record_log(const Simulation& self) {
    recorder->log(t(), fleet, slam_view());
    for (Observer* o : observers) o->on_log(self);
  }

  /// First advance: observers see the start, then t = 0 is recorded (or, if the commands at
  /// t = 0 already diverged, the end).
  void begin(const Simulation& self) {
    started = true;
    for (Observer* o : observers) o->on_start(self);
    if (status == Status::running) {
      record_log(self);
    } else {
      for (Observer* o : observers) o->on_finish(self, status);
    }
  }
};

Simulation::Simulation(scenario::Scenario scenario, SimulationOptions options) {
  if (options.threads < 0) {
    throw std::invalid_argument("Simulation: options.threads must be >= 0 (0 = every core), got " +
                                std::to_string(options.threads));
  }
  if (options.grain < 0) {
    throw std::invalid_argument("Simulation: options.grain must be >= 0 (0 = automatic), got " +
                                std::to_string(options.grain));
  }
  const std::vector<scenario::Diagnostic> problems = scenario::validate(scenario);
  if (!problems.empty()) throw scenario::ScenarioError(problems);
  impl_ = std::make_unique<Impl>(std::move(scenario), options);
}

Simulation::~Simulation() = default;
Simulation::Simulation(Simulation&&) noexcept = default;
Simulation& Simulation::operator=(Simulation&&) noexcept = default;

Status Simulation::step() {
  Impl& s = *impl_;
  if (!s.started) s.begin(*this);
  if (s.status != Status::running) return s.status;
  if (s.stop_requested.load(std::memory_order_relaxed)) {
    std::lock_guard<std::mutex> lock(s.stop_mutex);
    s.status = Status::stopped;
    s.stop_reason = s.requested_reason;
    for (Observer* o : s.observers) o->on_finish(*this, s.status);
    return s.status;
  }
  if (s.tick >= s.total_ticks) {  // a zero-length run
    s.status = Status::finished;
    for (Observer* o : s.observers) o->on_finish(*this, s.status);
    return s.status;
  }
  const auto wall_start = std::chrono::steady_clock::now();
  const double t = s.t();
  s.recorder->control_tick(s.fleet);
  s.physics(t);
  ++s.version;
  const double t_next = t + s.sc.dt.control;
  bool ok = s.check_finite(t_next);
  if (ok) {
    s.estimate(s.tick + 1);
    ++s.tick;
    ok = s.control_stage(s.t());
  }
  s.wall_time_s +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  if (ok) {
    if (s.tick % s.log_every == 0) s.record_log(*this);
    for (Observer* o : s.observers) o->on_tick(*this);
    if (s.tick >= s.total_ticks) s.status = Status::finished;
  }
  if (s.status != Status::running) {
    for (Observer* o : s.observers) o->on_finish(*this, s.status);
  }
  return s.status;
}

Status Simulation::advance_to(double t_s) {
  if (!std::isfinite(t_s)) {
    throw std::invalid_argument("Simulation::advance_to: t_s must be finite");
  }
  const long long target = std::llround(t_s / impl_->sc.dt.control);
  if (!impl_->started) impl_->begin(*this);
  while (impl_->status == Status::running && impl_->tick < target) step();
  return impl_->status;
}

Status Simulation::run() {
  if (!impl_->started) impl_->begin(*this);
  while (impl_->status == Status::running) step();
  return impl_->status;
}

void Simulation::request_stop(std::string reason) {
  std::lock_guard<std::mutex> lock(impl_->stop_mutex);
  impl_->requested_reason = std::move(reason);
  impl_->stop_requested.store(true, std::memory_order_relaxed);
}

Status Simulation::status() const {
  return impl_->status;
}
const std::string& Simulation::stop_reason() const {
  return impl_->stop_reason;
}
double Simulation::time_s() const {
  return impl_->t();
}
long long Simulation::tick() const {
  return impl_->tick;
}
bool Simulation::is_log_tick() const {
  return impl_->tick % impl_->log_every == 0;
}
const scenario::Scenario& Simulation::scenario() const {
  return impl_->sc;
}
const SimulationOptions& Simulation::options() const {
  return impl_->options;
}

const std::vector<RobotView>& Simulation::robots() const {
  const Impl& s = *impl_;
  if (s.views_version == s.version) return s.views;
  const slam::EkfSlam* filter = s.slam.filter.get();
  // Every view on its own (in parallel for a large fleet, as the ticks are).
  s.for_ranges(s.fleet.robots.size(), s.grain_or(kPrepareGrain),
               [&](std::size_t begin, std::size_t end) {
                 for (std::size_t i = begin; i < end; ++i) {
                   const RobotRuntime& r = s.fleet.robots[i];
                   RobotView& v = s.views[i];
                   v.controller = r.has_body() ? r.controller_name : "none";
                   v.role = r.role;  // a successor becomes a leader
                   v.body_radius_m = r.body_radius_m();
                   v.halted = r.halted;
                   v.in_world = r.active;
                   v.state = r.state;
                   v.control_point = r.control_point();
                   v.desired_point = r.reference.point;
                   v.desired_velocity = r.reference.point_velocity;
                   v.torques = r.torques;
                   v.weight_norms = r.controller ? r.controller->weight_norms() : std::nullopt;
                   v.has_estimate = filter && static_cast<int>(i) == s.slam.leader;
                   if (v.has_estimate) {
                     v.estimate = filter->pose();
                     v.estimate_covariance = filter->pose_covariance();
                   }
                 }
               });
  s.views_version = s.version;
  return s.views;
}

const slam::EkfSlam* Simulation::slam() const {
  return impl_->slam.filter.get();
}
std::span<const Vec2> Simulation::true_landmarks() const {
  return impl_->slam.filter ? std::span<const Vec2>(impl_->slam.landmarks)
                            : std::span<const Vec2>(impl_->sc.world.landmarks);
}
std::optional<FormationTick> Simulation::formation_tick() const {
  return impl_->recorder->last_formation();
}
double Simulation::slam_nees() const {
  return impl_->recorder->last_nees();
}

std::span<const FaultEvent> Simulation::fault_events() const {
  return impl_->fault_events;
}
std::span<const MessageEvent> Simulation::message_events() const {
  return impl_->message_events;
}

Metrics Simulation::metrics() const {
  const Impl& s = *impl_;
  // Time reached: the last tick whose commands were computed (a divergence in the physics keeps
  // the time of the last good state).
  Metrics m = s.recorder->metrics(s.t(), s.fleet, s.slam_view());
  m.wall_time_s = s.wall_time_s;
  if (s.status == Status::diverged) {
    m.diverged = true;
    m.divergence = s.stop_reason;
  }
  if (s.status == Status::stopped) m.stopped = s.stop_reason.empty() ? "stopped" : s.stop_reason;
  return m;
}

std::string Simulation::metrics_json() const {
  return to_json(metrics());
}

void Simulation::set_controller(std::size_t robot,
                                std::unique_ptr<control::DynamicController> controller,
                                std::string name) {
  Impl& s = *impl_;
  if (robot >= s.fleet.robots.size()) {
    throw std::invalid_argument("Simulation::set_controller: robot " + std::to_string(robot) +
                                " does not exist (the fleet has " +
                                std::to_string(s.fleet.robots.size()) + " robots)");
  }
  RobotRuntime& r = s.fleet.robots[robot];
  if (!r.has_body()) {
    throw std::invalid_argument("Simulation::set_controller: robot " + std::to_string(robot) +
                                " ('" + r.name + "') is a virtual leader and has no controller");
  }
  if (!controller) {
    throw std::invalid_argument("Simulation::set_controller: the controller is null");
  }
  r.controller = std::move(controller);
  r.controller_name = std::move(name);
  r.ideal_kinematic = r.controller->sets_velocity();
  ++s.version;
}

void Simulation::add_observer(Observer& observer) {
  if (impl_->started) {
    throw std::logic_error("Simulation::add_observer: observers must be added before stepping");
  }
  impl_->observers.push_back(&observer);
}

}  // namespace fleetform::sim
