#pragma once
// The navigating leader's state (docs/navigation.md "In a scenario"): its map, its global path,
// its local planner's last command and the counts behind the navigation metrics. Every buffer is
// sized once at the start (setup_navigation), so the navigation stage does not allocate.
#include <optional>
#include <vector>

#include "fleetform/common/types.hpp"
#include "fleetform/nav/dwa.hpp"
#include "fleetform/nav/grid_planner.hpp"
#include "fleetform/nav/log_odds_grid.hpp"
#include "fleetform/world/occupancy_grid.hpp"

namespace fleetform::sim {

struct NavigationRuntime {
  int leader = -1;                      // robot index; -1 without navigation
  std::optional<nav::LogOddsGrid> map;  // learned (map: unknown); empty with a known map
  world::OccupancyGrid grid;            // what A* plans on: the learned map's values or the truth
  nav::PlannerWorkspace workspace;
  nav::Path path;
  nav::Path narrow_path;  // the fallback's path, planned to bound the preferred one's detour
  std::optional<nav::DwaPlanner> dwa;
  std::vector<double> masked_ranges;   // the leader's scan without the beams ending on robots
  long long masked_tick = -1;          // the tick masked_ranges was made at (-1: never)
  std::vector<double> local_ranges;    // the local planner's: pinned teammates kept
  double pinned_gap_m = 0.0;           // a teammate's body this close to the world cannot give way
  double preferred_clearance_m = 0.0;  // formation: polygon radius + body; body: the body
  double drivable_clearance_m = 0.0;   // the local planner's safety radius + two cells
  double fallback_clearance_m = 0.0;   // the body less two cells
  double used_clearance_m = 0.0;       // the clearance `path` was planned with
  std::size_t goal = 0;                // the goal being driven to (== goals.size(): all reached)
  std::size_t planned_goal = static_cast<std::size_t>(-1);  // the goal `path` leads to
  double last_plan_s = 0.0;
  double v_mps = 0.0, omega_radps = 0.0;  // the local planner's command, held between scans
  // Metrics.
  int replans = 0;
  int goals_reached = 0;
  double time_to_goal_s = -1.0;    // when the last goal was reached; -1: not yet
  double path_length_m = 0.0;      // driven by the leader's axle while navigating
  double min_clearance_m = 1e300;  // least scan reading of the leader (masked) while navigating
  Vec2 last_position = Vec2::Zero();
  bool stuck = false;
  nav::PlanStatus stuck_reason = nav::PlanStatus::found;  // why, once stuck
};

}  // namespace fleetform::sim
