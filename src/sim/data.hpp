#pragma once
// The mutable half of a simulation, in the manner of MuJoCo's mjData: every array the stages
// change, for one Model. Robot parameters live in the Model only; what faults change (who is in
// the world, who stopped, who leads) is data here, and the quantities derived from it (a body's
// radius in the field, pair repulsion) are set in one place: refresh_membership().
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "fleetform/common/rng.hpp"
#include "fleetform/control/dynamic_controller.hpp"
#include "fleetform/control/nn_velocity_batch.hpp"
#include "fleetform/formation/communication.hpp"
#include "fleetform/formation/fields.hpp"
#include "fleetform/formation/neighbor_grid.hpp"
#include "fleetform/formation/path_trail.hpp"
#include "fleetform/model/plant.hpp"
#include "fleetform/model/plant_batch.hpp"
#include "fleetform/reference/path.hpp"
#include "fleetform/sim/model.hpp"
#include "fleetform/sim/simulation.hpp"
#include "fleetform/slam/ekf_slam.hpp"
#include "fleetform/slam/sensors.hpp"
#include "fleetform/world/bodies.hpp"
#include "fleetform/world/ray_fan.hpp"
#include "sim/navigation_runtime.hpp"

namespace fleetform::sim {

class MetricsRecorder;

/// The mutable state of one robot.
struct RobotData {
  Role role = Role::robot;      // now: a successor becomes a leader
  model::RobotState state;      // truth
  model::RobotState estimate;   // what its controller believes (the SLAM leader: its EKF pose)
  std::string controller_name;  // the dynamic controller's type, or what set_controller named it
  std::unique_ptr<control::DynamicController> controller;  // null for a virtual leader
  bool ideal_kinematic = false;  // kinematic-level controller: v = v_c instantly
  // Its nn_velocity controller runs as lane i % kNetLanes of Data::nn_batches[i / kNetLanes],
  // which holds the weights that learn (the controller's own network is left behind).
  bool in_nn_batch = false;
  // Its controller is not thread-safe (DynamicController::thread_safe): the control stage runs it
  // on the stepping thread, after the parallel pass (its index is in Data::caller_controllers).
  bool on_caller_thread = false;
  std::optional<reference::Path> path;  // a successor gets its fallen leader's, shifted
  reference::Reference reference;       // desired motion of P at the current tick
  Vec2 torques = Vec2::Zero();          // applied (saturated) wheel torques
  Vec2 velocity_command = Vec2::Zero();
  // `control.source: ros2`: the last velocity command from outside (v, omega) and the simulated
  // time it was given at (-inf: never).
  Vec2 velocity_input = Vec2::Zero();
  double velocity_input_stamp_s = -std::numeric_limits<double>::infinity();
  // `hardware: ros2`: whether a measured state came yet (until then it waits at its start, sent
  // (0, 0)) and the simulated time of the newest (0 before the first: the timeout runs from t = 0).
  // Its command to send is velocity_command.
  bool measured = false;
  double measured_stamp_s = 0.0;
  // Followers: the reference filter (docs/design.md §4) and the slot of fixed_orientation mode.
  Vec2 virtual_point = Vec2::Zero();
  Vec2 previous_desired_velocity = Vec2::Zero();
  Vec2 filtered_acceleration = Vec2::Zero();
  bool reference_started = false;
  int slot = -1;
  // Faults: a halted robot keeps halt_state and applies no torque; one not in the world (removed,
  // or not joined yet) has no body, no neighbour, no contact.
  bool halted = false;
  bool in_world = true;
  model::RobotState halt_state;
};

/// A formation now (faults change its members, its leader and its polygon).
struct GroupData {
  int leader = -1;
  std::vector<int> followers;
  double target_radius_m = 0.0;   // rho in force (the adapted one under `formation.adapt`)
  double nominal_radius_m = 0.0;  // rho of the polygon with these followers, L the scenario's
  double spacing_m = 0.0;         // L in force: the scenario's, scaled with rho when adapted
};

/// `formation.adapt` of the first group (stages/formation_adapt.cpp).
struct AdaptRuntime {
  std::vector<double> masked_ranges;  // the leader's scan without its teammates
  double follower_body_m = 0.0;       // the largest body radius of the followers (m)
  double wanted_radius_m = 0.0;       // rho* from the leader's latest scan (m)
  double adapted_time_s = 0.0;        // time the polygon in force was below its nominal size
  double min_radius_m = 0.0;          // the least radius in force (m)
  // mode column: the leader's driven path (its control point), whether the followers are in
  // line now, their order on the line (robot ids, the first right behind the leader), where each
  // falls in line (by robot id; read by the field), and the leader's distance driven since the
  // last scan that needed the column.
  formation::PathTrail trail;
  bool in_column = false;
  std::vector<int> column_order;
  std::vector<Vec2> path_points;
  std::vector<Vec2> column_targets;           // by rank: scratch of PathTrail::points_behind
  std::vector<std::pair<double, int>> ranks;  // scratch of the ordering (reserved)
  Vec2 last_leader_point = Vec2::Zero();
  double since_narrow_m = 0.0;
  double column_time_s = 0.0;
};

/// What the followers of one group read of it, built once per tick (docs/design.md §4).
struct GroupField {
  Vec2 broadcast_point = Vec2::Zero();     // the leader's own estimate of its control point
  Vec2 broadcast_velocity = Vec2::Zero();  // ... and of its velocity
  Vec2 true_centre = Vec2::Zero();         // its true control point (relative sensing)
};

/// The SLAM leader's filter and sensing.
struct SlamRuntime {
  std::unique_ptr<slam::EkfSlam> filter;  // null without SLAM
  std::vector<slam::LandmarkObservation> observations;
  Rng rng{1};
  slam::OdometryReading last_odometry;
  std::vector<std::uint8_t> observed;  // per true landmark: seen at least once
  int observed_count = 0;
  double v_sum = 0.0, omega_sum = 0.0;  // the leader's body velocities summed over the sub-steps
};

/// Why the stages stopped the run (Status::diverged); robot < 0 while they did not.
struct Divergence {
  int robot = -1;
  double t_s = 0.0;
  const char* what = "";
};

struct Data {
  long long tick = 0;  // control ticks done: the time is tick * dt.control
  std::vector<RobotData> robots;
  std::vector<GroupData> groups;
  // Per robot, derived by refresh_membership(): the body radius the field sees (0 without a
  // body, when out of the world or stopped: a stopped body is one of halted_bodies instead) and
  // whether the robot takes part in the followers' pair repulsion.
  std::vector<double> body_radii;
  std::vector<std::uint8_t> pair_repulsive;
  std::vector<formation::CircleObstacle> halted_bodies;  // robots stopped by a fault
  // Per tick: the points the field reads, the neighbour grid and each group's broadcast.
  std::vector<Vec2> control_points, axles;
  formation::NeighborGrid grid;
  std::vector<GroupField> group_fields;
  // The leader's broadcast over the radio, one channel per group; empty when the radio is ideal.
  std::vector<formation::BroadcastChannel> channels;
  // Sensing noise of the followers: one stream per robot, so that the draws do not depend on the
  // order in which robots are computed. Empty without noise.
  std::vector<Rng> noise_rngs;
  SlamRuntime slam;
  NavigationRuntime nav;  // the navigating leader's map, path and command (stages/navigation.cpp)
  AdaptRuntime adapt;     // the polygon's size through gaps (stages/formation_adapt.cpp)
  // Lidar scans (stages/lidar.cpp): the latest ranges, laid out by Model::scan_offset; one noise
  // stream per robot with a lidar (empty without any); the bodies the beams see, rebuilt at each
  // scan tick from body_centres / body_radii_m (reserved: no allocation).
  std::vector<double> scans;
  std::vector<Rng> lidar_rngs;
  std::vector<world::FanScratch> lidar_scratch;  // one per thread slot (setup_lidar_scratch)
  world::BodyIndex bodies;
  std::vector<Vec2> body_centres;
  std::vector<double> body_radii_m;
  // The batched nn_velocity controllers, one per block of control::kNetLanes consecutive robots
  // (null for a block without one); empty unless the batched kernels are in use.
  std::vector<std::unique_ptr<control::NnVelocityBatch>> nn_batches;
  // The robots whose controller runs on the stepping thread, in robot order (set_controller).
  std::vector<std::size_t> caller_controllers;
  // The disturbance's sines: trig[slot * substeps + s] for sub-step s of the current tick.
  std::vector<model::DisturbanceTrig> trig;
  std::size_t next_fault = 0;  // into Model::faults
  // Events of the current tick; reserved for the most a tick can hold (no allocation).
  std::vector<FaultEvent> fault_events;
  std::vector<MessageEvent> message_events;
  // Per robot: set by the parallel stages when its state or command is not finite; read in robot
  // order, so the first divergence reported is the lowest index's.
  std::vector<std::uint8_t> failed;
  // Per robot, what the metrics' torque sums take of the commands just computed (control stage,
  // note_torques): |tau|^2, and 0 for a robot the sums skip, else 1 + its saturated wheels. Read
  // in robot order on the stepping thread, from these few cache lines rather than every robot's
  // data, which the other threads wrote.
  std::vector<double> torque_sq;
  std::vector<std::uint8_t> torque_tally;
  Divergence divergence;
  std::unique_ptr<MetricsRecorder> recorder;  // the running sums behind metrics.json

  /// Everything at t = 0 (the commands not computed yet: Simulation runs the command stages).
  explicit Data(const Model& model);
  ~Data();
  Data(Data&&) noexcept;
  Data& operator=(Data&&) noexcept;
};

/// Control point P of robot i's true state; a virtual leader is a point: its P is its position.
inline Vec2 control_point(const Model& m, const Data& d, std::size_t i) {
  const model::RobotState& s = d.robots[i].state;
  return m.robots[i].has_body() ? model::control_point(s, m.robots[i].params.lookahead)
                                : Vec2(s.x, s.y);
}

/// Radius of robot i's body in the world (contacts, views): 0 without a body or out of the world.
inline double world_body_radius_m(const Model& m, const Data& d, std::size_t i) {
  return m.robots[i].has_body() && d.robots[i].in_world ? m.robots[i].params.body_radius : 0.0;
}

/// Robot i's controller's weight norms: its batch lane's when it runs in one, else its own.
std::optional<control::WeightNorms> weight_norms(const Data& d, std::size_t i);

/// The one rule for body_radii[i] and pair_repulsive[i] from robot i's role and fault flags.
void refresh_membership(const Model& m, Data& d, std::size_t i);

/// The state a virtual leader shows at time t: its point on the path, heading of its velocity.
void update_virtual_leader(RobotData& leader, double t_s);

/// fixed_orientation mode: the slots 0..n-1 of group g's polygon in force, assigned by angle (the
/// cyclic shift with the least squared travel, so no paths cross; formation::assign_slots). Also
/// after a fault: the slot numbers of n followers mean nothing for n - 1 (slot n - 1 would
/// coincide with slot 0). Ring mode has no slots: the followers spread by pair repulsion.
void assign_group_slots(const Model& m, Data& d, std::size_t g);

}  // namespace fleetform::sim
