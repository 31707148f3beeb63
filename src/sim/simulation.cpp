// The simulation driver: the public API, the tick table, observers and stop requests. The work of
// a tick is done by the stages of src/sim/stages/, over the Model and this simulation's Data.
#include "fleetform/sim/simulation.hpp"

#include <tbb/info.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <mutex>
#include <stdexcept>

#include "fleetform/common/simd.hpp"
#include "sim/data.hpp"
#include "sim/metrics_recorder.hpp"
#include "sim/stages/stages.hpp"

namespace fleetform::sim {
namespace {

// One control tick, in the order of the data flow (docs/design.md "The engine"). The state of
// the tick before is moved on to the next tick first; then the commands of the new tick are
// computed, which is also what the constructor does at t = 0. A stage that returns false stops
// the tick (a divergence).
constexpr Stage kAdvance[] = {
    {"record", stages::record_control},    // torque and obstacle sums of the commands applied
    {"plant", stages::plant},              // RK4 of every plant over the physics sub-steps
    {"divergence", stages::check_states},  // a non-finite state stops the run
    {"estimation", stages::estimation},    // SLAM: predict with the odometry, fuse a scan
    {"clock", stages::advance_clock},      // tick + 1
};
constexpr Stage kCommands[] = {
    {"events", stages::begin_events},              // the event arrays of this tick start empty
    {"faults", stages::faults},                    // faults due now change the formations
    {"sensing", stages::sensing},                  // halted poses held, own-pose estimates
    {"lidar", stages::lidar},                      // the lidar scans due now
    {"reference", stages::reference},              // paths, virtual leaders, the field's points
    {"navigation", stages::navigation},            // the navigating leader's reference
    {"formation adapt", stages::formation_adapt},  // the polygon in force through gaps
    {"communication", stages::communication},      // neighbour grid, broadcasts over the radio
    {"field + control", stages::control},          // field references, kinematic law, controller
};

template <std::size_t N>
bool run_stages(const Stage (&table)[N], const Model& m, Data& d, const StageContext& ctx) {
  for (const Stage& stage : table) {
    if (!stage.run(m, d, ctx)) return false;
  }
  return true;
}

SimulationOptions checked(SimulationOptions options) {
  if (options.threads < 0) {
    throw std::invalid_argument("Simulation: options.threads must be >= 0 (0 = every core), got " +
                                std::to_string(options.threads));
  }
  if (options.grain < 0) {
    throw std::invalid_argument("Simulation: options.grain must be >= 0 (0 = automatic), got " +
                                std::to_string(options.grain));
  }
  // More threads than the cores oneTBB may use would only be refused (with a warning on
  // stderr): the count is capped there.
  const int cores = std::max(1, tbb::info::default_concurrency());
  options.threads = options.threads == 0 ? cores : std::min(options.threads, cores);
  // FLEETFORM_SIMD=scalar: the per-robot reference code for the plant and the network too.
  if (simd_level() == SimdLevel::scalar) options.batched_plant = false;
  return options;
}

std::shared_ptr<const Model> checked_model(std::shared_ptr<const Model> model) {
  if (!model) throw std::invalid_argument("Simulation: the model is null");
  return model;
}

}  // namespace

struct Simulation::Impl {
  std::shared_ptr<const Model> model;
  SimulationOptions options;
  std::unique_ptr<TickPool> pool;  // null when serial
  Data data;
  StageContext ctx;
  ContextRunner runner{ctx};  // the threads of ctx for the metrics' per-log-tick work

  // Progress of the run.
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

  Impl(std::shared_ptr<const Model> compiled, SimulationOptions opts)
      : model(std::move(compiled)), options(opts), data(*model) {
    if (options.threads > 1) pool = std::make_unique<TickPool>(options.threads);
    ctx.options = &options;
    ctx.pool = pool.get();
    setup_lidar_scratch(*model, data, ctx);
    schedule_joins(*model, data);
    if (options.batched_plant) setup_nn_batches(*model, data);
    init_views();
    if (!run_stages(kCommands, *model, data, ctx)) diverge();  // the commands at t = 0
  }

  double t() const { return static_cast<double>(data.tick) * model->scenario.dt.control; }

  void init_views() {
    views.resize(data.robots.size());
    for (std::size_t i = 0; i < views.size(); ++i) {
      const RobotModel& r = model->robots[i];
      views[i].name = r.name;
      views[i].group = r.group;
      views[i].lookahead_m = r.params.lookahead;
    }
  }

  void refresh_view(std::size_t i) const {
    const RobotModel& rm = model->robots[i];
    const RobotData& r = data.robots[i];
    const slam::EkfSlam* filter = data.slam.filter.get();
    RobotView& v = views[i];
    v.controller = rm.has_body() ? r.controller_name : "none";
    v.role = r.role;  // a successor becomes a leader
    v.body_radius_m = world_body_radius_m(*model, data, i);
    v.halted = r.halted;
    v.in_world = r.in_world;
    v.hardware = rm.is_hardware();
    v.waiting = v.hardware && !r.measured && !r.halted;
    v.state = r.state;
    v.control_point = control_point(*model, data, i);
    v.desired_point = r.reference.point;
    v.desired_velocity = r.reference.point_velocity;
    v.torques = r.torques;
    v.weight_norms = weight_norms(data, i);
    v.has_estimate = filter && model->slam_leader == RobotId(i);
    if (v.has_estimate) {
      v.estimate = filter->pose();
      v.estimate_covariance = filter->pose_covariance();
    }
  }

  void diverge() {
    const Divergence& d = data.divergence;
    const RobotModel& r = model->robots[static_cast<std::size_t>(d.robot)];
    if (data.nav.stuck) {
      const Vec2& goal = model->scenario.leader->navigation->goals[data.nav.goal];
      status = Status::stuck;
      stop_reason = "navigation stuck at t = " + std::to_string(d.t_s) + " s: robot '" + r.name +
                    "' " + d.what + " (goal " + std::to_string(data.nav.goal) + " at (" +
                    std::to_string(goal.x()) + ", " + std::to_string(goal.y()) +
                    "), planner: " + std::string(to_string(data.nav.stuck_reason)) + ")";
      return;
    }
    status = Status::diverged;
    stop_reason = "simulation diverged at t = " + std::to_string(d.t_s) + " s: robot '" + r.name +
                  "' " + d.what + " (controller " +
                  data.robots[static_cast<std::size_t>(d.robot)].controller_name + ")";
  }

  void finish(const Simulation& self) {
    for (Observer* o : observers) o->on_finish(self, status);
  }

  void record_log(const Simulation& self) {
    data.recorder->log(t(), *model, data, &runner);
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
      finish(self);
    }
  }

  /// A stop request or the end of a zero-length run, before a tick: true if it stopped.
  bool stops_before_tick(const Simulation& self) {
    if (stop_requested.load(std::memory_order_relaxed)) {
      std::lock_guard<std::mutex> lock(stop_mutex);
      status = Status::stopped;
      stop_reason = requested_reason;
    } else if (data.tick >= model->total_ticks) {  // a zero-length run
      status = Status::finished;
    } else {
      return false;
    }
    finish(self);
    return true;
  }

  /// One control tick: the state moved on, then the commands of the new time.
  void tick(const Simulation& self) {
    const auto wall_start = std::chrono::steady_clock::now();
    const bool ok =
        run_stages(kAdvance, *model, data, ctx) && run_stages(kCommands, *model, data, ctx);
    ++version;
    wall_time_s +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    if (ok) {
      if (data.tick % model->log_every == 0) record_log(self);
      for (Observer* o : observers) o->on_tick(self);
      if (data.tick >= model->total_ticks) status = Status::finished;
    } else {
      diverge();
    }
    if (status != Status::running) finish(self);
  }

  RobotData& robot_with_body(std::size_t robot) {
    if (robot >= data.robots.size()) {
      throw std::invalid_argument("Simulation::set_controller: robot " + std::to_string(robot) +
                                  " does not exist (the fleet has " +
                                  std::to_string(data.robots.size()) + " robots)");
    }
    if (!model->robots[robot].has_body()) {
      throw std::invalid_argument("Simulation::set_controller: robot " + std::to_string(robot) +
                                  " ('" + model->robots[robot].name +
                                  "') is a virtual leader and has no controller");
    }
    return data.robots[robot];
  }
};

Simulation::Simulation(scenario::Scenario scenario, SimulationOptions options) {
  const SimulationOptions resolved = checked(options);  // the options first, as ever
  impl_ = std::make_unique<Impl>(Model::compile(scenario), resolved);
}

Simulation::Simulation(std::shared_ptr<const Model> model, SimulationOptions options) {
  const SimulationOptions resolved = checked(options);
  impl_ = std::make_unique<Impl>(checked_model(std::move(model)), resolved);
}

Simulation::~Simulation() = default;
Simulation::Simulation(Simulation&&) noexcept = default;
Simulation& Simulation::operator=(Simulation&&) noexcept = default;

Status Simulation::step() {
  Impl& s = *impl_;
  if (!s.started) s.begin(*this);
  if (s.status != Status::running) return s.status;
  if (s.stops_before_tick(*this)) return s.status;
  s.tick(*this);
  return s.status;
}

Status Simulation::advance_to(double t_s) {
  if (!std::isfinite(t_s)) {
    throw std::invalid_argument("Simulation::advance_to: t_s must be finite");
  }
  // In ticks, clamped to [0, total_ticks] before any conversion to an integer: t_s / dt beyond
  // the range of long long (t_s = 1e17 s at dt = 1 ms) must still mean "to the end".
  const double ticks = t_s / impl_->model->scenario.dt.control;
  const long long end = impl_->model->total_ticks;
  const long long target =
      ticks >= static_cast<double>(end) ? end : (ticks <= 0.0 ? 0 : std::llround(ticks));
  if (!impl_->started) impl_->begin(*this);
  while (impl_->status == Status::running && impl_->data.tick < target) step();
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
  return impl_->data.tick;
}
bool Simulation::is_log_tick() const {
  return impl_->data.tick % impl_->model->log_every == 0;
}
const scenario::Scenario& Simulation::scenario() const {
  return impl_->model->scenario;
}
const std::shared_ptr<const Model>& Simulation::model() const {
  return impl_->model;
}
const SimulationOptions& Simulation::options() const {
  return impl_->options;
}

const std::vector<RobotView>& Simulation::robots() const {
  const Impl& s = *impl_;
  if (s.views_version == s.version) return s.views;
  // Every view on its own (in parallel for a large fleet, as the ticks are).
  s.ctx.for_ranges(s.views.size(), s.ctx.grain_or(kPrepareGrain),
                   [&](std::size_t begin, std::size_t end) {
                     for (std::size_t i = begin; i < end; ++i) s.refresh_view(i);
                   });
  s.views_version = s.version;
  return s.views;
}

std::optional<RobotId> Simulation::find_robot(std::string_view name) const {
  return impl_->model->find_robot(name);
}

const RobotView& Simulation::robot(RobotId id) const {
  if (!id.valid() || id.index() >= impl_->data.robots.size()) {
    throw std::invalid_argument(
        "Simulation::robot: " +
        (id.valid() ? "robot " + std::to_string(id.index()) + " does not exist (the fleet has " +
                          std::to_string(impl_->data.robots.size()) + " robots)"
                    : std::string("the id is invalid (default-constructed)")));
  }
  return robots()[id.index()];
}

const slam::EkfSlam* Simulation::slam() const {
  return impl_->data.slam.filter.get();
}
std::span<const Vec2> Simulation::true_landmarks() const {
  return impl_->model->landmarks;
}
namespace {
std::size_t scan_robot(const Model& m, std::size_t robot, const char* what) {
  if (robot >= m.robots.size()) {
    throw std::invalid_argument(std::string("Simulation::") + what + ": robot " +
                                std::to_string(robot) + " does not exist (the fleet has " +
                                std::to_string(m.robots.size()) + " robots)");
  }
  return robot;
}
std::size_t scan_robot(const Model& m, RobotId id, const char* what) {
  if (!id.valid()) {
    throw std::invalid_argument(std::string("Simulation::") + what +
                                ": the id is invalid (default-constructed)");
  }
  return scan_robot(m, id.index(), what);
}
}  // namespace

std::span<const double> Simulation::scan(std::size_t robot) const {
  const Model& m = *impl_->model;
  const std::size_t i = scan_robot(m, robot, "scan");
  if (impl_->data.scans.empty()) return {};
  return std::span<const double>(impl_->data.scans)
      .subspan(m.scan_offset[i], m.scan_offset[i + 1] - m.scan_offset[i]);
}
std::span<const double> Simulation::scan(RobotId id) const {
  return scan(scan_robot(*impl_->model, id, "scan"));
}
std::span<const double> Simulation::scan_angles(std::size_t robot) const {
  const Model& m = *impl_->model;
  const std::size_t i = scan_robot(m, robot, "scan_angles");
  return std::span<const double>(m.scan_angles)
      .subspan(m.scan_offset[i], m.scan_offset[i + 1] - m.scan_offset[i]);
}
std::span<const double> Simulation::scan_angles(RobotId id) const {
  return scan_angles(scan_robot(*impl_->model, id, "scan_angles"));
}

const world::OccupancyGrid* Simulation::navigation_grid() const {
  return impl_->data.nav.leader < 0 ? nullptr : &impl_->data.nav.grid;
}
std::span<const Vec2> Simulation::planned_path() const {
  const NavigationRuntime& nav = impl_->data.nav;
  if (nav.leader < 0 || nav.path.status != nav::PlanStatus::found) return {};
  return nav.path.points;
}

std::optional<FormationTick> Simulation::formation_tick() const {
  return impl_->data.recorder->last_formation();
}
double Simulation::slam_nees() const {
  return impl_->data.recorder->last_nees();
}

std::span<const FaultEvent> Simulation::fault_events() const {
  return impl_->data.fault_events;
}
std::span<const MessageEvent> Simulation::message_events() const {
  return impl_->data.message_events;
}

Metrics Simulation::metrics() const {
  const Impl& s = *impl_;
  // Time reached: the last tick whose commands were computed (a divergence in the physics keeps
  // the time of the last good state).
  Metrics m = s.data.recorder->metrics(s.t(), *s.model, s.data);
  m.wall_time_s = s.wall_time_s;
  m.navigation = navigation_metrics(*s.model, s.data);
  if (m.formation && !s.data.adapt.masked_ranges.empty()) {
    m.formation->adapted_time_s = s.data.adapt.adapted_time_s;
    m.formation->min_radius_in_force_m = s.data.adapt.min_radius_m;
    if (s.model->scenario.formation.adapt.mode == formation::AdaptMode::column) {
      m.formation->column_time_s = s.data.adapt.column_time_s;
      m.formation->column_error_max_m = s.data.recorder->column_error_max_m();
    }
  }
  if (s.status == Status::diverged) {
    m.diverged = true;
    m.divergence = s.stop_reason;
  }
  if (s.status == Status::stuck) m.stuck = s.stop_reason;
  if (s.status == Status::stopped) m.stopped = s.stop_reason.empty() ? "stopped" : s.stop_reason;
  return m;
}

std::string Simulation::metrics_json() const {
  return to_json(metrics());
}

void Simulation::set_controller(std::size_t robot,
                                std::unique_ptr<control::DynamicController> controller,
                                std::string name) {
  RobotData& r = impl_->robot_with_body(robot);
  if (!controller) {
    throw std::invalid_argument("Simulation::set_controller: the controller is null");
  }
  leave_nn_batch(impl_->data, robot);
  r.controller = std::move(controller);
  r.controller_name = std::move(name);
  r.ideal_kinematic = r.controller->sets_velocity();
  set_caller_thread(impl_->data, robot, !r.controller->thread_safe());
  note_torques(*impl_->model, impl_->data, robot);  // a kinematic controller leaves the sums
  ++impl_->version;
}

void Simulation::set_controller(RobotId id, std::unique_ptr<control::DynamicController> controller,
                                std::string name) {
  if (!id.valid()) {
    throw std::invalid_argument("Simulation::set_controller: the robot id is invalid");
  }
  set_controller(id.index(), std::move(controller), std::move(name));
}

void Simulation::set_velocity_command(RobotId id, Vec2 velocity, double stamp_s) {
  const Model& m = *impl_->model;
  if (!id.valid() || id.index() >= m.robots.size()) {
    throw std::invalid_argument("Simulation::set_velocity_command: no such robot");
  }
  const RobotModel& robot = m.robots[id.index()];
  if (robot.source != scenario::ReferenceSource::ros2) {
    throw std::invalid_argument("Simulation::set_velocity_command: robot '" + robot.name +
                                "' does not take velocity commands (its control.source is " +
                                std::string(fleetform::to_string(robot.source)) + ")");
  }
  if (!std::isfinite(velocity.x()) || !std::isfinite(velocity.y()) || !std::isfinite(stamp_s)) {
    throw std::invalid_argument("Simulation::set_velocity_command: robot '" + robot.name +
                                "': the command and its stamp must be finite");
  }
  RobotData& r = impl_->data.robots[id.index()];
  r.velocity_input = velocity;
  r.velocity_input_stamp_s = stamp_s;
}

namespace {
/// The real robot `id` names. @throws std::invalid_argument otherwise.
std::size_t real_robot(const Model& m, RobotId id, const char* what) {
  if (!id.valid() || id.index() >= m.robots.size()) {
    throw std::invalid_argument(std::string("Simulation::") + what + ": no such robot");
  }
  const RobotModel& robot = m.robots[id.index()];
  if (!robot.is_hardware()) {
    throw std::invalid_argument(std::string("Simulation::") + what + ": robot '" + robot.name +
                                "' is simulated (it has no `hardware: ros2`)");
  }
  return id.index();
}
}  // namespace

void Simulation::set_measured_state(RobotId id, const model::RobotState& state, double stamp_s) {
  const std::size_t i = real_robot(*impl_->model, id, "set_measured_state");
  if (!model::is_finite(state) || !std::isfinite(stamp_s)) {
    throw std::invalid_argument("Simulation::set_measured_state: robot '" +
                                impl_->model->robots[i].name +
                                "': the state and its stamp must be finite");
  }
  RobotData& r = impl_->data.robots[i];
  if (r.halted || !r.in_world) return;  // lost (or stopped, removed): it stays where it was
  r.state = state;
  r.measured = true;
  r.measured_stamp_s = stamp_s;
  ++impl_->version;
}

Vec2 Simulation::hardware_command(RobotId id) const {
  const std::size_t i = real_robot(*impl_->model, id, "hardware_command");
  const RobotData& r = impl_->data.robots[i];
  // Nothing for a robot that waits for its first measurement, or that is stopped, lost, removed.
  return !r.measured || r.halted || !r.in_world ? Vec2::Zero() : r.velocity_command;
}

void Simulation::add_observer(Observer& observer) {
  if (impl_->started) {
    throw std::logic_error("Simulation::add_observer: observers must be added before stepping");
  }
  impl_->observers.push_back(&observer);
}

}  // namespace fleetform::sim
