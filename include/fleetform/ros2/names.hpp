#pragma once
// ROS 2 names of the simulated robots (docs/ros2.md "Topics"): a robot's topics live under its
// namespace /<robot>/, and DDS topic names carry ROS 2's `rt` prefix.
#include <string>
#include <string_view>

namespace fleetform::ros2 {

/// A robot name as a ROS 2 name token: every character other than [A-Za-z0-9_] becomes '_'
/// (squad robots: `follower1-2` -> `follower1_2`), and a leading digit gets a '_' before it.
/// @pre name is not empty. @throws std::invalid_argument otherwise.
std::string ros_namespace(std::string_view robot_name);

/// The DDS topic of a ROS 2 topic: "/leader/odom" -> "rt/leader/odom".
std::string dds_topic(std::string_view ros_topic);

}  // namespace fleetform::ros2
