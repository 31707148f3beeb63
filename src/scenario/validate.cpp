// Validation of a whole scenario, however it was made (read from YAML or built in code): every
// component's own validate() under its key path, then the checks that span components.
#include "validate.hpp"

#include <cmath>

#include "fleetform/formation/formation_config.hpp"
#include "fleetform/scenario/scenario.hpp"

namespace fleetform::scenario {
namespace {

bool contains(const ConfigErrors& list, const ConfigError& e) {
  for (const ConfigError& a : list) {
    if (a.key == e.key && a.message == e.message) return true;
  }
  return false;
}

/// Appends value.validate()'s errors under `prefix`, except those in `inherited` (reported once,
/// where the defaults are, instead of once per robot that inherits them).
template <class T>
void validate_under(const T& value, const std::string& prefix, ConfigErrors& errors,
                    const ConfigErrors* inherited = nullptr) {
  ConfigErrors own;
  value.validate(own);
  for (ConfigError& e : own) {
    if (inherited && contains(*inherited, e)) continue;
    e.key = prefix.empty() ? e.key : prefix + "." + e.key;
    errors.push_back(std::move(e));
  }
}

template <class T>
ConfigErrors errors_of(const T& value) {
  ConfigErrors errors;
  value.validate(errors);
  return errors;
}

bool finite(const Vec2& v) {
  return v.allFinite();
}
bool finite(const Vec3& v) {
  return v.allFinite();
}

void validate_entry(const RobotSpec& spec, const std::string& prefix, const Scenario& sc,
                    ConfigErrors& errors) {
  static const ConfigErrors none;
  const ConfigErrors robot_defaults = errors_of(sc.robot);
  const ConfigErrors kinematic_defaults = errors_of(sc.control.kinematic);
  const ConfigErrors dynamic_defaults = errors_of(sc.control.dynamic);
  require(errors, finite(spec.start), prefix + ".start",
          "must be finite (x, y in m, theta in rad)");
  validate_under(spec.params, prefix, errors, &robot_defaults);
  validate_under(spec.control.kinematic, prefix + ".control.kinematic", errors,
                 &kinematic_defaults);
  validate_under(spec.control.dynamic, prefix + ".control.dynamic", errors, &dynamic_defaults);
  if (spec.path) validate_under(*spec.path, prefix + ".path", errors);
}

void validate_world(const World& world, ConfigErrors& errors) {
  for (std::size_t i = 0; i < world.landmarks.size(); ++i) {
    require(errors, finite(world.landmarks[i]), "world.landmarks[" + std::to_string(i) + "]",
            "must be finite (m)");
  }
  for (std::size_t i = 0; i < world.obstacles.size(); ++i) {
    const CircleObstacle& o = world.obstacles[i];
    const std::string path = "world.obstacles[" + std::to_string(i) + "]";
    require(errors, finite(o.center), path + ".center", "must be finite (m)");
    require(errors, std::isfinite(o.radius_m) && o.radius_m > 0.0, path + ".radius",
            "must be > 0 m");
  }
  const LandmarkField& g = world.generate_landmarks;
  require(errors, g.count >= 0, "world.generate_landmarks.count", "must be >= 0");
  if (g.count > 0) {
    require(errors,
            finite(g.min_corner) && finite(g.max_corner) &&
                (g.max_corner.array() > g.min_corner.array()).all(),
            "world.generate_landmarks", "max_corner must exceed min_corner in x and y");
    require(errors, std::isfinite(g.min_separation) && g.min_separation >= 0.0,
            "world.generate_landmarks.min_separation", "must be >= 0 m");
  }
}

}  // namespace

ConfigErrors validation_errors(const Scenario& sc) {
  ConfigErrors errors;
  require(errors, std::isfinite(sc.duration) && sc.duration > 0.0, "duration", "must be > 0 s");
  validate_under(sc.dt, "dt", errors);
  validate_under(sc.robot, "robot", errors);
  validate_under(sc.control.kinematic, "control.kinematic", errors);
  validate_under(sc.control.dynamic, "control.dynamic", errors);
  if (sc.leader) {
    const LeaderSpec& leader = *sc.leader;
    require(errors, !to_string(leader.type).empty(), "leader.type",
            "must be " + enum_choices<LeaderType>());
    validate_entry(leader.robot, "leader", sc, errors);
    validate_under(leader.slam, "leader.slam", errors);
    require(errors, !(leader.type == LeaderType::virtual_point && leader.slam.enabled),
            "leader.slam.enabled", "a virtual leader has no body and cannot run SLAM");
  }
  for (std::size_t i = 0; i < sc.followers.size(); ++i) {
    validate_entry(sc.followers[i], "followers[" + std::to_string(i) + "]", sc, errors);
  }
  for (std::size_t i = 0; i < sc.robots.size(); ++i) {
    validate_entry(sc.robots[i], "robots[" + std::to_string(i) + "]", sc, errors);
  }
  validate_under(sc.formation, "formation", errors);
  validate_world(sc.world, errors);

  // Checks across components.
  require(errors, sc.squads.count >= 1, "squads.count", "must be >= 1");
  require(errors, sc.squads.columns >= 1, "squads.columns", "must be >= 1");
  require(errors, finite(sc.squads.offset), "squads.offset", "must be finite (m)");
  if (!sc.followers.empty()) {
    require(errors, sc.leader.has_value(), "followers",
            "followers need a leader (add a `leader:` section; `type: virtual` for a point)");
    ConfigErrors geometry;
    const bool leader_has_body = sc.leader && sc.leader->type == LeaderType::robot;
    formation::validate_geometry(
        sc.formation, static_cast<int>(sc.followers.size()), sc.robot.body_radius,
        sc.robot.lookahead, leader_has_body ? sc.leader->robot.params.body_radius : 0.0, geometry);
    for (ConfigError& e : geometry) {
      e.key = "formation." + e.key;
      errors.push_back(std::move(e));
    }
  }
  if (sc.leader && sc.leader->slam.enabled) {
    require(errors, !sc.world.landmarks.empty() || sc.world.generate_landmarks.count > 0,
            "leader.slam.enabled",
            "SLAM needs landmarks: give world.landmarks or world.generate_landmarks");
    const long long total = static_cast<long long>(sc.world.landmarks.size()) +
                            std::max(0, sc.world.generate_landmarks.count);
    require(errors, total <= sc.leader->slam.max_landmarks, "leader.slam.max_landmarks",
            "is smaller than the number of landmarks in the world (" + std::to_string(total) + ")");
  }
  if (sc.squads.count > 1) {
    require(errors, sc.leader.has_value(), "squads", "squads copy a formation: it needs a leader");
  }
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
