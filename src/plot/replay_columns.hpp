#pragma once
// The layout of replay.html's data rows by column name (internal to fleetform::plot): the page
// reads every value of a row through the names in the data's "columns", and those names are the
// run-folder schema's (io/run_folder_schema.hpp), checked here at compile time.
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <string_view>

#include "fleetform/io/run_folder_schema.hpp"

namespace fleetform::plot::detail::replay_columns {

namespace schema = io::run_folder;
using nlohmann::json;

// The rows the page gets, by column name: the page finds each value by its name in the data's
// "columns" (never by a position of its own), and the names are the run-folder schema's. A row
// built from a CSV file lists that file's columns (checked below at compile time), plus values
// the page derives from them (the 95 % ellipse of a covariance: ellipse_*).
/// Per frame, formation.csv's columns after t.
inline constexpr std::string_view kFormationRow[] = {"radius_error_rms_m", "radius_error_max_m",
                                                     "spacing_error_max_m", "min_robot_distance_m",
                                                     "in_formation"};
/// Per frame, the SLAM estimate of slam.csv with the 95 % ellipse of its position covariance.
inline constexpr std::string_view kSlamRow[] = {
    "x_est", "y_est",           "theta_est", "ellipse_a_m", "ellipse_b_m", "ellipse_angle_rad",
    "nees",  "landmarks_mapped"};
/// Per mapped landmark of landmarks.csv: the estimate, its 95 % ellipse and its id.
inline constexpr std::string_view kLandmarkRow[] = {
    "x_est", "y_est", "ellipse_a_m", "ellipse_b_m", "ellipse_angle_rad", "id"};
/// Per fault and per outage of events.csv.
inline constexpr std::string_view kFaultRow[] = {"t_s", "kind", "robot", "successor"};
inline constexpr std::string_view kOutageRow[] = {"t_s", "t_end_s"};

/// True when every name of `row` is a column of `file` or a derived ellipse value.
constexpr bool columns_of(std::span<const std::string_view> row, const schema::CsvFile& file) {
  for (std::string_view name : row)
    if (!file.has(name) && !name.starts_with("ellipse_")) return false;
  return true;
}
/// True when `row` is exactly `file`'s columns after the time.
constexpr bool columns_after_time(std::span<const std::string_view> row,
                                  const schema::CsvFile& file) {
  if (row.size() + 1 != file.columns.size()) return false;
  for (std::size_t c = 0; c < row.size(); ++c)
    if (row[c] != file.columns[c + 1].name) return false;
  return true;
}
static_assert(columns_after_time(kFormationRow, schema::kFormation));
static_assert(columns_of(kSlamRow, schema::kSlam));
static_assert(columns_of(kLandmarkRow, schema::kLandmarks));
static_assert(columns_of(kFaultRow, schema::kEvents) && columns_of(kOutageRow, schema::kEvents));

inline json names_json(std::span<const std::string_view> names) {
  json out = json::array();
  for (std::string_view n : names) out.push_back(std::string(n));
  return out;
}

/// "columns" (the names of the rows' entries, by table), "kinds" (events.csv's kinds) and
/// "roles" (fleet.csv's roles): the page's only source for the positions and words it uses.
inline void add_schema(json& d) {
  d["columns"] = {{"formation", names_json(kFormationRow)},
                  {"slam", names_json(kSlamRow)},
                  {"landmarks_est", names_json(kLandmarkRow)},
                  {"faults", names_json(kFaultRow)},
                  {"outages", names_json(kOutageRow)}};
  d["kinds"] = names_json(schema::kEventKinds);
  d["roles"] = names_json(schema::kRoles);
}

}  // namespace fleetform::plot::detail::replay_columns
