// Participants of the bridge: the configuration choice of docs/ros2.md "Network".
#include "fleetform/ros2/participant.hpp"

#include <cstdlib>
#include <stdexcept>

extern "C" const char fleetform_ros2_loopback_config[];

namespace fleetform::ros2 {

const char* loopback_config() {
  return fleetform_ros2_loopback_config;
}

Entity& Entity::operator=(Entity&& other) noexcept {
  if (this != &other) {
    reset();
    handle_ = other.handle_;
    other.handle_ = 0;
  }
  return *this;
}

void Entity::reset() {
  if (handle_ > 0) dds_delete(handle_);
  handle_ = 0;
}

void check_dds(dds_return_t rc, const std::string& where) {
  if (rc < 0) throw std::runtime_error(where + ": " + dds_strretcode(rc));
}

Entity make_participant(const NetworkOptions& options) {
  // Cyclone's default port mapping (base 7400, domain gain 250) leaves domains 0 ... 232.
  if (options.domain_id < 0 || options.domain_id > 232) {
    throw std::invalid_argument("ROS 2 domain id " + std::to_string(options.domain_id) +
                                " is out of range (0 ... 232)");
  }
  const auto domain = static_cast<dds_domainid_t>(options.domain_id);
  const char* user_uri = std::getenv("CYCLONEDDS_URI");
  const bool own_config = options.network || (user_uri != nullptr && *user_uri != '\0');
  if (!own_config) {
    // The domain made explicitly with the loopback configuration; participants of this process
    // on this domain then share it.
    const dds_entity_t d = dds_create_domain(domain, loopback_config());
    if (d < 0 && d != DDS_RETCODE_PRECONDITION_NOT_MET) {  // not met: it exists already
      check_dds(d, "cannot create DDS domain " + std::to_string(options.domain_id));
    }
  }
  const dds_entity_t participant = dds_create_participant(domain, nullptr, nullptr);
  check_dds(participant,
            "cannot create a DDS participant on domain " + std::to_string(options.domain_id));
  return Entity(participant);
}

}  // namespace fleetform::ros2
