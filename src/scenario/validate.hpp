#pragma once
// Validation shared by the YAML reader (which places each error at its line and column) and the
// public scenario::validate (for scenarios built in code). The limits below are documented in
// docs/scenario.md ("Limits").
#include <string>

#include "fleetform/common/config_error.hpp"
#include "fleetform/scenario/scenario.hpp"
#include "fleetform/scenario/yaml_archive.hpp"  // message_excerpt

namespace fleetform::scenario {

/// Any number of the scenario (gains, masses, noise, ...): finite and |x| <= this. Far beyond any
/// physical value (1e12 N m is "no torque limit"), and far enough from overflow that sums and
/// squares of such values stay finite.
inline constexpr double kMaxMagnitude = 1e12;
/// Positions and lengths in the world (m): starts (and their heading, rad), waypoints, path
/// centres and radii, landmarks, obstacles, landmark rectangles, squad offsets and the farthest
/// squad copy.
inline constexpr double kMaxPosition = 1e6;
/// duration / dt.control, dt.log / dt.control and the control ticks between two SLAM scans.
inline constexpr double kMaxControlTicks = 1e10;
/// duration / dt.physics, and with it dt.control / dt.physics.
inline constexpr double kMaxPhysicsSteps = 1e12;
/// Robots of the fleet: squads.count * (followers + 1) + robots.
inline constexpr int kMaxRobots = 200000;
/// world.generate_landmarks.count.
inline constexpr int kMaxGeneratedLandmarks = 10000;
/// Hidden units of every robot's network together (~160 bytes each).
inline constexpr double kMaxFleetHiddenUnits = 1e7;

/// A number for a message: "1e19" for large ones, "3.33" or "120" otherwise.
std::string format_number(double value);

/// The fault schedule's problems (validate_faults.cpp), keyed as validation_errors keys them.
void validate_faults(const Scenario& scenario, ConfigErrors& errors);

/// Real robots (`hardware: ros2`): their timeout and what they cannot be (validate_hardware.cpp).
void validate_hardware(const Scenario& scenario, ConfigErrors& errors);

/// Duplicate robot names (at the second one) and names with control characters.
void validate_names(const Scenario& scenario, ConfigErrors& errors);

/// The world's polygons, walls, bounds and map, starts and landmarks outside every obstacle, the
/// lidars, output.scans_every and output.map_every (validate_world.cpp).
void validate_geometry(const Scenario& scenario, ConfigErrors& errors);

/// Every problem of the scenario, keyed by its full key path ("followers[1].mass").
ConfigErrors validation_errors(const Scenario& scenario);

}  // namespace fleetform::scenario
