#pragma once
// The layout of a run folder (docs/outputs.md), written down once: the file names, the columns of
// every CSV file in their order, the spellings of the event kinds, roles and message statuses,
// and the figure names. The writer (sim::RunFolderWriter), the Python recorder, the reader of the
// figures (plot::load_run) and the replay page all take their names from here, so a column added
// here is added everywhere or the build (static_assert) or the schema tests fail.
//
// Header-only constexpr data with no dependency beyond the standard library: every area may
// include it (plot does not link sim or scenario).
#include <array>
#include <cstddef>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

#include "fleetform/common/named_enum.hpp"

namespace fleetform::io::run_folder {

/// How a column's values are written: a real number ("%.9g", "nan"), an integer, a 0/1 flag or
/// a word (one of a fixed set of spellings).
enum class ColumnType { real, integer, flag, text };

/// One CSV column: its header name, its unit ("" when it has none) and what it holds.
struct Column {
  std::string_view name;
  ColumnType type = ColumnType::real;
  std::string_view unit;
  std::string_view meaning;
};

/// One CSV file of the run folder: its name and its columns, in the order of the header.
struct CsvFile {
  std::string_view name;
  std::span<const Column> columns;

  /// The position of column `name`. @throws std::out_of_range for a column the file lacks
  /// (a compile-time error where the index is needed as a constant).
  constexpr std::size_t index(std::string_view column) const {
    for (std::size_t c = 0; c < columns.size(); ++c) {
      if (columns[c].name == column) return c;
    }
    throw std::out_of_range("run-folder schema: no such column");
  }
  constexpr bool has(std::string_view column) const {
    for (const Column& c : columns) {
      if (c.name == column) return true;
    }
    return false;
  }
  /// The header line, without the line break: the names joined by ','.
  std::string header() const {
    std::string line;
    for (std::size_t c = 0; c < columns.size(); ++c) {
      if (c > 0) line += ',';
      line.append(columns[c].name);
    }
    return line;
  }
};

using enum ColumnType;

// robots.csv: one row per robot per log tick (per k-th with output.robots_every: k).
inline constexpr Column kRobotsColumns[] = {
    {"t", real, "s", "simulated time"},
    {"robot", integer, "", "0-based robot index, the same in every file"},
    {"role", text, "", "leader, virtual_leader, follower or robot"},
    {"x", real, "m", "axle centre x"},
    {"y", real, "m", "axle centre y"},
    {"theta", real, "rad", "heading"},
    {"v", real, "m/s", "linear velocity"},
    {"omega", real, "rad/s", "angular velocity"},
    {"px", real, "m", "control point P = axle + d (cos theta, sin theta), x"},
    {"py", real, "m", "control point, y"},
    {"pdx", real, "m", "desired point p_d the controller tracks, x"},
    {"pdy", real, "m", "desired point, y"},
    {"tau_r", real, "N m", "right wheel torque"},
    {"tau_l", real, "N m", "left wheel torque"},
};
inline constexpr CsvFile kRobots{"robots.csv", kRobotsColumns};

// fleet.csv: one row per robot.
inline constexpr Column kFleetColumns[] = {
    {"robot", integer, "", "0-based robot index"},
    {"name", text, "", "the robot's name"},
    {"role", text, "", "leader, virtual_leader, follower or robot"},
    {"group", integer, "", "formation index, -1 outside any formation"},
    {"body_radius_m", real, "m", "body radius"},
    {"lookahead_m", real, "m", "look-ahead d of the control point"},
    {"controller", text, "", "the controller's type"},
};
inline constexpr CsvFile kFleet{"fleet.csv", kFleetColumns};

// nn.csv: one row per NN-controlled robot per log tick (per k-th with output.nn_every: k).
inline constexpr Column kNnColumns[] = {
    {"t", real, "s", "simulated time"},
    {"robot", integer, "", "0-based robot index"},
    {"w_norm", real, "", "Frobenius norm of the output weights W"},
    {"v_norm", real, "", "Frobenius norm of the input weights V"},
};
inline constexpr CsvFile kNn{"nn.csv", kNnColumns};

// formation.csv: one row per log tick (only when there are followers).
inline constexpr Column kFormationColumns[] = {
    {"t", real, "s", "simulated time"},
    {"radius_error_rms_m", real, "m", "RMS over the followers of the radius error"},
    {"radius_error_max_m", real, "m", "largest radius error"},
    {"spacing_error_max_m", real, "m", "largest spacing error between neighbours"},
    {"min_robot_distance_m", real, "m", "smallest distance between two robots"},
    {"in_formation", flag, "", "1 when every radius and spacing error is within tolerance"},
};
inline constexpr CsvFile kFormation{"formation.csv", kFormationColumns};
// formation.csv of a scenario with formation.adapt: the same columns and the shape in force.
inline constexpr std::string_view kFormationModes[] = {"polygon", "shrunk", "column"};
inline constexpr auto kFormationAdaptColumns = [] {
  std::array<Column, std::size(kFormationColumns) + 1> all{};
  for (std::size_t c = 0; c < std::size(kFormationColumns); ++c) all[c] = kFormationColumns[c];
  all.back() = {"mode", text, "",
                "the first formation's shape in force: polygon, shrunk (a smaller polygon) or "
                "column (in line on the leader's path)"};
  return all;
}();
inline constexpr CsvFile kFormationAdapt{"formation.csv", kFormationAdaptColumns};

// slam.csv: one row per log tick (only with SLAM).
inline constexpr Column kSlamColumns[] = {
    {"t", real, "s", "simulated time"},
    {"x", real, "m", "true axle x"},
    {"y", real, "m", "true axle y"},
    {"theta", real, "rad", "true heading"},
    {"x_est", real, "m", "EKF estimate of x"},
    {"y_est", real, "m", "EKF estimate of y"},
    {"theta_est", real, "rad", "EKF estimate of theta"},
    {"cov_xx", real, "m^2", "pose covariance"},
    {"cov_xy", real, "m^2", "pose covariance"},
    {"cov_xtheta", real, "m rad", "pose covariance"},
    {"cov_yy", real, "m^2", "pose covariance"},
    {"cov_ytheta", real, "m rad", "pose covariance"},
    {"cov_thetatheta", real, "rad^2", "pose covariance"},
    {"nees", real, "", "pose NEES at this tick"},
    {"landmarks_mapped", integer, "", "landmarks in the map"},
};
inline constexpr CsvFile kSlam{"slam.csv", kSlamColumns};

// landmarks.csv: one row per true or mapped landmark (only with SLAM).
inline constexpr Column kLandmarksColumns[] = {
    {"id", integer, "", "true landmark index, -1 for a map entry with no true match"},
    {"x_true", real, "m", "true x (nan: no true landmark)"},
    {"y_true", real, "m", "true y"},
    {"x_est", real, "m", "estimated x (nan: never mapped)"},
    {"y_est", real, "m", "estimated y"},
    {"cov_xx", real, "m^2", "landmark covariance"},
    {"cov_xy", real, "m^2", "landmark covariance"},
    {"cov_yy", real, "m^2", "landmark covariance"},
};
inline constexpr CsvFile kLandmarks{"landmarks.csv", kLandmarksColumns};

// events.csv: one row per fault that took effect and per sensor outage, in time order.
inline constexpr Column kEventsColumns[] = {
    {"t_s", real, "s", "time the fault took effect, or the outage's start"},
    {"t_end_s", real, "s", "the outage's end (nan for a fault)"},
    {"kind", text, "", "stop, remove, join, lost or sensor_outage"},
    {"robot", integer, "", "the robot (the SLAM leader for an outage)"},
    {"successor", integer, "", "the follower that took over a fallen leader's path, -1 for none"},
};
inline constexpr CsvFile kEvents{"events.csv", kEventsColumns};

// messages.csv: one row per message a leader broadcast (only over a non-ideal radio).
inline constexpr Column kMessagesColumns[] = {
    {"t_sent_s", real, "s", "sending time"},
    {"t_arrival_s", real, "s", "arrival time (nan when lost)"},
    {"group", integer, "", "the formation"},
    {"leader", integer, "", "the sender's robot index"},
    {"status", text, "", "delivered or lost"},
};
inline constexpr CsvFile kMessages{"messages.csv", kMessagesColumns};

// scans.csv: the lidar scans, one row per beam, at every output.scans_every-th log tick (only
// when output.scans_every is given).
inline constexpr Column kScansColumns[] = {
    {"t_s", real, "s", "time of the scan"},
    {"robot", integer, "", "the robot carrying the lidar"},
    {"beam", integer, "", "the beam, 0 = the first (most clockwise) beam"},
    {"angle_rad", real, "rad", "the beam's angle from the robot's heading, counter-clockwise"},
    {"range_m", real, "m", "the measured range; the lidar's range for no return"},
};
inline constexpr CsvFile kScans{"scans.csv", kScansColumns};

// learned_map_history.csv: snapshots of a navigating leader's learned grid (leader.navigation
// with map: unknown) at the first log tick of every output.map_every seconds, written only when
// the grid changed since the last snapshot. A snapshot is its runs of unknown and of occupied
// cells, row by row (rows from the bottom, as in map.yaml); every other cell is free. Cell
// (col, row) is that of map.yaml's grid (same origin, resolution and size).
inline constexpr Column kLearnedMapHistoryColumns[] = {
    {"t_s", real, "s", "time of the snapshot"},
    {"row", integer, "", "the grid row, 0 = the bottom one"},
    {"first_col", integer, "", "the run's first column"},
    {"end_col", integer, "", "one past the run's last column"},
    {"state", text, "", "unknown or occupied"},
};
inline constexpr CsvFile kLearnedMapHistory{"learned_map_history.csv", kLearnedMapHistoryColumns};

// planned_path.csv: the navigating leader's global path at the end of the run, from its position
// when it was last planned to its goal (only with leader.navigation; empty when it had no path).
inline constexpr Column kPlannedPathColumns[] = {
    {"x_m", real, "m", "a point of the path (a grid cell's centre)"},
    {"y_m", real, "m", "its y"},
};
inline constexpr CsvFile kPlannedPath{"planned_path.csv", kPlannedPathColumns};

/// Every CSV file, in the order docs/outputs.md lists them.
inline constexpr CsvFile kCsvFiles[] = {
    kRobots,   kFleet, kNn,          kFormation,        kSlam, kLandmarks, kEvents,
    kMessages, kScans, kPlannedPath, kLearnedMapHistory};

/// The files other than CSV.
inline constexpr std::string_view kScenarioFile = "scenario.yaml";
inline constexpr std::string_view kMetricsFile = "metrics.json";
inline constexpr std::string_view kReplayFile = "replay.html";
inline constexpr std::string_view kPlotsFolder = "plots";
/// The navigating leader's grid at the end (only with leader.navigation), as ROS map_saver
/// writes it: the YAML and the binary PGM image it names (docs/navigation.md).
inline constexpr std::string_view kMapYamlFile = "map.yaml";
inline constexpr std::string_view kMapImageFile = "map.pgm";

/// The data files a run writes, in writing order (metrics.json, written last, is committed last).
inline constexpr std::string_view kDataFiles[] = {kScenarioFile,     kRobots.name,
                                                  kFleet.name,       kNn.name,
                                                  kFormation.name,   kSlam.name,
                                                  kLandmarks.name,   kEvents.name,
                                                  kMessages.name,    kScans.name,
                                                  kMapImageFile,     kMapYamlFile,
                                                  kPlannedPath.name, kLearnedMapHistory.name,
                                                  kMetricsFile};

/// The figures of plot::render_figures, each written as plots/<name>.png and .svg.
inline constexpr std::string_view kFigures[] = {"map",      "formation_errors", "tracking_error",
                                                "torques",  "nn_weights",       "slam_error",
                                                "slam_nees"};
inline constexpr std::string_view kFigureExtensions[] = {".png", ".svg"};

/// What a row of events.csv records (the column `kind`). The fault kinds are those of
/// scenario::FaultKind with the same spellings (checked where both are seen, in the writer).
enum class EventKind {
  stop,           // the robot halted and stays an obstacle
  remove,         // the robot left the world
  join,           // the robot entered the world
  lost,           // a real robot's odometry stopped for longer than its hardware_timeout
  sensor_outage,  // the SLAM leader's landmark sensor saw nothing over [t_s, t_end_s]
};
/// The spellings of events.csv's `kind`, in the order of EventKind.
inline constexpr std::string_view kEventKinds[] = {"stop", "remove", "join", "lost",
                                                   "sensor_outage"};
/// The spellings of robots.csv's and fleet.csv's `role` (those of sim::Role, in its order).
inline constexpr std::string_view kRoles[] = {"robot", "leader", "virtual_leader", "follower"};
/// The spellings of messages.csv's `status` (those of sim::MessageStatus, in its order).
inline constexpr std::string_view kMessageStatuses[] = {"delivered", "lost"};
/// The spellings of learned_map_history.csv's `state` (free cells have no rows).
inline constexpr std::string_view kMapCellStates[] = {"unknown", "occupied"};

/// True when the values of the named enum E are spelled as names[0], names[1], ... in order:
/// ties an enum of another area (sim::Role, scenario::FaultKind) to the schema at compile time.
/// A shorter enum matches the first of `names` (FaultKind: the kinds before sensor_outage).
template <NamedEnum E>
constexpr bool spelled_as(std::span<const std::string_view> names) {
  const auto& values = EnumNames<E>::values;
  if (values.size() > names.size()) return false;
  for (std::size_t k = 0; k < values.size(); ++k) {
    if (values[k].second != names[k]) return false;
  }
  return true;
}

}  // namespace fleetform::io::run_folder

template <>
struct fleetform::EnumNames<fleetform::io::run_folder::EventKind> {
  using K = io::run_folder::EventKind;
  static constexpr std::array values = {
      std::pair{K::stop, io::run_folder::kEventKinds[0]},
      std::pair{K::remove, io::run_folder::kEventKinds[1]},
      std::pair{K::join, io::run_folder::kEventKinds[2]},
      std::pair{K::lost, io::run_folder::kEventKinds[3]},
      std::pair{K::sensor_outage, io::run_folder::kEventKinds[4]}};
};
static_assert(fleetform::io::run_folder::spelled_as<fleetform::io::run_folder::EventKind>(
    fleetform::io::run_folder::kEventKinds));
