#pragma once
// The contents of a run folder (docs/outputs.md), read back for plotting and replay.
//
// Only the run folder's files are read: robots.csv and fleet.csv are required; scenario.yaml
// (world geometry) and metrics.json are read when present; formation.csv, nn.csv, slam.csv,
// landmarks.csv, events.csv and messages.csv are optional (a missing file means the matching
// figure or layer is skipped).
// A malformed file throws std::runtime_error naming the file and the line.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "fleetform/common/types.hpp"
#include "fleetform/io/run_folder_schema.hpp"
#include "fleetform/world/occupancy_grid.hpp"

namespace fleetform::plot {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// One row of fleet.csv.
struct RobotInfo {
  int index = 0;
  std::string name;
  std::string role;  // leader | virtual_leader | follower | robot
  int group = -1;
  double body_radius_m = 0.0;
  double lookahead_m = 0.0;
  std::string controller;

  bool is_virtual() const { return role == "virtual_leader"; }
  bool is_leader() const { return role == "leader" || role == "virtual_leader"; }
};

/// robots.csv as a dense tick x robot table: value(k, i) is robot i at tick k, NaN where the file
/// has no row for that pair.
struct RobotSeries {
  std::size_t n_robots = 0;
  std::vector<double> t;  // one entry per log tick
  std::vector<double> x, y, theta, px, py, pdx, pdy, tau_r, tau_l;

  std::size_t ticks() const { return t.size(); }
  std::size_t at(std::size_t tick, std::size_t robot) const { return tick * n_robots + robot; }
};

/// formation.csv, one entry per log tick.
struct FormationSeries {
  std::vector<double> t, radius_error_rms_m, radius_error_max_m, spacing_error_max_m,
      min_robot_distance_m, in_formation;
  /// The shape in force (polygon, shrunk, column) of a run with formation.adapt; else empty.
  std::vector<std::string> mode;
};

/// nn.csv, kept as rows (one per NN-controlled robot per tick).
struct NnSeries {
  std::vector<double> t, w_norm, v_norm;
  std::vector<int> robot;
};

/// slam.csv, one entry per log tick.
struct SlamSeries {
  std::vector<double> t, x, y, theta, x_est, y_est, theta_est, cov_xx, cov_xy, cov_xtheta, cov_yy,
      cov_ytheta, cov_thetatheta, nees, landmarks_mapped;
};

/// One row of landmarks.csv (id -1: mapped landmark with no true match; NaN: not present).
struct LandmarkRow {
  int id = -1;
  double x_true = kNaN, y_true = kNaN, x_est = kNaN, y_est = kNaN;
  double cov_xx = kNaN, cov_xy = kNaN, cov_yy = kNaN;
};

/// What a row of events.csv records (stop, remove, join, sensor_outage): the run-folder schema's.
using EventKind = io::run_folder::EventKind;

/// One row of events.csv: a fault that took effect, or a sensor outage.
struct EventRow {
  double t_s = 0.0;
  double t_end_s = kNaN;  // outages only
  EventKind kind = EventKind::stop;
  int robot = -1;      // index in fleet.csv
  int successor = -1;  // a fallen leader's successor, else -1
  bool is_fault() const { return kind != EventKind::sensor_outage; }
};

/// The spelling of an event kind in events.csv ("stop", "remove", "join", "sensor_outage").
const char* to_string(EventKind kind);

/// messages.csv, one entry per message the leaders broadcast.
struct MessageSeries {
  std::vector<double> t_sent, t_arrival;  // t_arrival is NaN for a lost message
  std::vector<int> group, leader;
  std::vector<std::uint8_t> lost;
  std::size_t size() const { return t_sent.size(); }
};

/// scans.csv: one entry per beam of every written scan, in the file's order (time, then robot,
/// then beam).
struct ScanSeries {
  std::vector<double> t, angle, range;
  std::vector<int> robot, beam;
  std::size_t size() const { return t.size(); }
};

/// learned_map_history.csv: the learned grid's snapshots as runs of unknown or occupied cells, one
/// entry per row of the file, in its order (time, then grid row, then column).
struct MapHistory {
  std::vector<double> t;
  std::vector<int> row, first_col, end_col;  // cells [first_col, end_col) of the grid row
  std::vector<std::uint8_t> occupied;        // 1: occupied, 0: unknown
  std::size_t size() const { return t.size(); }
};

using Obstacle = CircleObstacle;  // the library's one obstacle type

/// World geometry from scenario.yaml (docs/outputs.md, last paragraph).
struct WorldGeometry {
  std::vector<Obstacle> obstacles;  // the discs of world.obstacles
  // Its polygons and walls, world.bounds and world.map.
  std::vector<std::vector<Vec2>> polygons;
  struct Wall {
    std::vector<Vec2> points;
    double thickness_m = 0.0;
  };
  std::vector<Wall> walls;
  std::optional<std::pair<Vec2, Vec2>> bounds;
  std::string map;  // world.map: the occupancy map's YAML file, "" for none
  std::vector<std::pair<double, double>> landmarks;
  double sensing_range_m = kNaN;
  double spacing_m = kNaN;
  double body_radius_m = kNaN;
};

struct RunData {
  std::filesystem::path dir;
  std::string name;  // scenario name (metrics.json "scenario", else the folder name)
  std::vector<RobotInfo> fleet;
  RobotSeries robots;
  std::optional<FormationSeries> formation;
  std::optional<NnSeries> nn;
  std::optional<SlamSeries> slam;
  std::optional<std::vector<LandmarkRow>> landmarks;
  std::vector<EventRow> events;  // events.csv in time order; empty without the file
  std::optional<MessageSeries> messages;
  std::optional<ScanSeries> scans;
  WorldGeometry world;
  /// The navigating leader's learned grid at the end (map.yaml + map.pgm); empty without them.
  std::optional<world::OccupancyGrid> learned_map;
  /// Its snapshots during the run (learned_map_history.csv); empty without the file.
  std::optional<MapHistory> learned_map_history;
  /// Its global path at the end (planned_path.csv); empty without it.
  std::vector<Vec2> planned_path;
  nlohmann::json metrics = nlohmann::json::object();  // empty when metrics.json is missing
};

/// Reads a run folder. Throws std::runtime_error("<file>:<line>: <problem>") on malformed input.
RunData load_run(const std::filesystem::path& run_dir);

/// The metric at a JSON pointer such as "/formation/target_radius_m", or NaN if absent/null.
double metric_or_nan(const RunData& run, const std::string& json_pointer);

/// How the formation recovered from the k-th fault of events.csv (the k-th entry of metrics.json
/// "faults": both list the faults in the order they took effect).
struct FaultRecovery {
  bool known = false;           // metrics.json has the entry
  double reformation_s = kNaN;  // NaN: the polygon in force was not held again before the end
};
FaultRecovery fault_recovery(const RunData& run, std::size_t k);

}  // namespace fleetform::plot
