#pragma once
// `fleetform run --ros2 [--ros-domain N] [--realtime FACTOR] [--ros-network]` (docs/ros2.md): the
// options and the bridge they attach to the run.
#include <CLI/CLI.hpp>
#include <memory>
#include <optional>

#include "fleetform/scenario/scenario.hpp"
#include "fleetform/sim/run.hpp"

namespace fleetform::cli {

struct Ros2Args {
  bool enabled = false;
  std::optional<int> domain;  // default: $ROS_DOMAIN_ID, else 0
  double realtime = 1.0;      // simulated s per wall-clock s; 0: as fast as possible
  bool network = false;       // Cyclone's own configuration instead of the loopback one
};

/// Adds --ros2, --ros-domain, --realtime and --ros-network to `run`.
void add_ros2_options(CLI::App& run, Ros2Args& args);

/// The bridge of one run: attached through options.on_start when args.enabled. Keeps it alive
/// for the run. Without --ros2, warns (stderr) about robots that wait for cmd_vel in vain.
class Ros2Run {
 public:
  Ros2Run();
  ~Ros2Run();
  /// @return false (after a message on stderr) when --ros2 was asked for but this fleetform was
  ///         built without ROS 2 support, or when an option is bad.
  bool prepare(const Ros2Args& args, const scenario::Scenario& sc, sim::RunOptions& options);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fleetform::cli
