#pragma once
// The ROS 2 bridge of a simulation (docs/ros2.md): an observer that publishes every simulated
// robot's odometry, the transforms and the clock over DDS as ROS 2 nodes see them, and feeds the
// velocity commands of /<robot>/cmd_vel to the robots with `control.source: ros2`. No ROS
// installation is needed: Cyclone DDS with ROS 2's message types (ros2/idl/).
#include <cstddef>
#include <cstdint>
#include <memory>

#include "fleetform/ros2/messages.hpp"
#include "fleetform/ros2/participant.hpp"
#include "fleetform/sim/simulation.hpp"

namespace fleetform::ros2 {

struct BridgeOptions {
  NetworkOptions network;  // domain id and which Cyclone configuration (loopback by default)
  /// Pacing: simulated time runs at this many times the wall clock (1 = real time, the default
  /// of `fleetform run --ros2`); 0 = as fast as the machine steps it. @pre finite and >= 0.
  double realtime_factor = 1.0;
  /// @throws std::invalid_argument naming the bad option.
  void validate() const;
};

/// Publishes, per robot with a body (virtual leaders have none; robots out of the world are
/// skipped): /<ns>/odom (nav_msgs/Odometry) and /tf (world -> <ns>/odom -> <ns>/base_link) at
/// every log tick, /clock at every control tick; takes /<ns>/cmd_vel (geometry_msgs/Twist:
/// linear.x, angular.z) for each robot with `control.source: ros2` at every control tick. <ns> is
/// ros_namespace(robot name). A real robot (`hardware: ros2`, docs/ros2.md "Real robots") is the
/// other way round: its /<ns>/odom is read at every control tick (world = start ⊕ odom, given to
/// Simulation::set_measured_state) and Simulation::hardware_command is sent on /<ns>/cmd_vel; /tf
/// gets only its world -> <ns>/odom. A real robot's loss is reported on stderr.
class Bridge : public sim::Observer {
 public:
  /// @throws std::invalid_argument for bad options.
  explicit Bridge(BridgeOptions options = {});
  ~Bridge() override;
  Bridge(const Bridge&) = delete;
  Bridge& operator=(const Bridge&) = delete;

  /// Joins the DDS domain, makes the topics, writers and readers for `simulation`'s robots and
  /// attaches itself to it as an observer. Call once, before the simulation is stepped.
  /// @throws std::logic_error when called twice or after stepping began; std::invalid_argument
  ///         when two robots get the same ROS namespace, or when the scenario has a real robot
  ///         and the realtime factor is not 1; std::runtime_error when DDS fails.
  void attach(sim::Simulation& simulation);

  void on_start(const sim::Simulation& simulation) override;
  void on_log(const sim::Simulation& simulation) override;
  void on_tick(const sim::Simulation& simulation) override;
  /// Sends (0, 0) to every real robot, so that none drives on after the run.
  void on_finish(const sim::Simulation& simulation, sim::Status status) override;

  /// Publishes one lidar scan of robot `robot` (index in robots()) on /<ns>/scan with the
  /// sensor-data QoS, in frame <ns>/base_link. The simulation's lidar feeds it once it exposes its
  /// scans; until then only code that has scans calls it. @pre attach() was called and robot
  /// < robots().size(). @throws std::logic_error or std::out_of_range otherwise.
  void publish_scan(std::size_t robot, double t_s, const ScanView& scan);

  /// Velocity commands taken so far (all robots), for the curious and the tests.
  std::uint64_t commands_received() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fleetform::ros2
