#pragma once
// The runtime fleet: one RobotRuntime per robot (physical or virtual), built from a Scenario with
// the squads expanded, and the groups (one leader and its followers) of the formations.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "fleetform/common/rng.hpp"
#include "fleetform/control/dynamic_controller.hpp"
#include "fleetform/control/kinematic_law.hpp"
#include "fleetform/model/plant.hpp"
#include "fleetform/reference/path.hpp"
#include "fleetform/scenario/scenario.hpp"
#include "fleetform/sim/simulation.hpp"

namespace fleetform::sim {

struct RobotRuntime {
  std::string name;
  Role role = Role::robot;
  int group = -1;
  model::RobotParams params;
  model::DisturbancePhases phases;
  model::RobotState state;     // truth
  model::RobotState estimate;  // what the robot's controller believes (SLAM leader: EKF pose)
  control::KinematicLawConfig kinematic;
  std::string controller_name;  // the dynamic controller's type, or what set_controller named it
  std::unique_ptr<control::DynamicController> controller;
  std::optional<reference::Path> path;
  reference::Reference reference;  // desired motion of P at the current tick
  Vec2 torques = Vec2::Zero();     // applied (saturated) wheel torques
  bool ideal_kinematic = false;    // kinematic-level controller: v = v_c instantly
  Vec2 velocity_command = Vec2::Zero();
  bool saturated = false;
  // Followers: reference generation state (docs/design.md §4).
  Vec2 virtual_point = Vec2::Zero();
  Vec2 previous_desired_velocity = Vec2::Zero();
  Vec2 filtered_acceleration = Vec2::Zero();
  bool reference_started = false;
  int slot = -1;
  // Faults: a halted robot keeps its pose and applies no torque; an inactive one is not in the
  // world (removed, or not joined yet): no body, no neighbour, no contact.
  bool halted = false;
  bool active = true;
  model::RobotState halt_state;

  bool has_body() const { return role != Role::virtual_leader; }
  /// Control point P of the true state; a virtual leader is a point, its P is its position.
  Vec2 control_point() const;
  /// Radius of the body disc; 0 for a virtual leader, which has no body.
  double body_radius_m() const { return has_body() && active ? params.body_radius : 0.0; }
};

struct Group {
  int leader = -1;
  std::vector<int> followers;
  double target_radius_m = 0.0;
};

struct Fleet {
  std::vector<RobotRuntime> robots;
  std::vector<Group> groups;
};

/// Builds the fleet; controllers are seeded from the scenario seed and the robot index.
Fleet build_fleet(const scenario::Scenario& scenario);

/// The state a virtual leader shows at time t: its point on the path, heading of its velocity.
void update_virtual_leader(RobotRuntime& leader, double t_s);

}  // namespace fleetform::sim
