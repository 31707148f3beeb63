// The world's geometry in a scenario (docs/scenario.md "World"): polygons, walls, bounds and the
// map checked by the world library, starts and landmarks outside every obstacle, the lidars.
#include <cmath>
#include <optional>

#include "fleetform/world/occupancy_grid.hpp"
#include "validate.hpp"

namespace fleetform::scenario {

world::WorldConfig world_config(const World& world, bool with_discs) {
  world::WorldConfig config;
  config.bounds = world.bounds;
  if (with_discs) {
    for (const Obstacle& o : world.obstacles) {
      world::ObstacleConfig disc;
      disc.kind = world::ObstacleKind::disc;
      disc.center = o.center;
      disc.radius_m = o.radius_m;
      config.obstacles.push_back(disc);
    }
  }
  config.obstacles.insert(config.obstacles.end(), world.shapes.begin(), world.shapes.end());
  return config;
}

world::World build_world(const World& world, bool with_discs) {
  std::optional<world::GridMap> map;
  if (!world.map.empty()) map.emplace(world::load_map(world.map));
  return world::World(world_config(world, with_discs), std::move(map));
}

namespace {

void append(ConfigErrors from, const std::string& prefix, ConfigErrors& errors) {
  for (ConfigError& e : from) errors.push_back({prefix + e.key, std::move(e.message)});
}

std::string point_text(const Vec2& p) {
  return "(" + format_number(p.x()) + ", " + format_number(p.y()) + ")";
}

void validate_lidar(const RobotSpec& spec, const std::string& prefix, const Scenario& sc,
                    ConfigErrors& errors) {
  if (!spec.lidar) return;
  const std::string key = prefix + ".lidar";
  append(world::validate(*spec.lidar), key + ".", errors);
  const double rate = spec.lidar->rate_hz, dt = sc.dt.control;
  if (std::isfinite(rate) && rate > 0.0 && std::isfinite(dt) && dt > 0.0 && rate * dt > 1 + 1e-9) {
    errors.push_back({key + ".rate", "must be <= 1 / dt.control = " + format_number(1.0 / dt) +
                                         " Hz (at most one scan per control tick)"});
  }
}

}  // namespace

void validate_geometry(const Scenario& sc, ConfigErrors& errors) {
  const World& w = sc.world;
  const std::size_t discs = w.obstacles.size();
  bool geometry_ok = true;
  for (std::size_t i = 0; i < w.shapes.size(); ++i) {
    ConfigErrors own = world::validate(w.shapes[i]);
    geometry_ok = geometry_ok && own.empty();
    append(std::move(own), "world.obstacles[" + std::to_string(discs + i) + "].", errors);
  }
  if (w.bounds) {
    world::WorldConfig bounds_only;
    bounds_only.bounds = w.bounds;
    ConfigErrors own = world::validate(bounds_only);
    geometry_ok = geometry_ok && own.empty();
    append(std::move(own), "world.", errors);
  }
  for (const Obstacle& o : w.obstacles) {
    geometry_ok = geometry_ok && std::isfinite(o.radius_m) && o.radius_m > 0.0 &&
                  o.center.allFinite() &&
                  o.center.cwiseAbs().maxCoeff() <= world::kMaxCoordinate_m &&
                  o.radius_m <= world::kMaxCoordinate_m;
  }
  std::optional<world::World> built;
  if (geometry_ok) {
    try {
      built.emplace(build_world(w, /*with_discs=*/true));
    } catch (const world::MapError& e) {
      errors.push_back({"world.map", e.what()});
    } catch (const std::exception& e) {
      errors.push_back({"world", e.what()});
    }
  }
  // Nothing starts inside an obstacle: a robot's axle centre, a landmark.
  if (built) {
    auto check_start = [&](const RobotSpec& spec, const std::string& prefix) {
      const Vec2 p = spec.start.head<2>();
      if (p.allFinite() && built->contains(p)) {
        errors.push_back({prefix + ".start", "starts inside an obstacle at " + point_text(p)});
      }
    };
    if (sc.leader && sc.leader->type == LeaderType::robot) check_start(sc.leader->robot, "leader");
    for (std::size_t i = 0; i < sc.followers.size(); ++i) {
      check_start(sc.followers[i], "followers[" + std::to_string(i) + "]");
    }
    for (std::size_t i = 0; i < sc.robots.size(); ++i) {
      check_start(sc.robots[i], "robots[" + std::to_string(i) + "]");
    }
    for (std::size_t i = 0; i < w.landmarks.size(); ++i) {
      if (w.landmarks[i].allFinite() && built->contains(w.landmarks[i])) {
        errors.push_back({"world.landmarks[" + std::to_string(i) + "]",
                          "lies inside an obstacle at " + point_text(w.landmarks[i])});
      }
    }
  }
  if (sc.leader) {
    validate_lidar(sc.leader->robot, "leader", sc, errors);
    if (sc.leader->type == LeaderType::virtual_point && sc.leader->robot.lidar) {
      errors.push_back({"leader.lidar", "a virtual leader has no body and cannot carry a lidar"});
    }
  }
  for (std::size_t i = 0; i < sc.followers.size(); ++i) {
    validate_lidar(sc.followers[i], "followers[" + std::to_string(i) + "]", sc, errors);
  }
  for (std::size_t i = 0; i < sc.robots.size(); ++i) {
    validate_lidar(sc.robots[i], "robots[" + std::to_string(i) + "]", sc, errors);
  }
  if (sc.output.scans_every && *sc.output.scans_every < 1) {
    errors.push_back({"output.scans_every", "must be >= 1 (1: scans.csv at every log tick)"});
  }
  if (sc.output.map_every_s &&
      (!std::isfinite(*sc.output.map_every_s) || *sc.output.map_every_s < 0.0)) {
    errors.push_back(
        {"output.map_every", "must be finite and >= 0 (s between learned-map snapshots; 0: none)"});
  }
}

}  // namespace fleetform::scenario
