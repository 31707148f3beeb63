// `fleetform run --ros2`: the bridge of the run (docs/ros2.md).
#include "ros2_option.hpp"

#include <charconv>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <string>
#include <vector>

#ifdef FLEETFORM_WITH_ROS2
#include "fleetform/ros2/bridge.hpp"
#endif

namespace fleetform::cli {
namespace {

#ifdef FLEETFORM_WITH_ROS2
/// $ROS_DOMAIN_ID as ROS 2 reads it, or 0.
int environment_domain() {
  const char* text = std::getenv("ROS_DOMAIN_ID");
  if (!text || !*text) return 0;
  int value = 0;
  const auto [end, ec] = std::from_chars(text, text + std::strlen(text), value);
  if (ec != std::errc() || *end != '\0') return -1;  // reported as out of range
  return value;
}
#endif

/// Robots of the scenario that take cmd_vel (`control.source: ros2`).
std::vector<std::string> commanded_robots(const scenario::Scenario& sc) {
  std::vector<std::string> names;
  auto add = [&](const scenario::RobotSpec& r) {
    if (r.control.source == scenario::ReferenceSource::ros2) names.push_back(r.name);
  };
  for (const scenario::RobotSpec& r : sc.robots) add(r);
  if (sc.leader) add(sc.leader->robot);
  return names;
}

/// The first real robot of the scenario (`hardware: ros2`), or null.
const scenario::RobotSpec* first_real_robot(const scenario::Scenario& sc) {
  for (const auto* list : {&sc.followers, &sc.robots}) {
    for (const scenario::RobotSpec& r : *list) {
      if (r.hardware != scenario::Hardware::none) return &r;
    }
  }
  return nullptr;
}

}  // namespace

void add_ros2_options(CLI::App& run, Ros2Args& args) {
  CLI::Option* ros2 = run.add_flag(
      "--ros2", args.enabled,
      "Publish odom, /tf and /clock over ROS 2 (DDS, loopback only by default) and take "
      "cmd_vel for robots with control.source: ros2");
  run.add_option("--ros-domain", args.domain, "ROS 2 domain id (default $ROS_DOMAIN_ID, else 0)")
      ->check(CLI::Range(0, 232))
      ->needs(ros2);
  run.add_option("--realtime", args.realtime,
                 "Simulated seconds per wall-clock second with --ros2 (default 1; 0: as fast as "
                 "possible)")
      ->check(CLI::Range(0.0, 1e6))
      ->needs(ros2);
  run.add_flag("--ros-network", args.network,
               "Use CYCLONEDDS_URI or Cyclone's defaults (the network) instead of loopback only")
      ->needs(ros2);
}

#ifdef FLEETFORM_WITH_ROS2
struct Ros2Run::Impl {
  std::unique_ptr<ros2::Bridge> bridge;
};
#else
struct Ros2Run::Impl {};
#endif

Ros2Run::Ros2Run() : impl_(std::make_unique<Impl>()) {}
Ros2Run::~Ros2Run() = default;

bool Ros2Run::prepare(const Ros2Args& args, const scenario::Scenario& sc,
                      sim::RunOptions& options) {
  const std::vector<std::string> commanded = commanded_robots(sc);
  // Real robots are driven through the bridge, in real time (docs/ros2.md "Real robots").
  if (const scenario::RobotSpec* real = first_real_robot(sc)) {
    if (!args.enabled) {
      std::cerr << "fleetform: robot '" << real->name
                << "' is a real robot (hardware: ros2): the run needs --ros2\n";
      return false;
    }
    if (args.realtime != 1.0) {
      std::cerr << "fleetform: --realtime " << args.realtime << ": robot '" << real->name
                << "' is a real robot (hardware: ros2), and a run with real robots runs in "
                   "real time: --realtime must be 1\n";
      return false;
    }
  }
  if (!args.enabled) {
    for (const std::string& name : commanded) {
      std::cerr << "fleetform: warning: robot '" << name
                << "' has control.source: ros2 but the run has no --ros2: it stays where it is\n";
    }
    return true;
  }
#ifdef FLEETFORM_WITH_ROS2
  ros2::BridgeOptions bridge_options;
  bridge_options.network.domain_id = args.domain ? *args.domain : environment_domain();
  bridge_options.network.network = args.network;
  bridge_options.realtime_factor = args.realtime;
  try {
    impl_->bridge = std::make_unique<ros2::Bridge>(bridge_options);
  } catch (const std::invalid_argument& e) {
    std::cerr << "fleetform: --ros2: " << e.what() << " (ROS_DOMAIN_ID or --ros-domain)\n";
    return false;
  }
  ros2::Bridge* bridge = impl_->bridge.get();
  auto previous = options.on_start;
  options.on_start = [bridge, previous](sim::Simulation& simulation) {
    bridge->attach(simulation);
    if (previous) previous(simulation);
  };
  return true;
#else
  (void)options;
  std::cerr << "fleetform: --ros2: this fleetform was built without ROS 2 support (it needs "
               "cyclonedds-dev and cyclonedds-tools at build time; docs/ros2.md)\n";
  return false;
#endif
}

}  // namespace fleetform::cli
