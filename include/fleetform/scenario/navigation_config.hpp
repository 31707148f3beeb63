#pragma once
// The leader's navigation (scenario key `leader.navigation`, docs/navigation.md "In a scenario"):
// goals visited in order, reached by A* on a grid (learned from the lidar or the world's own) and
// the dynamic window against the latest scan, instead of a path given in advance.
#include <vector>

#include "fleetform/common/config_error.hpp"
#include "fleetform/common/named_enum.hpp"
#include "fleetform/common/types.hpp"

namespace fleetform::scenario {

/// Where the grid the leader plans on comes from.
enum class NavigationMap {
  unknown,  // learned from the leader's lidar as it drives (needs `lidar` on the leader)
  known,    // the world's obstacles, rasterised at the start
};
/// The global planner (one for now: A* on the grid, docs/navigation.md).
enum class NavigationPlanner { astar };
/// What the global path keeps clear: the whole formation's polygon when a passage allows it
/// (falling back to the body), or the leader's body only.
enum class NavigationClearance { formation, body };
/// The local planner (one for now: the dynamic window).
enum class NavigationLocal { dwa };

}  // namespace fleetform::scenario

template <>
struct fleetform::EnumNames<fleetform::scenario::NavigationMap> {
  static constexpr std::array values = {
      std::pair{scenario::NavigationMap::unknown, std::string_view("unknown")},
      std::pair{scenario::NavigationMap::known, std::string_view("known")}};
};
template <>
struct fleetform::EnumNames<fleetform::scenario::NavigationPlanner> {
  static constexpr std::array values = {
      std::pair{scenario::NavigationPlanner::astar, std::string_view("astar")}};
};
template <>
struct fleetform::EnumNames<fleetform::scenario::NavigationClearance> {
  static constexpr std::array values = {
      std::pair{scenario::NavigationClearance::formation, std::string_view("formation")},
      std::pair{scenario::NavigationClearance::body, std::string_view("body")}};
};
template <>
struct fleetform::EnumNames<fleetform::scenario::NavigationLocal> {
  static constexpr std::array values = {
      std::pair{scenario::NavigationLocal::dwa, std::string_view("dwa")}};
};

namespace fleetform::scenario {

struct NavigationConfig {
  std::vector<Vec2> goals;      // m, visited in order (at least one)
  double goal_tolerance = 0.3;  // m, > 0: the leader's control point this close = reached
  NavigationMap map = NavigationMap::unknown;
  double grid_resolution = 0.1;  // m per cell, in [0.01, 10]
  NavigationPlanner planner = NavigationPlanner::astar;
  NavigationClearance clearance = NavigationClearance::formation;
  NavigationLocal local = NavigationLocal::dwa;
  /// s, > 0: re-plan at least this often even when the path stays free; 0: only when the path is
  /// blocked by newly seen cells or the goal changed.
  double replan_period = 0.0;
  double max_speed = 0.4;  // m/s, > 0: the dynamic window's v_max

  /// Appends one error per invalid field (key = YAML key); never throws.
  void validate(ConfigErrors& errors) const;
};

}  // namespace fleetform::scenario
