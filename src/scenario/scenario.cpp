// Scenario loading: YAML -> resolved, validated Scenario, with every problem reported at its line
// and column in one pass (docs/scenario.md).
#include "fleetform/scenario/scenario.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "data_dirs.hpp"
#include "fields.hpp"
#include "fleetform/model/plant.hpp"
#include "fleetform/scenario/yaml_archive.hpp"
#include "fleetform/scenario/yaml_file.hpp"
#include "follower_generator.hpp"
#include "validate.hpp"

namespace fleetform::scenario {

std::string Diagnostic::to_string() const {
  std::ostringstream out;
  out << file;
  if (line > 0) out << ":" << line << ":" << column;
  out << ": ";
  if (!key.empty()) out << key << ": ";
  out << message;
  return out.str();
}

namespace {
std::string join_messages(const std::vector<Diagnostic>& diagnostics) {
  std::string text;
  for (const Diagnostic& d : diagnostics) {
    if (!text.empty()) text += "\n";
    text += d.to_string();
  }
  return text;
}
}  // namespace

ScenarioError::ScenarioError(std::vector<Diagnostic> diagnostics)
    : std::runtime_error(join_messages(diagnostics)), diagnostics_(std::move(diagnostics)) {}

void TimeSteps::validate(ConfigErrors& errors) const {
  auto positive = [&](double value, const char* key) {
    if (!(std::isfinite(value) && value > 0.0)) errors.push_back({key, "must be > 0 s"});
  };
  positive(physics, "physics");
  positive(control, "control");
  positive(log, "log");
  // Each period must be a whole number of the finer one (torques are held over whole physics
  // steps, rows are written on control ticks).
  // The ratios are step counts the engine holds in 64-bit integers (limits: docs/scenario.md).
  auto multiple = [&](double coarse, double fine, const char* key, const std::string& coarse_name,
                      const std::string& fine_name, double limit) {
    if (!(std::isfinite(coarse) && coarse > 0 && std::isfinite(fine) && fine > 0)) return;
    const double ratio = coarse / fine;
    if (coarse < fine) {
      errors.push_back({key, coarse_name + " must be >= " + fine_name});
    } else if (!(ratio <= limit)) {
      errors.push_back({key, "too many steps: " + coarse_name + " / " + fine_name + " = " +
                                 format_number(ratio) + "; the limit is " + format_number(limit)});
    } else if (std::abs(ratio - std::round(ratio)) > 1e-9 * ratio) {
      errors.push_back({key, coarse_name + " must be an integer multiple of " + fine_name});
    }
  };
  multiple(control, physics, "control", "dt.control", "dt.physics", kMaxPhysicsSteps);
  multiple(log, control, "log", "dt.log", "dt.control", kMaxControlTicks);
}

namespace {

struct Defaults {
  model::RobotParams robot;
  std::optional<world::LidarConfig> lidar;  // robot.lidar
  ControlConfig control;
  YAML::Node nominal_node;  // control.nominal at the top level (overrides of the true params)
};

/// The value of `key` in `map`, or an undefined node. (yaml-cpp returns an invalid "zombie" node
/// for a missing key, on which Type() and Mark() throw; an undefined node is safe to query.)
YAML::Node child_of(const YAML::Node& map, const char* key) {
  if (!map.IsDefined() || !map.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  const YAML::Node& const_map = map;
  const YAML::Node child = const_map[key];
  if (!child.IsDefined()) return YAML::Node(YAML::NodeType::Undefined);
  return child;
}

/// Applies `control: {kinematic, dynamic, nominal}` of an entry (or of the defaults) onto config.
void read_control(const YAML::Node& node, const std::string& path, DiagnosticSink& sink,
                  ControlConfig& config, const model::RobotParams& true_params,
                  const YAML::Node& default_nominal) {
  config.nominal = true_params;
  if (default_nominal.IsDefined() && default_nominal.IsMap()) {
    DiagnosticSink silent(sink.file());  // reported once, where the defaults are read
    YamlReader nominal(default_nominal, "", silent);
    fields(nominal, config.nominal);
  }
  if (!node.IsDefined() || node.IsNull()) return;
  YamlReader reader(node, path, sink);
  if (!reader.ok()) return;
  reader("kinematic", config.kinematic);
  reader("dynamic", config.dynamic);
  reader("source", config.source);
  reader("command_timeout", config.command_timeout);
  reader.skip("nominal");
  const YAML::Node nominal_node = child_of(node, "nominal");
  if (nominal_node.IsDefined() && !nominal_node.IsNull()) {
    reader.read_into(nominal_node, reader.join("nominal"), config.nominal);
  }
  reader.finish();
}

/// Reads the keys common to every robot entry (leader, followers, robots) from `reader`:
/// name, start, path, control and any robot parameter overriding the defaults.
RobotSpec read_robot_entry(YamlReader& reader, const Defaults& defaults, bool with_path) {
  RobotSpec spec;
  spec.params = defaults.robot;
  spec.control = defaults.control;
  spec.lidar = defaults.lidar;
  reader("name", spec.name);
  reader("start", spec.start);
  if (with_path) reader("path", spec.path);
  fields(reader, spec.params);
  reader("lidar", spec.lidar);
  reader.skip("control");
  if (!reader.ok()) return spec;
  read_control(child_of(reader.node(), "control"), reader.join("control"), reader.sink(),
               spec.control, spec.params, defaults.nominal_node);
  if (spec.path) {
    const YAML::Node path_node = child_of(reader.node(), "path");
    // `path: {waypoints: [...], speed: ...}` without a type means a waypoint path; a hold
    // without a centre holds the robot's start control point.
    if (!child_of(path_node, "type").IsDefined() && !spec.path->waypoints.empty()) {
      spec.path->type = reference::PathType::waypoints;
    }
    if (spec.path->type == reference::PathType::hold &&
        !child_of(path_node, "center").IsDefined()) {
      model::RobotState start{spec.start.x(), spec.start.y(), spec.start.z(), 0.0, 0.0};
      spec.path->center = model::control_point(start, spec.params.lookahead);
    }
  }
  return spec;
}

/// `robot:` and `control:` at the top level: the defaults every robot entry starts from.
Defaults read_defaults(YamlReader& top, const YAML::Node& root, DiagnosticSink& sink) {
  Defaults defaults;
  top.skip("robot");
  const YAML::Node robot_node = child_of(root, "robot");
  if (robot_node.IsDefined() && !robot_node.IsNull()) {
    YamlReader reader(robot_node, "robot", sink);
    if (reader.ok()) {
      fields(reader, defaults.robot);
      reader("lidar", defaults.lidar);
      reader.finish();
    }
  }
  top.skip("control");
  const YAML::Node control_node = child_of(root, "control");
  defaults.nominal_node = child_of(control_node, "nominal");
  // kinematic/dynamic are read here once; the nominal overrides are applied per robot.
  read_control(control_node, "control", sink, defaults.control, defaults.robot, YAML::Node());
  return defaults;
}

std::optional<LeaderSpec> read_leader(YamlReader& top, const YAML::Node& root,
                                      const Defaults& defaults, DiagnosticSink& sink) {
  top.skip("leader");
  const YAML::Node leader_node = child_of(root, "leader");
  if (!leader_node.IsDefined() || leader_node.IsNull()) return std::nullopt;
  YamlReader reader(leader_node, "leader", sink);
  LeaderSpec leader;
  reader("type", leader.type);
  reader("slam", leader.slam);
  reader("navigation", leader.navigation);
  leader.robot = read_robot_entry(reader, defaults, /*with_path=*/true);
  reader.finish();
  if (leader.robot.name.empty()) leader.robot.name = "leader";
  return leader;
}

/// `followers:` or `robots:`: a list of robot entries, named `<prefix><n>` when unnamed.
std::vector<RobotSpec> read_entries(YamlReader& top, const YAML::Node& root, const char* key,
                                    bool with_path, const char* prefix, const Defaults& defaults,
                                    DiagnosticSink& sink) {
  std::vector<RobotSpec> out;
  top.skip(key);
  const YAML::Node list = child_of(root, key);
  if (!list.IsDefined() || list.IsNull()) return out;
  if (!list.IsSequence()) {
    sink.report(list.Mark(), key, "expected a list of robot entries");
    return out;
  }
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string path = std::string(key) + "[" + std::to_string(i) + "]";
    YamlReader reader(list[i], path, sink);
    RobotSpec spec = read_robot_entry(reader, defaults, with_path);
    // A real robot (docs/ros2.md "Real robots"): followers and standalone robots only.
    reader("hardware", spec.hardware);
    reader("hardware_timeout", spec.hardware_timeout);
    reader("hardware_max_speed", spec.hardware_max_speed);
    reader("hardware_max_turn_rate", spec.hardware_max_turn_rate);
    reader.finish();
    if (spec.name.empty()) spec.name = prefix + std::to_string(i + 1);
    out.push_back(std::move(spec));
  }
  return out;
}

/// Where a relative `world.map` is read from: beside the scenario file, else (a built-in
/// scenario, whose text has no folder) in the first of builtin_data_dirs() that holds it
/// (data_dirs.hpp); beside the file when none does, for the error message.
std::string resolve_map_path(const std::string& map, const std::string& scenario_file) {
  namespace fs = std::filesystem;
  if (map.empty()) return map;
  fs::path path(map);
  if (path.is_relative()) {
    const fs::path beside = fs::path(scenario_file).parent_path() / path;
    std::error_code error;
    path = beside;
    if (!fs::exists(beside, error)) {
      for (const fs::path& dir : builtin_data_dirs()) {
        if (fs::exists(dir / map, error)) {
          path = dir / map;
          break;
        }
      }
    }
  }
  std::error_code error;
  const fs::path absolute = fs::absolute(path, error);
  return (error ? path : absolute).lexically_normal().string();
}

/// One entry of `world.obstacles`: `{center, radius}`, `{polygon: [...]}` or
/// `{wall: [...], thickness}`. Returns false for a disc (read into `disc`), true for a shape.
bool read_obstacle(YamlReader& world_reader, const YAML::Node& node, const std::string& key,
                   Obstacle& disc, world::ObstacleConfig& shape) {
  const bool polygon = child_of(node, "polygon").IsDefined();
  const bool wall = child_of(node, "wall").IsDefined();
  if (!polygon && !wall) {
    world_reader.read_into(node, key, disc);
    return false;
  }
  YamlReader reader(node, key, world_reader.sink());
  shape.kind = polygon ? world::ObstacleKind::polygon : world::ObstacleKind::wall;
  if (polygon && wall) {
    world_reader.sink().report(node.Mark(), key, "an obstacle is a polygon or a wall, not both");
  }
  if (polygon) {
    reader("polygon", shape.points);
  } else {
    reader("wall", shape.points);
    reader("thickness", shape.thickness_m);
  }
  reader.finish();
  return true;
}

/// `world:`. `file_index` gets, for the discs and then the shapes, each one's index in the file's
/// `world.obstacles` list (validation numbers them in that order; see World).
World read_world(YamlReader& top, const YAML::Node& root, DiagnosticSink& sink,
                 std::vector<std::size_t>& file_index) {
  World world;
  top.skip("world");
  const YAML::Node world_node = child_of(root, "world");
  if (!world_node.IsDefined() || world_node.IsNull()) return world;
  YamlReader reader(world_node, "world", sink);
  reader("landmarks", world.landmarks);
  reader("generate_landmarks", world.generate_landmarks);
  reader.skip("bounds");
  const YAML::Node bounds = child_of(world_node, "bounds");
  if (bounds.IsDefined()) {
    std::vector<Vec2> corners;
    read_value(bounds, "world.bounds", sink, corners);
    if (corners.size() == 2) {
      world.bounds = world::Bounds{corners[0], corners[1]};
    } else {
      sink.report(bounds.Mark(), "world.bounds", "expected [[xmin, ymin], [xmax, ymax]]");
    }
  }
  reader("map", world.map);
  world.map = resolve_map_path(world.map, sink.file());
  reader.skip("obstacles");
  const YAML::Node obstacles = child_of(world_node, "obstacles");
  std::vector<std::size_t> shape_index;
  if (obstacles.IsDefined() && !obstacles.IsNull()) {
    if (!obstacles.IsSequence()) {
      sink.report(obstacles.Mark(), "world.obstacles",
                  "expected a list of {center, radius}, {polygon} or {wall, thickness}");
    } else {
      for (std::size_t i = 0; i < obstacles.size(); ++i) {
        Obstacle disc;
        world::ObstacleConfig shape;
        if (read_obstacle(reader, obstacles[i], "world.obstacles[" + std::to_string(i) + "]", disc,
                          shape)) {
          world.shapes.push_back(std::move(shape));
          shape_index.push_back(i);
        } else {
          world.obstacles.push_back(disc);
          file_index.push_back(i);
        }
      }
    }
  }
  file_index.insert(file_index.end(), shape_index.begin(), shape_index.end());
  reader.finish();
  return world;
}

/// A validation key `world.obstacles[k]...` (discs, then shapes) as the file numbers it.
std::string file_obstacle_key(const std::string& key, const std::vector<std::size_t>& file_index) {
  static const std::string prefix = "world.obstacles[";
  if (key.rfind(prefix, 0) != 0) return key;
  const std::size_t close = key.find(']', prefix.size());
  if (close == std::string::npos) return key;
  const std::size_t k = std::stoull(key.substr(prefix.size(), close - prefix.size()));
  if (k >= file_index.size()) return key;
  return prefix + std::to_string(file_index[k]) + key.substr(close);
}

/// The one map of a scenario text, or false with the problem reported: a syntax error, a second
/// document, an unterminated quote or an empty text.
bool load_root(const std::string& yaml_text, DiagnosticSink& sink, YAML::Node& root) {
  try {
    if (!load_single_document(yaml_text, sink, root)) return false;
  } catch (const YAML::Exception& e) {
    report_syntax_error(e, yaml_text, sink);
    return false;
  }
  if (report_unterminated_quote(root, yaml_text, sink)) return false;
  if (root.IsNull()) {
    sink.report(YAML::Mark(), "", "the scenario is empty");
    return false;
  }
  return true;
}

/// `followers:` as a list of robot entries, or as a generator (a map) of that list. A generator
/// needs the formation, so it runs after `formation` is read: the returned generator.
std::optional<FollowerGenerator> read_followers(YamlReader& top, const YAML::Node& root,
                                                const Defaults& defaults, Scenario& sc,
                                                DiagnosticSink& sink) {
  const YAML::Node follower_node = child_of(root, "followers");
  if (!follower_node.IsDefined() || !follower_node.IsMap()) {
    sc.followers = read_entries(top, root, "followers", false, "follower", defaults, sink);
    return std::nullopt;
  }
  top.skip("followers");
  FollowerGenerator generator;
  YamlReader reader(follower_node, "followers", sink);
  fields(reader, generator);
  reader.finish();
  return generator;
}

/// The followers a `followers:` generator makes, with the defaults of every robot entry.
void generate(const FollowerGenerator& generator, const YAML::Node& root, const Defaults& defaults,
              Scenario& sc, DiagnosticSink& sink) {
  const YAML::Node follower_node = child_of(root, "followers");
  ConfigErrors errors;
  generator.validate(errors);
  for (const ConfigError& e : errors) {
    sink.report(locate(follower_node, e.key), "followers." + e.key, e.message);
  }
  if (!errors.empty()) return;
  RobotSpec entry;
  entry.params = defaults.robot;
  entry.control = defaults.control;
  entry.lidar = defaults.lidar;
  try {
    sc.followers = generate_followers(generator, sc, entry);
  } catch (const std::exception& e) {
    sink.report(follower_node.Mark(), "followers", e.what());
  }
}

std::vector<Fault> read_faults(YamlReader& top, const YAML::Node& root, DiagnosticSink& sink) {
  std::vector<Fault> out;
  top.skip("faults");
  const YAML::Node faults = child_of(root, "faults");
  if (!faults.IsDefined() || faults.IsNull()) return out;
  if (!faults.IsSequence()) {
    sink.report(faults.Mark(), "faults", "expected a list of {robot, at, kind}");
    return out;
  }
  for (std::size_t i = 0; i < faults.size(); ++i) {
    Fault f;
    const std::string key = "faults[" + std::to_string(i) + "]";
    // Fault::at has a default for faults built in code; a file states when.
    if (faults[i].IsMap() && !child_of(faults[i], "at").IsDefined()) {
      sink.report(faults[i].Mark(), key + ".at", "missing: a fault needs the time `at` (s)");
    }
    top.read_into(faults[i], key, f);
    out.push_back(f);
  }
  return out;
}

/// Every key of the top level, in the order their values depend on one another.
/// `obstacle_file_index` gets, per obstacle of sc.world, its position in the file's list.
void read_sections(YamlReader& top, const YAML::Node& root, Scenario& sc, DiagnosticSink& sink,
                   std::vector<std::size_t>& obstacle_file_index) {
  top("name", sc.name);
  top("description", sc.description);
  top("duration", sc.duration);
  top("seed", sc.seed);
  top("dt", sc.dt);
  const Defaults defaults = read_defaults(top, root, sink);
  sc.robot = defaults.robot;
  sc.control = defaults.control;
  sc.leader = read_leader(top, root, defaults, sink);
  const std::optional<FollowerGenerator> generator = read_followers(top, root, defaults, sc, sink);
  sc.robots = read_entries(top, root, "robots", true, "robot", defaults, sink);
  top("formation", sc.formation);
  if (generator) generate(*generator, root, defaults, sc, sink);
  top("squads", sc.squads);
  sc.world = read_world(top, root, sink, obstacle_file_index);
  top("output", sc.output);
  top("communication", sc.communication);
  sc.faults = read_faults(top, root, sink);
  top.finish();
}

Scenario parse_checked(const std::string& yaml_text, DiagnosticSink& sink) {
  Scenario sc;
  YAML::Node root;
  if (!load_root(yaml_text, sink, root)) return sc;
  YamlReader top(root, "", sink);
  if (!top.ok()) return sc;
  std::vector<std::size_t> obstacle_file_index;
  read_sections(top, root, sc, sink, obstacle_file_index);
  // The values are read: the same checks as for a scenario built in code, placed in the file.
  for (const ConfigError& e : validation_errors(sc)) {
    const std::string key = file_obstacle_key(e.key, obstacle_file_index);
    sink.report(locate(root, key), key, e.message);
  }
  return sc;
}

}  // namespace

Scenario parse_scenario(const std::string& yaml_text, const std::string& file) {
  DiagnosticSink sink(file);
  Scenario sc = parse_checked(yaml_text, sink);
  if (!sink.diagnostics().empty()) throw ScenarioError(sink.diagnostics());
  return sc;
}

std::vector<Diagnostic> check_scenario(const std::string& yaml_text, const std::string& file) {
  DiagnosticSink sink(file);
  parse_checked(yaml_text, sink);
  return sink.diagnostics();
}

Scenario load_scenario(const std::string& name_or_path) {
  const BuiltinScenario* builtin = find_builtin(name_or_path);
  // A folder named like a built-in (say, a run folder -o paper-fig5a) does not hide it.
  if (!builtin || !std::filesystem::is_directory(name_or_path)) {
    if (const auto text = read_yaml_file(name_or_path)) return parse_scenario(*text, name_or_path);
  }
  if (builtin) return parse_scenario(builtin->yaml, "builtin:" + builtin->name);
  Diagnostic d;
  d.file = name_or_path;
  d.message = "no such file and no built-in scenario of that name (see `fleetform list`)";
  throw ScenarioError({d});
}

namespace {
void write_robot_entry(YamlWriter& w, const RobotSpec& spec, bool with_path) {
  YAML::Emitter& out = w.emitter();
  w("name", spec.name);
  w("start", spec.start);
  if (with_path && spec.path) w("path", *spec.path);
  model::RobotParams params = spec.params;
  fields(w, params);
  w("lidar", spec.lidar);  // only with a lidar
  if (spec.hardware !=
      Hardware::none) {  // only for real robots: other runs' files stay as they were
    w("hardware", spec.hardware);
    w("hardware_timeout", spec.hardware_timeout);
    w("hardware_max_speed", spec.hardware_max_speed);  // only when set
    w("hardware_max_turn_rate", spec.hardware_max_turn_rate);
  }
  out << YAML::Key << "control" << YAML::Value << YAML::BeginMap;
  w("kinematic", spec.control.kinematic);
  w("dynamic", spec.control.dynamic);
  w("nominal", spec.control.nominal);
  // Written only when set, so that the scenario.yaml of every other run stays as it was.
  if (spec.control.source != ReferenceSource::path) {
    w("source", spec.control.source);
    w("command_timeout", spec.control.command_timeout);
  }
  out << YAML::EndMap;
}
}  // namespace

std::string to_yaml(const Scenario& sc) {
  YAML::Emitter out;
  YamlWriter w(out);
  out << YAML::BeginMap;
  w("name", sc.name);
  w("description", sc.description);
  w("duration", sc.duration);
  w("seed", sc.seed);
  w("dt", sc.dt);
  w("robot", sc.robot);
  out << YAML::Key << "control" << YAML::Value << YAML::BeginMap;
  w("kinematic", sc.control.kinematic);
  w("dynamic", sc.control.dynamic);
  out << YAML::EndMap;
  if (sc.leader) {
    out << YAML::Key << "leader" << YAML::Value << YAML::BeginMap;
    w("type", sc.leader->type);
    write_robot_entry(w, sc.leader->robot, true);
    w("slam", sc.leader->slam);
    w("navigation", sc.leader->navigation);  // only with navigation
    out << YAML::EndMap;
  }
  auto entries = [&](const char* key, const std::vector<RobotSpec>& list, bool with_path) {
    if (list.empty()) return;
    out << YAML::Key << key << YAML::Value << YAML::BeginSeq;
    for (const RobotSpec& spec : list) {
      out << YAML::BeginMap;
      write_robot_entry(w, spec, with_path);
      out << YAML::EndMap;
    }
    out << YAML::EndSeq;
  };
  entries("followers", sc.followers, false);
  entries("robots", sc.robots, true);
  w("formation", sc.formation);
  w("squads", sc.squads);
  out << YAML::Key << "world" << YAML::Value << YAML::BeginMap;
  w("landmarks", sc.world.landmarks);
  w("generate_landmarks", sc.world.generate_landmarks);
  if (sc.world.bounds) {
    w("bounds", std::vector<Vec2>{sc.world.bounds->min, sc.world.bounds->max});
  }
  if (!sc.world.map.empty()) w("map", sc.world.map);
  out << YAML::Key << "obstacles" << YAML::Value << YAML::BeginSeq;
  for (const Obstacle& o : sc.world.obstacles) w.write(o);
  for (const world::ObstacleConfig& o : sc.world.shapes) {
    const bool polygon = o.kind == world::ObstacleKind::polygon;
    out << YAML::BeginMap;
    w(polygon ? "polygon" : "wall", o.points);
    if (!polygon) w("thickness", o.thickness_m);
    out << YAML::EndMap;
  }
  out << YAML::EndSeq << YAML::EndMap;
  w("output", sc.output);
  w("communication", sc.communication);
  out << YAML::Key << "faults" << YAML::Value << YAML::BeginSeq;
  for (const Fault& f : sc.faults) w.write(f);
  out << YAML::EndSeq;
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

}  // namespace fleetform::scenario
