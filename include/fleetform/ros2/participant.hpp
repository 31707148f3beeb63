#pragma once
// A DDS participant for ROS 2 traffic and the Cyclone configuration it starts from
// (docs/ros2.md "Network"): by default the loopback interface only, unicast discovery at
// 127.0.0.1, no multicast, whatever Cyclone's own defaults are.
#include <dds/dds.h>

#include <string>

namespace fleetform::ros2 {

/// The loopback-only Cyclone DDS configuration (the text of ros2/cyclonedds-loopback.xml).
const char* loopback_config();

/// Owns one DDS entity (participant, topic, reader, writer) and deletes it (and its children).
class Entity {
 public:
  Entity() = default;
  explicit Entity(dds_entity_t handle) : handle_(handle) {}
  ~Entity() { reset(); }
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;
  Entity(Entity&& other) noexcept : handle_(other.handle_) { other.handle_ = 0; }
  Entity& operator=(Entity&& other) noexcept;
  dds_entity_t get() const { return handle_; }
  void reset();

 private:
  dds_entity_t handle_ = 0;
};

/// Which Cyclone configuration a participant gets.
struct NetworkOptions {
  int domain_id = 0;     // ROS_DOMAIN_ID: 0 ... 232 (Cyclone's port mapping)
  bool network = false;  // true (`--ros-network`): Cyclone's configuration from CYCLONEDDS_URI,
                         // or its defaults (every interface, multicast) without one
};

/// Creates the domain (with the loopback configuration unless options.network or the
/// environment's CYCLONEDDS_URI says otherwise) and a participant on it.
/// @pre 0 <= options.domain_id <= 232. @throws std::invalid_argument for a bad domain id;
///      std::runtime_error (with Cyclone's message) when the domain or participant cannot be made.
Entity make_participant(const NetworkOptions& options);

/// "where: <Cyclone's message for rc>" when rc < 0, else nothing. @throws std::runtime_error.
void check_dds(dds_return_t rc, const std::string& where);

}  // namespace fleetform::ros2
