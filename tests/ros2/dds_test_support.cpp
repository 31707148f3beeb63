// Support of the ROS 2 tests (dds_test_support.hpp).
#include "ros2/dds_test_support.hpp"

#include <dds/ddsi/ddsi_serdata.h>
#include <sys/wait.h>

#include <chrono>
#include <cstdlib>
#include <thread>

namespace fleetform::testing {
namespace {

// CTest sets CYCLONEDDS_URI for these tests; the binary sets it again itself, whatever it was,
// before any participant exists, so that no test ever runs with Cyclone's defaults (every
// interface, multicast) or another configuration. The played nodes inherit it.
const bool kLoopbackOnly = [] {
  setenv("CYCLONEDDS_URI", "file://" FLEETFORM_SOURCE_DIR "/ros2/cyclonedds-loopback.xml", 1);
  return true;
}();

}  // namespace

std::vector<unsigned char> cyclone_cdr(const dds_topic_descriptor_t* desc, const void* sample,
                                       const std::string& topic_name) {
  std::vector<unsigned char> out;
  const dds_entity_t participant = dds_create_participant(test_domain(0), nullptr, nullptr);
  if (participant < 0) return out;
  const dds_entity_t topic =
      dds_create_topic(participant, desc, topic_name.c_str(), nullptr, nullptr);
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 1);
  const dds_entity_t reader = dds_create_reader(participant, topic, qos, nullptr);
  const dds_entity_t writer = dds_create_writer(participant, topic, qos, nullptr);
  dds_delete_qos(qos);
  if (topic > 0 && reader > 0 && writer > 0 && dds_write(writer, sample) == DDS_RETCODE_OK) {
    for (int attempt = 0; attempt < 200 && out.empty(); ++attempt) {
      struct ddsi_serdata* data = nullptr;
      dds_sample_info_t info;
      if (dds_takecdr(reader, &data, 1, &info, DDS_ANY_STATE) == 1) {
        out.resize(ddsi_serdata_size(data));
        ddsi_serdata_to_ser(data, 0, out.size(), out.data());
        ddsi_serdata_unref(data);
      } else {
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
      }
    }
  }
  dds_delete(participant);
  return out;
}

int test_domain(int offset) {
  return 40 + offset;
}

Player::Player(const std::string& arguments) {
  const std::string command = std::string(FLEETFORM_ROS2_PLAYER) + " " + arguments;
  pipe_ = popen(command.c_str(), "r");
}

Player::~Player() {
  if (pipe_) pclose(pipe_);
}

int Player::finish(std::vector<std::string>& lines) {
  if (!pipe_) return -1;
  char buffer[4096];
  while (std::fgets(buffer, sizeof buffer, pipe_)) {
    std::string line(buffer);
    if (!line.empty() && line.back() == '\n') line.pop_back();
    lines.push_back(line);
  }
  const int status = pclose(pipe_);
  pipe_ = nullptr;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace fleetform::testing
