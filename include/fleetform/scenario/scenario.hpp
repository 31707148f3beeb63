#pragma once
// A scenario: everything one run needs, as plain data (docs/scenario.md). Loaded from YAML by
// load_scenario(), which resolves defaults and per-robot overrides and validates every field.
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "fleetform/common/config_error.hpp"
#include "fleetform/common/named_enum.hpp"
#include "fleetform/common/types.hpp"
#include "fleetform/control/dynamic_controller.hpp"
#include "fleetform/control/kinematic_law.hpp"
#include "fleetform/formation/communication.hpp"
#include "fleetform/formation/formation_config.hpp"
#include "fleetform/model/robot_params.hpp"
#include "fleetform/reference/path.hpp"
#include "fleetform/scenario/navigation_config.hpp"
#include "fleetform/slam/slam_config.hpp"
#include "fleetform/world/lidar.hpp"
#include "fleetform/world/world.hpp"
#include "fleetform/world/world_config.hpp"

namespace fleetform::scenario {

struct TimeSteps {
  double physics = 0.001;  // s, RK4 step of the true plant
  double control = 0.01;   // s, control period (torques held in between)
  double log = 0.05;       // s, period of the rows in the CSV files
  void validate(ConfigErrors& errors) const;
};

/// Where a robot's reference comes from (scenario key `control.source`).
enum class ReferenceSource {
  path,  // its path (leaders, standalone robots) or its formation (followers): the default
  ros2,  // a velocity command (v, omega) from outside, e.g. ROS 2's /<robot>/cmd_vel through the
         // bridge (docs/ros2.md), tracked by its dynamic controller; it needs no path
};
}  // namespace fleetform::scenario

template <>
struct fleetform::EnumNames<fleetform::scenario::ReferenceSource> {
  static constexpr std::array values = {
      std::pair{scenario::ReferenceSource::path, std::string_view("path")},
      std::pair{scenario::ReferenceSource::ros2, std::string_view("ros2")}};
};

namespace fleetform::scenario {

/// Whether a robot entry is simulated or a real robot (scenario key `hardware`, docs/ros2.md
/// "Real robots").
enum class Hardware {
  none,  // simulated: its plant and dynamic controller run in fleetform (the default)
  ros2,  // a real robot: its state comes from /<robot>/odom, fleetform sends it /<robot>/cmd_vel
         // (the kinematic law's v_c); its plant and dynamic controller are not run
};
}  // namespace fleetform::scenario

template <>
struct fleetform::EnumNames<fleetform::scenario::Hardware> {
  static constexpr std::array values = {
      std::pair{scenario::Hardware::none, std::string_view("none")},
      std::pair{scenario::Hardware::ros2, std::string_view("ros2")}};
};

namespace fleetform::scenario {

/// Cascade settings of one robot: kinematic law + dynamic controller (docs/design.md §3).
struct ControlConfig {
  control::KinematicLawConfig kinematic;
  control::DynamicControllerConfig dynamic;
  /// What `computed_torque` believes about the dynamics: starts as the robot's true parameters;
  /// keys given here override them (e.g. `nominal: {mass: 15}` is a 50 % mass error).
  model::RobotParams nominal;
  /// `source: ros2`: the commanded body velocity replaces the kinematic law's output.
  ReferenceSource source = ReferenceSource::path;
  /// s of simulated time: a velocity command older than this is replaced by (0, 0), as a robot
  /// base stops when its teleop falls silent. @pre > 0 (checked with source ros2 only).
  double command_timeout = 0.5;
};

/// One physical robot as the scenario describes it, with defaults and overrides resolved.
struct RobotSpec {
  std::string name;
  Vec3 start = Vec3::Zero();  // x, y, theta of the axle centre
  model::RobotParams params;
  ControlConfig control;
  std::optional<reference::PathConfig> path;  // standalone robots and the leader; followers: none
  /// A 2-D lidar on the robot (scenario key `lidar`; docs/world.md); none by default.
  std::optional<world::LidarConfig> lidar;
  /// `hardware: ros2` (followers and standalone robots): a real robot (docs/ros2.md).
  Hardware hardware = Hardware::none;
  /// s: a real robot whose newest odometry is older than this (from t = 0 until its first one)
  /// is lost: it stops, as a robot stopped by a fault. @pre > 0 (checked with hardware only).
  double hardware_timeout = 1.0;
  /// m/s and rad/s: fleetform's own limit of the (v, omega) sent to a real robot (its base's top
  /// speeds); a command beyond it is scaled down along its own curvature (docs/ros2.md "Real
  /// robots"). None: no limit. @pre finite and > 0 when set (checked with hardware only).
  std::optional<double> hardware_max_speed;
  std::optional<double> hardware_max_turn_rate;
};

/// What leads a formation (scenario key `leader.type`).
enum class LeaderType {
  robot,          // a physical robot with dynamics (and optionally EKF-SLAM)
  virtual_point,  // a point moving along the path, with no body ("virtual" in scenario files)
};
}  // namespace fleetform::scenario

template <>
struct fleetform::EnumNames<fleetform::scenario::LeaderType> {
  static constexpr std::array values = {
      std::pair{scenario::LeaderType::robot, std::string_view("robot")},
      std::pair{scenario::LeaderType::virtual_point, std::string_view("virtual")}};
};

namespace fleetform::scenario {

struct LeaderSpec {
  LeaderType type = LeaderType::robot;
  RobotSpec robot;  // for `virtual`, only start and path are used
  slam::SlamConfig slam;
  /// Goals reached by planning instead of a path (docs/navigation.md); none by default.
  std::optional<NavigationConfig> navigation;
};

using Obstacle = CircleObstacle;

struct LandmarkField {  // seeded generation of landmarks in a rectangle (added to `landmarks`)
  int count = 0;
  Vec2 min_corner = Vec2::Zero();
  Vec2 max_corner = Vec2::Zero();
  double min_separation = 1.0;
};

/// The world of a scenario (docs/scenario.md "World"). The file's `world.obstacles` list holds
/// discs, polygons and walls in any order: the discs are `obstacles` (the followers' field treats
/// them as circles, as it always has), the polygons and walls are `shapes`, each in file order.
/// Keys of validation errors number them discs first, then shapes (`world.obstacles[k]`); the
/// file reader places them at their entries in the file.
struct World {
  std::vector<Vec2> landmarks;
  LandmarkField generate_landmarks;
  std::vector<Obstacle> obstacles;
  std::vector<world::ObstacleConfig> shapes;  // kind polygon or wall
  std::optional<world::Bounds> bounds;        // an outer wall: outside it is solid
  /// A ROS map_server YAML file (absolute once read from a scenario file: a relative `world.map`
  /// is taken relative to the scenario file); empty: no map.
  std::string map;
};

/// Copies of the whole formation (leader, its path and followers) laid out on a grid: a fleet of
/// several formations ("formations of formations"), e.g. 250 squads of 4 = 1,000 followers.
struct Squads {
  int count = 1;
  int columns = 1;
  Vec2 offset = Vec2(12.0, 12.0);  // m between neighbouring copies (x: along a row, y: across)
};

struct OutputOptions {
  bool plots = true;
  bool replay = true;
  bool robots_csv = true;
  int robots_every = 1;  // robots.csv at every k-th log tick only, t = 0 first (>= 1)
  int nn_every = 1;      // nn.csv likewise (>= 1)
  /// scans.csv (the lidar scans) at every k-th log tick (>= 1); no scans.csv when not given.
  std::optional<int> scans_every = std::nullopt;
  /// learned_map_history.csv (a navigating leader's learned grid as it grows): a snapshot at the
  /// first log tick of every map_every_s seconds when the grid changed (finite, >= 0; 0: none);
  /// kDefaultMapEvery_s when not given (not given: not written back, so scenario.yaml files of
  /// runs that do not set it keep their bytes).
  std::optional<double> map_every_s = std::nullopt;
  static constexpr double kDefaultMapEvery_s = 1.0;
  double map_every_or_default_s() const { return map_every_s.value_or(kDefaultMapEvery_s); }
};

/// What happens to a robot at a fault (scenario key `faults[i].kind`).
enum class FaultKind {
  stop,    // halts where it is and stays a body the others avoid
  remove,  // leaves the world
  join,    // enters the world at its start pose (absent until then)
  lost,    // a real robot (`hardware: ros2`) whose odometry stopped: treated as `stop`; reported
           // by the run, never scheduled in `faults`
};
}  // namespace fleetform::scenario

template <>
struct fleetform::EnumNames<fleetform::scenario::FaultKind> {
  static constexpr std::array values = {
      std::pair{scenario::FaultKind::stop, std::string_view("stop")},
      std::pair{scenario::FaultKind::remove, std::string_view("remove")},
      std::pair{scenario::FaultKind::join, std::string_view("join")},
      std::pair{scenario::FaultKind::lost, std::string_view("lost")}};
};

namespace fleetform::scenario {

/// A robot fault at a given time (docs/scenario.md, "Faults").
struct Fault {
  std::string robot;  // a robot's name (leader, follower1, ...; squads: follower1-2, ...)
  double at = 0.0;    // s
  FaultKind kind = FaultKind::stop;
  std::string successor;  // leader faults: the follower that takes over the leader's path
};

struct Scenario {
  std::string name = "unnamed";
  std::string description;
  double duration = 60.0;  // s
  std::uint64_t seed = 1;
  TimeSteps dt;
  model::RobotParams robot;  // defaults for every robot
  ControlConfig control;     // defaults for every robot
  std::optional<LeaderSpec> leader;
  std::vector<RobotSpec> followers;
  formation::FormationConfig formation;
  std::vector<RobotSpec> robots;  // standalone robots (no formation), each with its own path
  Squads squads;
  World world;
  OutputOptions output;
  std::vector<Fault> faults;
  /// The leader's broadcast to its followers (ideal by default).
  formation::CommunicationConfig communication;
};

/// A problem found while loading, with its place in the file.
struct Diagnostic {
  std::string file;
  int line = 0;     // 1-based; 0 when unknown
  int column = 0;   // 1-based
  std::string key;  // full key path, e.g. "followers[2].mass"
  std::string message;
  std::string to_string() const;  // "file:line:column: key: message"
};

/// Thrown by load_scenario with every problem found in one pass.
class ScenarioError : public std::runtime_error {
 public:
  explicit ScenarioError(std::vector<Diagnostic> diagnostics);
  const std::vector<Diagnostic>& diagnostics() const { return diagnostics_; }

 private:
  std::vector<Diagnostic> diagnostics_;
};

/// Parses, resolves and validates YAML text. `file` names the source in messages.
/// Returns the scenario, or throws ScenarioError listing every problem.
Scenario parse_scenario(const std::string& yaml_text, const std::string& file);
/// Reads a file, or a built-in scenario when `name_or_path` names one and no such file exists.
Scenario load_scenario(const std::string& name_or_path);
/// Every problem of a scenario however it was made (e.g. built or edited in code), with its key
/// path (`followers[1].mass`) and message; `file` is the scenario's name and no line is known.
/// Empty when the scenario is valid. load_scenario and parse_scenario apply the same checks.
std::vector<Diagnostic> validate(const Scenario& scenario);
/// Like parse_scenario but returns the diagnostics instead of throwing (empty = valid).
std::vector<Diagnostic> check_scenario(const std::string& yaml_text, const std::string& file);

/// The fully resolved scenario as YAML (every default filled in); parse_scenario of it gives back
/// the same scenario.
std::string to_yaml(const Scenario& scenario);

/// The geometry of `world` as the world library takes it: the discs (when `with_discs`), then the
/// shapes, and the bounds.
world::WorldConfig world_config(const World& world, bool with_discs);
/// The static geometry of `world` (its map loaded), for distance queries and ray casts. Without
/// discs it is what the followers' field adds to its circles (polygons, walls, bounds, map).
/// @throws world::MapError when the map cannot be read, std::invalid_argument for a geometry that
///         world::validate refuses (validate(scenario) reports both).
world::World build_world(const World& world, bool with_discs);

struct BuiltinScenario {
  std::string name;
  std::string description;
  std::string yaml;
};
const std::vector<BuiltinScenario>& builtin_scenarios();
const BuiltinScenario* find_builtin(const std::string& name);
inline constexpr const char* kDefaultScenario = "paper-fig6";

}  // namespace fleetform::scenario
