// ROS 2 names of robots and DDS topics (docs/ros2.md "Topics").
#include "fleetform/ros2/names.hpp"

#include <stdexcept>

namespace fleetform::ros2 {

std::string ros_namespace(std::string_view robot_name) {
  if (robot_name.empty()) throw std::invalid_argument("ros_namespace: the robot name is empty");
  std::string out;
  out.reserve(robot_name.size() + 1);
  // ROS 2 name tokens: letters, digits and underscores, not starting with a digit.
  if (robot_name.front() >= '0' && robot_name.front() <= '9') out.push_back('_');
  for (const char c : robot_name) {
    const bool ok =
        (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
    out.push_back(ok ? c : '_');
  }
  return out;
}

std::string dds_topic(std::string_view ros_topic) {
  // ROS 2's DDS mapping: topics in the `rt` namespace; "/x" -> "rt/x".
  std::string out = "rt";
  if (ros_topic.empty() || ros_topic.front() != '/') out.push_back('/');
  out.append(ros_topic);
  return out;
}

}  // namespace fleetform::ros2
