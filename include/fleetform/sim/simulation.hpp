#pragma once
// The simulation engine: one Simulation steps a whole fleet in memory, one control tick at a time,
// through a fixed sequence of stages over a compiled Model (immutable, shareable) and its own
// mutable data (docs/design.md "The engine"). It writes nothing: observers attached to it see every
// tick and may write files (RunFolderWriter writes the run folder of `fleetform run`), draw
// progress bars, or collect data. See docs/library.md for a walk-through.
#include <atomic>
#include <cstddef>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "fleetform/common/named_enum.hpp"
#include "fleetform/common/types.hpp"
#include "fleetform/control/dynamic_controller.hpp"
#include "fleetform/model/plant.hpp"
#include "fleetform/scenario/scenario.hpp"
#include "fleetform/sim/metrics.hpp"
#include "fleetform/sim/model.hpp"
#include "fleetform/slam/ekf_slam.hpp"
#include "fleetform/world/occupancy_grid.hpp"

namespace fleetform::sim {

/// Where a simulation stands after a call that advances it.
enum class Status {
  running,   // more ticks to go
  finished,  // the scenario's duration was reached
  diverged,  // a command or a state became non-finite (or absurdly large): see stop_reason()
  stopped,   // request_stop() was called: see stop_reason()
  stuck,     // a navigating leader found no path to its goal: see stop_reason()
};

/// The fate of one message of a leader's broadcast.
enum class MessageStatus { delivered, lost };

/// The first formation's shape in force under `formation.adapt` (formation.csv's `mode`).
enum class FormationMode {
  polygon,  // the nominal polygon
  shrunk,   // a smaller polygon of the same shape (the free width beside the leader is short)
  column,   // the followers in line on the leader's driven path
};

}  // namespace fleetform::sim

template <>
struct fleetform::EnumNames<fleetform::sim::Status> {
  static constexpr std::array values = {
      std::pair{sim::Status::running, std::string_view("running")},
      std::pair{sim::Status::finished, std::string_view("finished")},
      std::pair{sim::Status::diverged, std::string_view("diverged")},
      std::pair{sim::Status::stopped, std::string_view("stopped")},
      std::pair{sim::Status::stuck, std::string_view("stuck")}};
};
template <>
struct fleetform::EnumNames<fleetform::sim::MessageStatus> {
  static constexpr std::array values = {
      std::pair{sim::MessageStatus::delivered, std::string_view("delivered")},
      std::pair{sim::MessageStatus::lost, std::string_view("lost")}};
};
template <>
struct fleetform::EnumNames<fleetform::sim::FormationMode> {
  static constexpr std::array values = {
      std::pair{sim::FormationMode::polygon, std::string_view("polygon")},
      std::pair{sim::FormationMode::shrunk, std::string_view("shrunk")},
      std::pair{sim::FormationMode::column, std::string_view("column")}};
};

namespace fleetform::sim {

/// A read-only snapshot of one robot at the current time (SI units).
struct RobotView {
  std::string name;
  Role role = Role::robot;
  int group = -1;              // index of its formation (leader and followers); -1 for none
  std::string controller;      // dynamic controller type; "none" for a virtual leader
  double body_radius_m = 0.0;  // 0 for a virtual leader (and a robot not in the world)
  bool halted = false;         // stopped or removed by a fault (scenario key `faults`)
  bool in_world = true;        // false once removed, or before it joins
  bool hardware = false;  // a real robot (`hardware: ros2`): its state is measured, not simulated
  bool waiting = false;   // a real robot with no measured state yet (it is shown at its start)
  double lookahead_m = 0.0;              // d of the control point
  model::RobotState state;               // truth: axle-centre pose (x, y, theta) and v, omega
  Vec2 control_point = Vec2::Zero();     // P of the true state
  Vec2 desired_point = Vec2::Zero();     // p_d at this tick
  Vec2 desired_velocity = Vec2::Zero();  // p_d'
  Vec2 torques = Vec2::Zero();           // N m, applied (saturated) (tau_R, tau_L)
  /// Weight norms of a learning controller (its weight_norms() capability), else empty.
  std::optional<control::WeightNorms> weight_norms;
  /// The leader with SLAM: its EKF pose estimate (x, y, theta) and the 3x3 pose covariance.
  /// Every other robot knows its own pose, and has_estimate is false.
  bool has_estimate = false;
  Vec3 estimate = Vec3::Zero();
  Mat3 estimate_covariance = Mat3::Zero();
};

/// Per-log-tick quality of the formation (all groups), as formation.csv writes it.
struct FormationTick {
  double radius_error_rms_m = 0.0;
  double radius_error_max_m = 0.0;
  double spacing_error_max_m = 0.0;
  double min_robot_distance_m = 0.0;  // +inf with fewer than two bodies
  bool in_formation = false;
  /// The first formation's polygon in force (m): rho and L, smaller than the nominal ones while
  /// `formation.adapt` has shrunk it.
  double target_radius_m = 0.0;
  double spacing_m = 0.0;
  /// `formation.adapt: {mode: column}`: the first formation's followers are in line behind the
  /// leader. in_formation is then false (the line is no polygon: the 5 % rule is not applied),
  /// and column_error_max_m (m) is the largest distance of a follower's control point from its
  /// point on the leader's driven path (0 when not in column).
  bool in_column = false;
  double column_error_max_m = 0.0;
  /// column when in_column, shrunk while the polygon in force is smaller than the nominal one,
  /// else polygon (always polygon without `formation.adapt`).
  FormationMode mode = FormationMode::polygon;
};

/// A robot fault that took effect (scenario key `faults`), as Simulation::fault_events() reports
/// it.
struct FaultEvent {
  double t_s = 0.0;  // the control tick it took effect at: the first at or after Fault::at
  int robot = -1;    // index in robots()
  scenario::FaultKind kind = scenario::FaultKind::stop;
  int successor = -1;  // the follower that took over a fallen leader's path; -1 for none
  RobotId robot_id;    // the same robots as typed handles (successor_id invalid for none)
  RobotId successor_id;
};

/// One message of a leader's broadcast to its followers (scenario key `communication`), as
/// Simulation::message_events() reports it.
struct MessageEvent {
  double sent_s = 0.0;
  /// sent_s + latency: the followers use it from the first control tick at or after this time.
  /// NaN when lost. A message sent less than one latency before the end never arrives in the run.
  double arrival_s = std::numeric_limits<double>::quiet_NaN();
  int group = -1;   // the formation whose leader sent it
  int leader = -1;  // index in robots() of the sender (a successor once it took over)
  MessageStatus status = MessageStatus::delivered;
  RobotId leader_id;  // `leader` as a typed handle
};

class Simulation;

/// Sees a simulation advance. Callbacks run on the thread that steps the simulation, in the order
/// observers were added; they must not step the simulation themselves. An exception thrown by a
/// callback propagates out of step() / advance_to() / run().
class Observer {
 public:
  virtual ~Observer() = default;
  /// Once, before the first tick is computed (the state is the initial one, t = 0).
  virtual void on_start(const Simulation&) {}
  /// At every log tick (every dt.log of simulated time, t = 0 included), after the tick's
  /// commands are computed: the robots' states, references and torques belong to time_s().
  virtual void on_log(const Simulation&) {}
  /// After every control tick (not called for t = 0).
  virtual void on_tick(const Simulation&) {}
  /// Once, when the simulation stops advancing: finished, diverged or stopped.
  virtual void on_finish(const Simulation&, Status) {}
};

/// How a Simulation computes its ticks; none of these changes what a scenario means.
struct SimulationOptions {
  /// Threads that step the robots within one tick (references, controllers and plants run in
  /// parallel over robots; SLAM, the neighbour grid and the metrics stay serial): 0 = one per core
  /// (the default), 1 = serial, on the calling thread only; N > 1 = a oneTBB arena of N threads,
  /// at most one per core (oneTBB's default concurrency: the cores this process may run on).
  /// The outputs are byte-identical for every value: each robot owns its state and random
  /// streams, and the reductions (divergence, metrics) run in robot order. Observers are called
  /// on the stepping thread only; controllers may run on any thread of the arena.
  int threads = 0;
  /// The batched kernels, the default: steps the plants model::kPlantLanes robots at a time with
  /// vectorised sin/cos/tanh (fleetform/model/plant_batch.hpp), 2-3x faster per robot, and runs
  /// the nn_velocity controllers of each block of control::kNetLanes consecutive robots together
  /// (fleetform/control/nn_velocity_batch.hpp; agrees with the per-robot network to round-off).
  /// FLEETFORM_SIMD=scalar (fleetform/common/simd.hpp) resolves it to false (docs/benchmarks.md).
  /// false steps each robot with model::rk4_step and its own controller, the scalar reference,
  /// which uses the C library's sin, cos and expm1: the batched plant agrees with it to round-off
  /// (about 1e-15 relative per step, tested on random states), so the two give outputs that differ
  /// in the last digits (more where the closed loop amplifies them). Either way the outputs are the
  /// same for every thread count: a batch is always the same 8 consecutive robots.
  bool batched_plant = true;
  /// Robots per parallel task, at least: 0 = chosen per stage so that a task costs tens of
  /// microseconds (a fleet of a few robots then runs serially); a small value shares even a few
  /// robots out (the tests use 1). The plants go in blocks of model::kPlantLanes robots whatever
  /// the value. Never changes the outputs. @pre >= 0.
  int grain = 0;
};

class Simulation {
 public:
  /// Builds the fleet, the controllers, SLAM and the formation of `scenario` and computes the
  /// commands at t = 0.
  /// @pre options.threads >= 0 and options.grain >= 0.
  /// @throws std::invalid_argument when options.threads or options.grain is negative, or when
  ///         the environment variable FLEETFORM_SIMD is invalid (fleetform::simd_level());
  ///         scenario::ScenarioError with every problem when scenario::validate() finds any (a
  ///         scenario built in code gets the same checks as one read from a file);
  ///         std::runtime_error when the world cannot be built (e.g. generated landmarks that do
  ///         not fit their rectangle).
  explicit Simulation(scenario::Scenario scenario, SimulationOptions options = {});
  /// A simulation of a compiled model (Model::compile), which several simulations may share:
  /// each has its own data (states, controllers, random streams), so each gives the same outputs
  /// as a simulation built from the scenario. Computes the commands at t = 0.
  /// @pre model is not null; options.threads >= 0 and options.grain >= 0.
  /// @throws std::invalid_argument otherwise.
  explicit Simulation(std::shared_ptr<const Model> model, SimulationOptions options = {});
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;
  Simulation(Simulation&&) noexcept;
  Simulation& operator=(Simulation&&) noexcept;

  /// Advances one control tick (dt.control) for every robot. Does nothing once the status is not
  /// `running`. The first call notifies observers' on_start and records t = 0.
  Status step();
  /// Steps until time_s() reaches t_s (rounded to the control grid) or the duration, whichever is
  /// first: any t_s at or beyond the duration (however large, e.g. 1e300) steps to the end; one at
  /// or before time_s() (negative ones included) steps nothing.
  /// @pre t_s is finite. @throws std::invalid_argument otherwise.
  Status advance_to(double t_s);
  /// Steps to the scenario's duration (or until divergence or a stop request).
  Status run();
  /// Asks the simulation to stop before its next tick with Status::stopped and `reason` (observers
  /// then get on_finish). Thread-safe: may be called while another thread steps. Not for signal
  /// handlers (it allocates): set a flag there and call this from the stepping thread.
  void request_stop(std::string reason = "stopped");

  Status status() const;
  /// Why the simulation diverged or stopped; empty while running or when finished.
  const std::string& stop_reason() const;
  /// Simulated time of the current state (s).
  double time_s() const;
  /// Number of control ticks done.
  long long tick() const;
  /// True when the current tick is a log tick (every dt.log).
  bool is_log_tick() const;

  /// The scenario, as validated (defaults resolved).
  const scenario::Scenario& scenario() const;
  /// The compiled model it runs (shared with any other simulation built from it).
  const std::shared_ptr<const Model>& model() const;
  /// The options it was built with, `threads` resolved (0 and counts above the number of cores
  /// replaced by the number of cores).
  const SimulationOptions& options() const;
  /// One view per robot, in fleet order (standalone robots, then per squad the leader and its
  /// followers). The reference stays valid for the life of the simulation; its contents are
  /// refreshed to the current time by every call.
  const std::vector<RobotView>& robots() const;
  /// The robot called `name` (squads: `follower1-2`, ...), or nullopt.
  std::optional<RobotId> find_robot(std::string_view name) const;
  /// The view of one robot, as robots()[id.index()].
  /// @pre id.valid() and id.index() < robots().size(). @throws std::invalid_argument otherwise.
  const RobotView& robot(RobotId id) const;
  /// The leader's EKF-SLAM filter (its map, covariance, ...), or nullptr without SLAM.
  const slam::EkfSlam* slam() const;
  /// The true landmarks of the world (generated ones included).
  std::span<const Vec2> true_landmarks() const;
  /// The latest lidar scan of a robot (docs/world.md "Lidar"): range per beam (m), taken at the
  /// last tick that was a multiple of its scan period (t = 0 first); empty without a lidar.
  /// Valid until the simulation advances again.
  /// @pre robot < robots().size() (a valid id). @throws std::invalid_argument otherwise.
  std::span<const double> scan(std::size_t robot) const;
  std::span<const double> scan(RobotId id) const;
  /// The beam angles of scan(), rad relative to the robot's heading; empty without a lidar.
  /// @pre and @throws as scan().
  std::span<const double> scan_angles(std::size_t robot) const;
  std::span<const double> scan_angles(RobotId id) const;
  /// The navigating leader's grid (docs/navigation.md): ROS values (100 occupied, 0 free, -1
  /// unknown), learned from its lidar (map: unknown) or the world's (known); nullptr without
  /// navigation. Valid until the simulation advances again.
  const world::OccupancyGrid* navigation_grid() const;
  /// The navigating leader's current global path (cell centres, m, from where it was planned to
  /// the goal); empty without navigation or before a plan.
  std::span<const Vec2> planned_path() const;
  /// Formation quality at the last log tick; nullopt without a formation or before the first step.
  std::optional<FormationTick> formation_tick() const;
  /// Pose NEES of the SLAM leader at the last log tick (+inf while P is singular); NaN without
  /// SLAM or before the first step.
  double slam_nees() const;

  /// Events of the current tick, in the style of Box2D v3's event arrays: read-only views that
  /// describe what happened at the control tick of time_s() (after construction: t = 0), valid
  /// until the simulation advances again. The engine keeps no history; an observer that wants
  /// all of them reads them at on_start (t = 0) and at every on_tick (RunFolderWriter writes
  /// events.csv and messages.csv so).
  ///
  /// The faults that took effect at this tick, in the order they were applied; usually empty.
  std::span<const FaultEvent> fault_events() const;
  /// The messages the leaders broadcast at this tick (at most one per formation, in group
  /// order), each with its fate; always empty when the scenario's radio is ideal
  /// (communication.ideal()).
  std::span<const MessageEvent> message_events() const;

  /// Metrics so far (final once the status is no longer `running`).
  Metrics metrics() const;
  /// The exact text of metrics.json for metrics().
  std::string metrics_json() const;

  /// Replaces one robot's dynamic controller (e.g. with a user's own), from the next control tick
  /// on. `name` is what views and fleet.csv report as its controller. With options().threads > 1
  /// the controllers of different robots are called concurrently, from the arena's threads: a
  /// controller must not share mutable state with another robot's (or lock it, and then its
  /// results may depend on the order of the calls).
  /// @pre robot < robots().size(); that robot has a body (is not a virtual leader); controller is
  ///      not null. @throws std::invalid_argument otherwise.
  void set_controller(std::size_t robot, std::unique_ptr<control::DynamicController> controller,
                      std::string name = "custom");
  /// The same for a typed handle. @pre id.valid(); otherwise as above.
  /// @throws std::invalid_argument otherwise.
  void set_controller(RobotId id, std::unique_ptr<control::DynamicController> controller,
                      std::string name = "custom");
  /// Gives a robot with `control.source: ros2` its velocity command: (v in m/s, omega in rad/s),
  /// as received at simulated time stamp_s (normally time_s()). Its dynamic controller tracks it
  /// from the next control tick on, until a newer command comes; once the newest is older than
  /// the robot's `control.command_timeout` the command is (0, 0). Not thread-safe: call it from
  /// the stepping thread (an observer's on_tick, or between steps).
  /// @pre id names a robot of robots() whose control.source is ros2; velocity and stamp_s are
  ///      finite. @throws std::invalid_argument otherwise.
  void set_velocity_command(RobotId id, Vec2 velocity, double stamp_s);
  /// Gives a real robot (`hardware: ros2`) its measured state: the axle-centre pose in the world
  /// frame and its body velocities (v, omega), measured at simulated time stamp_s (normally
  /// time_s()). It replaces the robot's state at once (views, the next tick's references and
  /// commands; the plant does not move a real robot). A real robot waits at its start until the
  /// first call; once its newest stamp is older than its `hardware_timeout` at a tick (from t = 0
  /// before the first) it is lost: stopped where it was last seen, as by a `stop` fault (a
  /// FaultEvent of kind lost), and later measurements are ignored. Not thread-safe: call it from
  /// the stepping thread (an observer's on_tick, or between steps).
  /// @pre id names a real robot of robots(); the state and stamp_s are finite.
  /// @throws std::invalid_argument otherwise.
  void set_measured_state(RobotId id, const model::RobotState& state, double stamp_s);
  /// The command to send to a real robot now: (v in m/s, omega in rad/s), the kinematic law's
  /// v_c at time_s() from its measured state and its reference (formation or path); (0, 0) while
  /// it waits for its first measured state and once it is lost, stopped or removed.
  /// @pre id names a real robot of robots(). @throws std::invalid_argument otherwise.
  Vec2 hardware_command(RobotId id) const;
  /// Attaches an observer (not owned; it must outlive the simulation's stepping).
  /// @pre the simulation has not been stepped yet. @throws std::logic_error otherwise.
  void add_observer(Observer& observer);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fleetform::sim
