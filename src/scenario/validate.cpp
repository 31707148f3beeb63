// Validation of a whole scenario, however it was made (read from YAML or built in code): every
// component's own validate() under its key path, the numbers every component leaves unchecked
// (non-finite or beyond the limits of validate.hpp), then the checks that span components:
// sizes and tick counts that must fit before anything is allocated or run.
#include "validate.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <type_traits>

#include "fields.hpp"
#include "fleetform/formation/formation_config.hpp"
#include "fleetform/scenario/scenario.hpp"

namespace fleetform::scenario {

std::string format_number(double value) {
  if (std::isinf(value)) return value > 0 ? "over 1e308" : "below -1e308";
  char buffer[32];
  if (std::abs(value) >= 1e6) {
    std::snprintf(buffer, sizeof buffer, "%.3g", value);
    std::string text(buffer);
    const std::size_t e = text.find("e+");
    if (e != std::string::npos) {
      std::size_t digits = e + 2;
      while (digits + 1 < text.size() && text[digits] == '0') ++digits;
      text = text.substr(0, e + 1) + text.substr(digits);
    }
    return text;
  }
  std::snprintf(buffer, sizeof buffer, "%.6g", value);
  return buffer;
}

namespace {

std::string index_key(const std::string& key, std::size_t i) {
  return key + "[" + std::to_string(i) + "]";
}

/// True if an error is already reported at `key` or at a key that holds it ("waypoints" holds
/// "waypoints[2]", "network" holds "network.hidden"): one message per problem.
bool covered(const ConfigErrors& errors, const std::string& key) {
  for (const ConfigError& e : errors) {
    if (key.compare(0, e.key.size(), e.key) != 0) continue;
    if (key.size() == e.key.size() || key[e.key.size()] == '.' || key[e.key.size()] == '[') {
      return true;
    }
  }
  return false;
}

void add_unless_covered(ConfigErrors& errors, const std::string& key, std::string message) {
  if (!covered(errors, key)) errors.push_back({key, std::move(message)});
}

bool within(double value, double limit) {
  return std::isfinite(value) && std::abs(value) <= limit;
}
bool within(const Vec2& v, double limit) {
  return within(v.x(), limit) && within(v.y(), limit);
}
bool within(const Vec3& v, double limit) {
  return within(v.x(), limit) && within(v.y(), limit) && within(v.z(), limit);
}

std::string number_problem(double limit, const char* unit) {
  return "must be finite and within +-" + format_number(limit) + unit;
}

/// The message of a number that is not finite (.inf, .nan): a bound such as "must be > 0 kg"
/// would not say what is wrong with it.
const std::string kNotFinite = "must be finite (not .inf or .nan)";
std::string number_problem(bool finite) {
  return finite ? number_problem(kMaxMagnitude, "") : kNotFinite;
}
bool finite(const Vec2& v) {
  return std::isfinite(v.x()) && std::isfinite(v.y());
}
bool finite(const Vec3& v) {
  return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z());
}

/// Checks a number read from the file (or set in code) that no validate() bounds: finite and
/// within kMaxMagnitude. Drives the same field lists as the YAML reader and writer.
class NumberCheck {
 public:
  NumberCheck(ConfigErrors& errors, std::string prefix)
      : errors_(errors), prefix_(std::move(prefix)) {}

  void operator()(const char* key, double& value) {
    check(path(key), within(value, kMaxMagnitude), std::isfinite(value));
  }
  void operator()(const char* key, Vec2& value) {
    check(path(key), within(value, kMaxMagnitude), finite(value));
  }
  void operator()(const char* key, Vec3& value) {
    check(path(key), within(value, kMaxMagnitude), finite(value));
  }
  void operator()(const char* key, std::vector<Vec2>& points) {
    for (std::size_t i = 0; i < points.size(); ++i) {
      check(index_key(path(key), i), within(points[i], kMaxMagnitude), finite(points[i]));
    }
  }
  template <class T>
  requires requires(NumberCheck& check, T& value) { fields(check, value); }
  void operator()(const char* key, T& value) {
    NumberCheck sub(errors_, path(key));
    fields(sub, value);
  }
  template <class T>
  void operator()(const char* key, std::optional<T>& value) {
    if (value) (*this)(key, *value);
  }
  template <class T>
  void operator()(const char*, T&) {}  // integers, flags, texts and choices: checked elsewhere
  void skip(const char*) {}

 private:
  std::string path(const char* key) const { return prefix_.empty() ? key : prefix_ + "." + key; }
  void check(const std::string& key, bool ok, bool is_finite) {
    if (!ok) add_unless_covered(errors_, key, number_problem(is_finite));
  }
  ConfigErrors& errors_;
  std::string prefix_;
};

/// Every number of a controller's keys (nested maps and lists too).
void check_param_numbers(const control::ControllerParams& value, const std::string& key,
                         ConfigErrors& errors) {
  if (value.is_object()) {
    for (const auto& [k, item] : value.items()) {
      check_param_numbers(item, key.empty() ? k : key + "." + k, errors);
    }
  } else if (value.is_array()) {
    for (std::size_t i = 0; i < value.size(); ++i) {
      check_param_numbers(value[i], index_key(key, i), errors);
    }
  } else if (value.is_number() && !within(value.get<double>(), kMaxMagnitude)) {
    add_unless_covered(errors, key, number_problem(std::isfinite(value.get<double>())));
  }
}

/// value.validate()'s errors and then those of its numbers, with keys relative to `value`.
/// A number that is not finite is reported as such first; value.validate()'s error at the same
/// key (its bound, which .nan fails too) is then left out.
template <class T>
ConfigErrors errors_of(const T& value) {
  ConfigErrors own, numbers;
  value.validate(own);
  if constexpr (std::is_same_v<T, control::DynamicControllerConfig>) {
    check_param_numbers(value.params, "", numbers);
  } else {
    NumberCheck check(numbers, "");
    fields(check, const_cast<T&>(value));  // field lists take T&; the check only reads
  }
  ConfigErrors not_finite, errors;
  for (const ConfigError& e : numbers) {
    if (e.message == kNotFinite) not_finite.push_back(e);
  }
  for (ConfigError& e : own) {
    if (!covered(not_finite, e.key)) errors.push_back(std::move(e));
  }
  for (ConfigError& e : numbers) add_unless_covered(errors, e.key, std::move(e.message));
  return errors;
}

bool contains(const ConfigErrors& list, const ConfigError& e) {
  for (const ConfigError& a : list) {
    if (a.key == e.key && a.message == e.message) return true;
  }
  return false;
}

/// Appends `own` under `prefix`, except the errors in `inherited` (reported once, where the
/// defaults are, instead of once per robot that inherits them).
void append_under(ConfigErrors own, const std::string& prefix, ConfigErrors& errors,
                  const ConfigErrors* inherited = nullptr) {
  for (ConfigError& e : own) {
    if (inherited && contains(*inherited, e)) continue;
    e.key = prefix.empty() ? e.key : e.key.empty() ? prefix : prefix + "." + e.key;
    errors.push_back(std::move(e));
  }
}

template <class T>
void validate_under(const T& value, const std::string& prefix, ConfigErrors& errors,
                    const ConfigErrors* inherited = nullptr) {
  append_under(errors_of(value), prefix, errors, inherited);
}

/// The defaults' own errors, which robot entries do not repeat.
struct Inherited {
  ConfigErrors robot, kinematic, dynamic, nominal;
};

/// Points and lengths of a path in the world.
void check_path(const reference::PathConfig& path, const std::string& prefix,
                ConfigErrors& errors) {
  ConfigErrors own = errors_of(path);
  for (std::size_t i = 0; i < path.waypoints.size(); ++i) {
    if (!within(path.waypoints[i], kMaxPosition)) {
      add_unless_covered(own, index_key("waypoints", i), number_problem(kMaxPosition, " m"));
    }
  }
  if (!within(path.center, kMaxPosition)) {
    add_unless_covered(own, "center", number_problem(kMaxPosition, " m"));
  }
  if (!within(path.radius, kMaxPosition)) {
    add_unless_covered(own, "radius", number_problem(kMaxPosition, " m"));
  }
  if (!within(path.corner_radius, kMaxPosition)) {
    add_unless_covered(own, "corner_radius", number_problem(kMaxPosition, " m"));
  }
  append_under(std::move(own), prefix, errors);
}

void validate_entry(const RobotSpec& spec, const std::string& prefix, const Inherited& inherited,
                    ConfigErrors& errors) {
  require(
      errors, within(spec.start, kMaxPosition), prefix + ".start",
      "must be finite and within +-" + format_number(kMaxPosition) + " (x, y in m, theta in rad)");
  validate_under(spec.params, prefix, errors, &inherited.robot);
  validate_under(spec.control.kinematic, prefix + ".control.kinematic", errors,
                 &inherited.kinematic);
  validate_under(spec.control.dynamic, prefix + ".control.dynamic", errors, &inherited.dynamic);
  // The nominal parameters start from the robot's own: what they inherit from it or from the
  // default control.nominal is reported there, once.
  ConfigErrors known = errors_of(spec.params);
  known.insert(known.end(), inherited.nominal.begin(), inherited.nominal.end());
  validate_under(spec.control.nominal, prefix + ".control.nominal", errors, &known);
  if (spec.path) check_path(*spec.path, prefix + ".path", errors);
  require(errors, std::isfinite(spec.control.command_timeout) && spec.control.command_timeout > 0.0,
          prefix + ".control.command_timeout",
          std::isfinite(spec.control.command_timeout) ? "must be > 0 s" : kNotFinite);
}

/// `control.source: ros2` drives a body by velocity commands: not a follower (its formation gives
/// its reference) and not a virtual leader (it has no body to drive).
void validate_source(const RobotSpec& spec, const std::string& prefix, bool allowed,
                     const char* why, ConfigErrors& errors) {
  require(errors, allowed || spec.control.source == ReferenceSource::path,
          prefix + ".control.source", why);
}

void validate_world(const Scenario& sc, ConfigErrors& errors) {
  const World& world = sc.world;
  for (std::size_t i = 0; i < world.landmarks.size(); ++i) {
    require(errors, within(world.landmarks[i], kMaxPosition), index_key("world.landmarks", i),
            number_problem(kMaxPosition, " m"));
  }
  for (std::size_t i = 0; i < world.obstacles.size(); ++i) {
    const CircleObstacle& o = world.obstacles[i];
    const std::string path = index_key("world.obstacles", i);
    require(errors, within(o.center, kMaxPosition), path + ".center",
            number_problem(kMaxPosition, " m"));
    require(errors, std::isfinite(o.radius_m) && o.radius_m > 0.0 && o.radius_m <= kMaxPosition,
            path + ".radius", "must be > 0 m and <= " + format_number(kMaxPosition) + " m");
  }
  const LandmarkField& g = world.generate_landmarks;
  require(errors, g.count >= 0 && g.count <= kMaxGeneratedLandmarks,
          "world.generate_landmarks.count",
          "must be in [0, " + std::to_string(kMaxGeneratedLandmarks) + "]");
  if (g.count <= 0) return;
  const bool corners = within(g.min_corner, kMaxPosition) && within(g.max_corner, kMaxPosition);
  require(errors, within(g.min_corner, kMaxPosition), "world.generate_landmarks.min_corner",
          number_problem(kMaxPosition, " m"));
  require(errors, within(g.max_corner, kMaxPosition), "world.generate_landmarks.max_corner",
          number_problem(kMaxPosition, " m"));
  require(errors, !corners || (g.max_corner.array() > g.min_corner.array()).all(),
          "world.generate_landmarks", "max_corner must exceed min_corner in x and y");
  const bool separation = std::isfinite(g.min_separation) && g.min_separation >= 0.0 &&
                          g.min_separation <= kMaxPosition;
  require(errors, separation, "world.generate_landmarks.min_separation",
          "must be >= 0 m and <= " + format_number(kMaxPosition) + " m");
  if (corners && separation && (g.max_corner.array() > g.min_corner.array()).all()) {
    // Discs of diameter min_separation around the landmarks lie in the rectangle grown by half
    // of it; no packing of discs is denser than the hexagonal one (pi / (2 sqrt 3)).
    const Vec2 size = g.max_corner - g.min_corner;
    const double s = g.min_separation;
    const double area = (size.x() + s) * (size.y() + s);
    const double disc = kPi * s * s / 4.0;
    const double most = std::floor(area * kPi / (2.0 * std::sqrt(3.0)) / disc);
    require(errors, disc * g.count <= area * kPi / (2.0 * std::sqrt(3.0)),
            "world.generate_landmarks.count",
            std::to_string(g.count) + " landmarks " + format_number(s) +
                " m apart cannot fit the rectangle (at most " + format_number(most) +
                " at the densest packing)");
  }
  require(errors, sc.leader && sc.leader->slam.enabled, "world.generate_landmarks",
          "landmarks are only generated for SLAM (leader.slam.enabled); list them under "
          "world.landmarks otherwise");
}

/// duration and dt: the numbers of ticks the engine counts in 64-bit integers.
void validate_ticks(const Scenario& sc, ConfigErrors& errors) {
  const TimeSteps& dt = sc.dt;
  const bool steps_ok = std::isfinite(dt.physics) && dt.physics > 0.0 &&
                        std::isfinite(dt.control) && dt.control > 0.0;
  if (!(std::isfinite(sc.duration) && sc.duration > 0.0) || !steps_ok) return;
  const double control_ticks = sc.duration / dt.control;
  if (control_ticks > kMaxControlTicks) {
    errors.push_back({"duration", "too many control ticks: " + format_number(control_ticks) +
                                      " (duration / dt.control); the limit is " +
                                      format_number(kMaxControlTicks)});
  } else if (std::llround(control_ticks) < 1) {
    errors.push_back({"duration", "is shorter than one control tick (dt.control = " +
                                      format_number(dt.control) + " s)"});
  }
  const double physics_steps = sc.duration / dt.physics;
  if (physics_steps > kMaxPhysicsSteps) {
    errors.push_back({"dt.physics", "too many physics steps: " + format_number(physics_steps) +
                                        " (duration / dt.physics); the limit is " +
                                        format_number(kMaxPhysicsSteps)});
  }
}

/// The SLAM sensor scans on control ticks: a whole number of them apart, at most one per tick.
void validate_scan_rate(const Scenario& sc, ConfigErrors& errors) {
  if (!sc.leader || !sc.leader->slam.enabled) return;
  const double rate = sc.leader->slam.sensor.rate;
  const double dt = sc.dt.control;
  if (!(std::isfinite(rate) && rate > 0.0 && std::isfinite(dt) && dt > 0.0)) return;
  const char* key = "leader.slam.sensor.rate";
  const double ticks = 1.0 / (rate * dt);  // control ticks between scans
  if (rate * dt > 1.0 + 1e-9) {
    errors.push_back({key, "must be <= 1 / dt.control = " + format_number(1.0 / dt) +
                               " Hz (at most one scan per control tick)"});
  } else if (!(ticks <= kMaxControlTicks)) {
    errors.push_back({key, "is too low: one scan every " + format_number(ticks) +
                               " control ticks; the limit is " + format_number(kMaxControlTicks)});
  } else if (std::abs(ticks - std::round(ticks)) > 1e-9 * ticks) {
    const double fewer = std::floor(ticks), more = std::ceil(ticks);
    errors.push_back({key,
                      "must put a whole number of control ticks between scans (1 / (rate * "
                      "dt.control) = " +
                          format_number(ticks) + "), e.g. " + format_number(1.0 / (fewer * dt)) +
                          " or " + format_number(1.0 / (more * dt)) + " Hz"});
  }
}

/// The hidden units of a robot's network, 0 without one.
double hidden_units(const RobotSpec& spec) {
  const control::ControllerParams& params = spec.control.dynamic.params;
  if (!params.is_object() || !params.contains("network")) return 0.0;
  const control::ControllerParams& network = params["network"];
  if (!network.is_object() || !network.contains("hidden") || !network["hidden"].is_number()) {
    return 0.0;
  }
  return std::max(0.0, network["hidden"].get<double>());
}

/// Sizes that must fit before the fleet is built.
void validate_sizes(const Scenario& sc, ConfigErrors& errors) {
  require(errors, sc.output.robots_every >= 1, "output.robots_every",
          "must be >= 1 (1: robots.csv at every log tick)");
  require(errors, sc.output.nn_every >= 1, "output.nn_every",
          "must be >= 1 (1: nn.csv at every log tick)");
  const Squads& squads = sc.squads;
  require(errors, squads.count >= 1 && squads.count <= kMaxRobots, "squads.count",
          "must be in [1, " + std::to_string(kMaxRobots) + "]");
  require(errors, squads.columns >= 1, "squads.columns", "must be >= 1");
  const bool offset_ok = within(squads.offset, kMaxPosition);
  require(errors, offset_ok, "squads.offset", number_problem(kMaxPosition, " m"));
  if (offset_ok && squads.count >= 1 && squads.columns >= 1) {
    const double columns = std::min(squads.columns, squads.count);
    const double rows = std::ceil(static_cast<double>(squads.count) / squads.columns);
    const double reach = std::max((columns - 1) * std::abs(squads.offset.x()),
                                  (rows - 1) * std::abs(squads.offset.y()));
    require(errors, reach <= kMaxPosition, "squads.offset",
            "puts the farthest copy " + format_number(reach) +
                " m away; positions must stay within +-" + format_number(kMaxPosition) + " m");
  }
  // Robots: standalone ones plus, per squad, the leader and its followers.
  const double copies = sc.leader ? std::max(1, squads.count) : 0.0;
  const double followers = static_cast<double>(sc.followers.size());
  const double robots = static_cast<double>(sc.robots.size()) + copies * (followers + 1.0);
  if (robots > kMaxRobots) {
    const char* key = squads.count > 1                                     ? "squads.count"
                      : followers >= static_cast<double>(sc.robots.size()) ? "followers"
                                                                           : "robots";
    errors.push_back({key, "too many robots: " + format_number(robots) +
                               " (squads.count * (followers + 1) + robots); the limit is " +
                               std::to_string(kMaxRobots)});
    return;
  }
  // Neural networks: their weights are allocated per robot.
  double hidden = 0.0;
  std::string key;
  auto add = [&](const RobotSpec& spec, double times, const std::string& prefix) {
    const double h = hidden_units(spec) * times;
    if (h > 0.0 && key.empty()) key = prefix + ".control.dynamic.network.hidden";
    hidden += h;
  };
  for (std::size_t i = 0; i < sc.robots.size(); ++i) add(sc.robots[i], 1.0, index_key("robots", i));
  if (sc.leader) {
    if (sc.leader->type == LeaderType::robot) add(sc.leader->robot, copies, "leader");
    for (std::size_t i = 0; i < sc.followers.size(); ++i) {
      add(sc.followers[i], copies, index_key("followers", i));
    }
  }
  if (hidden > kMaxFleetHiddenUnits) {
    errors.push_back({key, "the fleet's networks have " + format_number(hidden) +
                               " hidden units in all; the limit is " +
                               format_number(kMaxFleetHiddenUnits)});
  }
}

}  // namespace

namespace {

/// The defaults' errors, reported once at their keys (robot entries do not repeat them).
Inherited validate_defaults(const Scenario& sc, ConfigErrors& errors) {
  Inherited inherited;
  inherited.robot = errors_of(sc.robot);
  inherited.kinematic = errors_of(sc.control.kinematic);
  inherited.dynamic = errors_of(sc.control.dynamic);
  inherited.nominal = errors_of(sc.control.nominal);
  append_under(inherited.robot, "robot", errors);
  append_under(inherited.kinematic, "control.kinematic", errors);
  append_under(inherited.dynamic, "control.dynamic", errors);
  append_under(inherited.nominal, "control.nominal", errors, &inherited.robot);
  return inherited;
}

/// The leader's navigation against the rest of the scenario: it replaces the path, plans with
/// the leader's lidar when the map is unknown, and its goals lie in the world.
void validate_navigation(const Scenario& sc, ConfigErrors& errors) {
  const LeaderSpec& leader = *sc.leader;
  const NavigationConfig& nav = *leader.navigation;
  validate_under(nav, "leader.navigation", errors);
  require(errors, !leader.robot.path, "leader.path",
          "a navigating leader has no path: give leader.navigation or leader.path, not both");
  require(errors, leader.type == LeaderType::robot, "leader.navigation",
          "a virtual leader has no body and cannot navigate");
  require(errors, nav.map != NavigationMap::unknown || leader.robot.lidar.has_value(),
          "leader.navigation.map",
          "`unknown` maps the world from the leader's lidar: give leader.lidar");
  require(errors, sc.squads.count == 1, "leader.navigation",
          "navigation runs one formation: squads.count must be 1");
  if (!sc.world.bounds) return;
  const world::Bounds& b = *sc.world.bounds;
  for (std::size_t i = 0; i < nav.goals.size(); ++i) {
    const Vec2& g = nav.goals[i];
    const bool inside =
        g.x() >= b.min.x() && g.x() <= b.max.x() && g.y() >= b.min.y() && g.y() <= b.max.y();
    require(errors, inside, index_key("leader.navigation.goals", i),
            "must lie inside world.bounds");
  }
}

void validate_leader(const Scenario& sc, const Inherited& inherited, ConfigErrors& errors) {
  const LeaderSpec& leader = *sc.leader;
  require(errors, !to_string(leader.type).empty(), "leader.type",
          "must be " + enum_choices<LeaderType>());
  validate_entry(leader.robot, "leader", inherited, errors);
  validate_source(leader.robot, "leader", leader.type == LeaderType::robot,
                  "a virtual leader has no body to drive: `source: ros2` needs `type: robot`",
                  errors);
  validate_under(leader.slam, "leader.slam", errors);
  require(errors, !(leader.type == LeaderType::virtual_point && leader.slam.enabled),
          "leader.slam.enabled", "a virtual leader has no body and cannot run SLAM");
  validate_scan_rate(sc, errors);
  require(errors, leader.slam.enabled || leader.slam.sensor.outages.empty(),
          "leader.slam.sensor.outages",
          "sensor outages need leader.slam.enabled (the landmark sensor only runs for SLAM)");
  if (leader.navigation) validate_navigation(sc, errors);
}

/// SLAM maps the world's landmarks into a preallocated state.
void validate_slam_landmarks(const Scenario& sc, ConfigErrors& errors) {
  if (!sc.leader || !sc.leader->slam.enabled) return;
  require(errors, !sc.world.landmarks.empty() || sc.world.generate_landmarks.count > 0,
          "leader.slam.enabled",
          "SLAM needs landmarks: give world.landmarks or world.generate_landmarks");
  const long long total = static_cast<long long>(sc.world.landmarks.size()) +
                          std::max(0, sc.world.generate_landmarks.count);
  require(errors, total <= sc.leader->slam.max_landmarks, "leader.slam.max_landmarks",
          "is smaller than the number of landmarks in the world (" + std::to_string(total) + ")");
}

/// `formation.adapt` measures the free width with the leader's lidar, and the smallest polygon
/// must still fit the bodies (the same rule as the nominal one, at min_radius).
void validate_adapt(const Scenario& sc, ConfigErrors& errors) {
  const formation::AdaptConfig& adapt = sc.formation.adapt;
  if (adapt.mode == formation::AdaptMode::off || !sc.leader) return;
  require(errors, sc.leader->type == LeaderType::robot && sc.leader->robot.lidar.has_value(),
          "formation.adapt.mode",
          "the polygon adapts to the free width the leader's lidar measures: give the leader "
          "`type: robot` and a `lidar`");
  require(errors, sc.squads.count == 1, "formation.adapt.mode",
          "adapting the polygon runs one formation: squads.count must be 1");
  const int n = static_cast<int>(sc.followers.size());
  if (adapt.mode == formation::AdaptMode::column && adapt.column_spacing > 0.0) {
    // In line along the leader's path the robots share (about) one heading, so the rule of the
    // polygon applies to consecutive robots of the column: follower-follower and leader-first.
    const double r_f = sc.robot.body_radius, margin = sc.formation.body_margin;
    const double r_l =
        sc.leader->type == LeaderType::robot ? sc.leader->robot.params.body_radius : 0.0;
    const double need = std::max(n >= 2 ? 2.0 * r_f + margin : 0.0, r_f + r_l + margin);
    if (adapt.column_spacing < need - 1e-9) {
      errors.push_back({"formation.adapt.column_spacing",
                        "the robots in line need column_spacing >= " + format_number(need) +
                            " m (two bodies plus body_margin), got " +
                            format_number(adapt.column_spacing)});
    }
  }
  const double nominal = formation::target_radius(sc.formation.spacing, n);
  if (!(adapt.min_radius > 0.0) || !(nominal > 0.0) || adapt.min_radius >= nominal) return;
  formation::FormationConfig smallest = sc.formation;
  smallest.spacing = sc.formation.spacing * adapt.min_radius / nominal;
  ConfigErrors geometry;
  const double leader_body =
      sc.leader->type == LeaderType::robot ? sc.leader->robot.params.body_radius : 0.0;
  formation::validate_geometry(smallest, n, sc.robot.body_radius, sc.robot.lookahead, leader_body,
                               geometry);
  for (ConfigError& e : geometry) {
    errors.push_back({"formation.adapt.min_radius",
                      "the polygon shrunk to this radius does not fit the bodies: " + e.message});
  }
}

/// The polygon at the start (the faults' polygons are checked by validate_faults).
void validate_formation(const Scenario& sc, ConfigErrors& errors) {
  if (sc.followers.empty()) return;
  require(errors, sc.leader.has_value(), "followers",
          "followers need a leader (add a `leader:` section; `type: virtual` for a point)");
  ConfigErrors geometry;
  const bool leader_has_body = sc.leader && sc.leader->type == LeaderType::robot;
  formation::validate_geometry(
      sc.formation, static_cast<int>(sc.followers.size()), sc.robot.body_radius, sc.robot.lookahead,
      leader_has_body ? sc.leader->robot.params.body_radius : 0.0, geometry);
  for (ConfigError& e : geometry) {
    e.key = "formation." + e.key;
    errors.push_back(std::move(e));
  }
  validate_adapt(sc, errors);
}

}  // namespace

ConfigErrors validation_errors(const Scenario& sc) {
  ConfigErrors errors;
  require(errors, std::isfinite(sc.duration) && sc.duration > 0.0, "duration",
          std::isnan(sc.duration) || std::isinf(sc.duration) ? kNotFinite : "must be > 0 s");
  validate_under(sc.dt, "dt", errors);
  validate_ticks(sc, errors);
  const Inherited inherited = validate_defaults(sc, errors);
  if (sc.leader) validate_leader(sc, inherited, errors);
  for (std::size_t i = 0; i < sc.followers.size(); ++i) {
    validate_entry(sc.followers[i], index_key("followers", i), inherited, errors);
    validate_source(sc.followers[i], index_key("followers", i), false,
                    "a follower's reference comes from its formation: `source: ros2` is for the "
                    "leader and standalone robots",
                    errors);
  }
  for (std::size_t i = 0; i < sc.robots.size(); ++i) {
    const std::string prefix = index_key("robots", i);
    validate_entry(sc.robots[i], prefix, inherited, errors);
    require(errors,
            sc.robots[i].path.has_value() || sc.robots[i].control.source == ReferenceSource::ros2,
            prefix + ".path",
            "a standalone robot needs a path (`path: {type: hold}` keeps it where it starts)");
  }
  validate_under(sc.formation, "formation", errors);
  validate_world(sc, errors);
  validate_geometry(sc, errors);
  validate_under(sc.communication, "communication", errors);
  validate_names(sc, errors);
  validate_faults(sc, errors);
  validate_hardware(sc, errors);
  validate_sizes(sc, errors);
  validate_formation(sc, errors);
  validate_slam_landmarks(sc, errors);
  require(errors, sc.squads.count <= 1 || sc.leader.has_value(), "squads",
          "squads copy a formation: it needs a leader");
  return errors;
}

std::vector<Diagnostic> validate(const Scenario& sc) {
  std::vector<Diagnostic> diagnostics;
  for (const ConfigError& e : validation_errors(sc)) {
    Diagnostic d;
    d.file = sc.name;
    d.key = e.key;
    d.message = e.message;
    diagnostics.push_back(std::move(d));
  }
  return diagnostics;
}

}  // namespace fleetform::scenario
