#pragma once
// ROS 2's QoS profiles as DDS QoS (docs/ros2.md "Topics"): rclcpp's default (reliable, volatile,
// keep last N) and its sensor-data profile (best effort, volatile, keep last 5).
#include <dds/dds.h>

#include <memory>

namespace fleetform::ros2 {

struct QosDeleter {
  void operator()(dds_qos_t* qos) const { dds_delete_qos(qos); }
};
using Qos = std::unique_ptr<dds_qos_t, QosDeleter>;

/// Reliable, volatile, keep last `depth` (rclcpp's default has depth 10). @pre depth >= 1.
Qos default_qos(int depth = 10);
/// Best effort, volatile, keep last 5 (rclcpp::SensorDataQoS), for /<robot>/scan.
Qos sensor_data_qos();
/// Best effort, keep last `depth`: a reader that matches reliable and best-effort writers alike
/// (the bridge's cmd_vel readers; teleop nodes publish either way).
Qos any_writer_qos(int depth = 10);

}  // namespace fleetform::ros2
