// ROS 2's QoS profiles (docs/ros2.md "Topics").
#include "fleetform/ros2/qos.hpp"

namespace fleetform::ros2 {
namespace {

Qos make(dds_reliability_kind_t reliability, int depth) {
  Qos qos(dds_create_qos());
  dds_qset_reliability(qos.get(), reliability, DDS_MSECS(100));
  dds_qset_durability(qos.get(), DDS_DURABILITY_VOLATILE);
  dds_qset_history(qos.get(), DDS_HISTORY_KEEP_LAST, depth);
  return qos;
}

}  // namespace

Qos default_qos(int depth) {
  return make(DDS_RELIABILITY_RELIABLE, depth);
}

Qos sensor_data_qos() {
  return make(DDS_RELIABILITY_BEST_EFFORT, 5);
}

Qos any_writer_qos(int depth) {
  return make(DDS_RELIABILITY_BEST_EFFORT, depth);
}

}  // namespace fleetform::ros2
