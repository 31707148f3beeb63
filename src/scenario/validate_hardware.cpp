// Validation of real robots (`hardware: ros2`, docs/ros2.md "Real robots"): a real robot is a
// follower or a standalone robot whose state comes from its odometry and whose command fleetform
// sends, so it takes no cmd_vel of its own, carries no simulated lidar, is not copied into squads
// and does not join later; `lost` is what a run reports for one, never a scheduled fault.
#include <algorithm>
#include <cmath>
#include <string>
#include <tuple>

#include "validate.hpp"

namespace fleetform::scenario {
namespace {

std::string entry_key(const char* list, std::size_t i) {
  return std::string(list) + "[" + std::to_string(i) + "]";
}

void check_real_robot(const Scenario& sc, const RobotSpec& spec, const std::string& prefix,
                      ConfigErrors& errors) {
  if (spec.hardware == Hardware::none) return;
  require(errors, std::isfinite(spec.hardware_timeout) && spec.hardware_timeout > 0.0,
          prefix + ".hardware_timeout",
          "must be finite and > 0 s (how long a real robot's odometry may be silent)");
  for (const auto& [key, limit, unit] :
       {std::tuple{".hardware_max_speed", spec.hardware_max_speed, "m/s"},
        std::tuple{".hardware_max_turn_rate", spec.hardware_max_turn_rate, "rad/s"}}) {
    require(errors, !limit || (std::isfinite(*limit) && *limit > 0.0), prefix + key,
            std::string("must be finite and > 0 ") + unit + " (or absent: no limit)");
  }
  require(errors, spec.control.source == ReferenceSource::path, prefix + ".control.source",
          "a real robot (`hardware: ros2`) gets its cmd_vel from fleetform's formation and "
          "kinematic laws; it cannot also take velocity commands from outside");
  require(errors, !spec.lidar.has_value(), prefix + ".lidar",
          "a real robot has no simulated lidar (its own scans are its own)");
  require(errors, sc.squads.count <= 1, prefix + ".hardware",
          "squads copy the formation, and a real robot cannot be copied: use squads.count 1");
  const bool joins = std::any_of(sc.faults.begin(), sc.faults.end(), [&](const Fault& f) {
    return f.robot == spec.name && f.kind == FaultKind::join;
  });
  require(errors, !joins, prefix + ".hardware",
          "a real robot is in the world from the start: it cannot `join` later");
}

}  // namespace

void validate_hardware(const Scenario& sc, ConfigErrors& errors) {
  if (sc.leader) {
    require(errors, sc.leader->robot.hardware == Hardware::none, "leader.hardware",
            "a leader cannot be a real robot: `hardware: ros2` is for followers and robots");
  }
  for (std::size_t i = 0; i < sc.followers.size(); ++i) {
    check_real_robot(sc, sc.followers[i], entry_key("followers", i), errors);
  }
  for (std::size_t i = 0; i < sc.robots.size(); ++i) {
    check_real_robot(sc, sc.robots[i], entry_key("robots", i), errors);
  }
  for (std::size_t i = 0; i < sc.faults.size(); ++i) {
    require(errors, sc.faults[i].kind != FaultKind::lost, entry_key("faults", i) + ".kind",
            "`lost` is what a run reports for a real robot whose odometry stopped; schedule "
            "stop, remove or join");
  }
}

}  // namespace fleetform::scenario
