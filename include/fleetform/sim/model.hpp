#pragma once
// The compiled, immutable description of a simulation, in the manner of MuJoCo's mjModel: what a
// validated scenario says about the robots (parameters, roles and groups at the start, paths,
// controllers to build), the world (obstacles, landmarks, generated ones included), the fault
// schedule (sorted, robot names resolved to indices), sensing, SLAM and radio settings and the
// tick counts. Built once by Model::compile; several Simulations may share one (each keeps its
// own mutable data: states, controllers, estimates, messages). See docs/design.md "The engine".
#include <array>
#include <compare>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "fleetform/common/named_enum.hpp"
#include "fleetform/common/types.hpp"
#include "fleetform/control/kinematic_law.hpp"
#include "fleetform/model/plant.hpp"
#include "fleetform/reference/path.hpp"
#include "fleetform/scenario/scenario.hpp"
#include "fleetform/world/lidar.hpp"
#include "fleetform/world/world.hpp"

namespace fleetform::sim {

/// What a robot is in the fleet.
enum class Role { robot, leader, virtual_leader, follower };

}  // namespace fleetform::sim

template <>
struct fleetform::EnumNames<fleetform::sim::Role> {
  static constexpr std::array values = {
      std::pair{sim::Role::robot, std::string_view("robot")},
      std::pair{sim::Role::leader, std::string_view("leader")},
      std::pair{sim::Role::virtual_leader, std::string_view("virtual_leader")},
      std::pair{sim::Role::follower, std::string_view("follower")}};
};

namespace fleetform::sim {

/// A typed handle of one robot of a model (its index in fleet order), in the manner of Box2D's
/// b2BodyId: built explicitly from an index or found by name (Model::find_robot,
/// Simulation::find_robot). A default-constructed id is invalid.
class RobotId {
 public:
  constexpr RobotId() = default;
  constexpr explicit RobotId(std::size_t index) : index_(static_cast<std::int64_t>(index)) {}
  /// False for a default-constructed id.
  constexpr bool valid() const { return index_ >= 0; }
  /// The index in fleet order (Simulation::robots()). @pre valid().
  constexpr std::size_t index() const { return static_cast<std::size_t>(index_); }
  /// The index as the int members of FaultEvent and MessageEvent carry it: -1 when invalid.
  constexpr int as_int() const { return static_cast<int>(index_); }
  friend constexpr auto operator<=>(const RobotId&, const RobotId&) = default;

 private:
  std::int64_t index_ = -1;
};

/// One robot as compiled: everything that does not change while it runs.
struct RobotModel {
  std::string name;
  Role role = Role::robot;  // at the start (a follower may later take over as leader)
  int group = -1;           // its formation; -1 for a standalone robot
  /// Physical parameters; a virtual leader has body_radius = lookahead = 0 (it is a point).
  model::RobotParams params;
  model::DisturbancePhases phases;  // of the disturbance, drawn from the seed
  model::RobotState start;          // axle-centre pose at t = 0 (squad offset applied), at rest
  control::KinematicLawConfig kinematic;
  control::DynamicControllerConfig controller;  // built per simulation (it has state)
  model::RobotParams nominal;                   // what a model-based controller believes
  std::uint64_t controller_seed = 0;
  std::optional<reference::PathConfig>
      path;  // leaders and standalone robots (squad offset applied)
  /// Where its reference comes from: its path or formation, or velocity commands
  /// (Simulation::set_velocity_command) that fall back to (0, 0) after command_timeout_s.
  scenario::ReferenceSource source = scenario::ReferenceSource::path;
  double command_timeout_s = 0.5;
  /// Index into Model::disturbance_frequencies_hz of its disturbance; -1 for none.
  int disturbance_slot = -1;
  /// Its 2-D lidar (docs/world.md), scanning every lidar_ticks control ticks from t = 0.
  std::optional<world::LidarConfig> lidar;
  long long lidar_ticks = 1;
  /// `hardware: ros2`: a real robot. Its state is measured (Simulation::set_measured_state), its
  /// command is the kinematic law's v_c (Simulation::hardware_command); its plant and dynamic
  /// controller are not run. Lost once its newest measurement is older than hardware_timeout_s.
  scenario::Hardware hardware = scenario::Hardware::none;
  double hardware_timeout_s = 1.0;
  /// The limit of the command sent to it (scenario keys hardware_max_speed / _turn_rate):
  /// infinite when the scenario sets none.
  double hardware_max_speed_mps = std::numeric_limits<double>::infinity();
  double hardware_max_turn_rate_radps = std::numeric_limits<double>::infinity();

  bool has_body() const { return role != Role::virtual_leader; }
  bool is_hardware() const { return hardware != scenario::Hardware::none; }
};

/// A formation at the start: one leader and its followers, in fleet order.
struct GroupModel {
  int leader = -1;
  std::vector<int> followers;
  double target_radius_m = 0.0;  // rho = formation::target_radius(L, followers.size())
};

/// One fault of the scenario, resolved: the control tick it takes effect at (the first at or
/// after Fault::at) and the robots by index.
struct ScheduledFault {
  long long tick = 0;
  scenario::Fault fault;
  RobotId robot;
  RobotId successor;  // invalid without one
};

/// The compiled scenario. Immutable once compiled (Simulations hold it as shared_ptr<const>).
class Model {
 public:
  /// Validates `scenario` and compiles it.
  /// @throws scenario::ScenarioError with every problem scenario::validate() finds;
  ///         std::runtime_error when the world cannot be built (generated landmarks that do not
  ///         fit their rectangle).
  static std::shared_ptr<const Model> compile(const scenario::Scenario& scenario);

  Model(const Model&) = delete;
  Model& operator=(const Model&) = delete;

  /// The robot called `name`, or nullopt.
  std::optional<RobotId> find_robot(std::string_view name) const;

  scenario::Scenario scenario;     // as validated (defaults resolved)
  std::vector<RobotModel> robots;  // fleet order: standalone, then per squad leader+followers
  std::vector<GroupModel> groups;  // formations at the start
  std::vector<scenario::Obstacle> obstacles;
  /// The whole static geometry (discs, polygons, walls, bounds, map): lidar, clearance.
  world::World world;
  /// The geometry besides the discs of `obstacles`, for the followers' field and the safety
  /// metrics (discs keep their own arithmetic); nullopt when the world has only discs.
  std::optional<world::World> geometry;
  /// Lidar scans: the ranges of robot i are scan_offset[i] .. scan_offset[i + 1] of the scan
  /// buffer (empty without a lidar), and scan_angles (rad, relative to the heading) likewise.
  std::vector<std::size_t> scan_offset;
  std::vector<double> scan_angles;
  std::vector<int> lidar_robots;  // robots with a lidar, in fleet order
  /// The true landmarks: the listed ones, then (with SLAM) the generated ones.
  std::vector<Vec2> landmarks;
  std::vector<ScheduledFault> faults;  // in time order (stable for equal ticks)
  /// Robots with the same disturbance frequency share its sines (RobotModel::disturbance_slot).
  std::vector<double> disturbance_frequencies_hz;
  RobotId slam_leader;           // the leader running EKF-SLAM (the first squad's); invalid: none
  double max_lookahead_m = 0.0;  // the largest d of the fleet (the field's grid reach)
  long long substeps = 1;        // physics sub-steps per control tick
  long long log_every = 1;       // control ticks per log tick
  long long total_ticks = 0;     // control ticks of the whole run
  long long ticks_per_scan = 1;  // control ticks per landmark scan (with SLAM)

 private:
  Model() = default;
};

}  // namespace fleetform::sim
