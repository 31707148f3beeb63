// NavigationConfig::validate: its own fields; what depends on the rest of the scenario (a path
// given too, the lidar, the bounds) is checked with the scenario (validate.cpp).
#include "fleetform/scenario/navigation_config.hpp"

#include <cmath>

namespace fleetform::scenario {

void NavigationConfig::validate(ConfigErrors& errors) const {
  require(errors, !goals.empty(), "goals", "must list at least one goal [x, y]");
  for (std::size_t i = 0; i < goals.size(); ++i) {
    require(errors, std::isfinite(goals[i].x()) && std::isfinite(goals[i].y()),
            "goals[" + std::to_string(i) + "]", "must be finite");
  }
  require(errors, std::isfinite(goal_tolerance) && goal_tolerance > 0.0, "goal_tolerance",
          "must be > 0 m");
  require(errors, !to_string(map).empty(), "map", "must be " + enum_choices<NavigationMap>());
  require(errors,
          std::isfinite(grid_resolution) && grid_resolution >= 0.01 && grid_resolution <= 10.0,
          "grid_resolution", "must be in [0.01, 10] m");
  require(errors, !to_string(planner).empty(), "planner",
          "must be " + enum_choices<NavigationPlanner>());
  require(errors, !to_string(clearance).empty(), "clearance",
          "must be " + enum_choices<NavigationClearance>());
  require(errors, !to_string(local).empty(), "local", "must be " + enum_choices<NavigationLocal>());
  require(errors, std::isfinite(replan_period) && replan_period >= 0.0, "replan_period",
          "must be >= 0 s (0: only when the path is blocked or the goal changed)");
  require(errors, std::isfinite(max_speed) && max_speed > 0.0 && max_speed <= 10.0, "max_speed",
          "must be in (0, 10] m/s");
}

}  // namespace fleetform::scenario
