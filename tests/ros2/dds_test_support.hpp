#pragma once
// Support of the ROS 2 tests: a little-endian CDR writer (the expected bytes, by hand), Cyclone's
// serialisation of a sample (written and taken back as CDR in this process), and played nodes
// started as other processes. Every participant takes CYCLONEDDS_URI, the loopback-only
// configuration CTest sets for these tests.
#include <dds/dds.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

namespace fleetform::testing {

/// XCDR1 little-endian encoding, aligned relative to the payload (after the 4-byte header).
class CdrWriter {
 public:
  CdrWriter() : bytes_{0x00, 0x01, 0x00, 0x00} {}  // encapsulation CDR_LE, options 0
  template <class T>
  void put(T value) {
    while ((bytes_.size() - 4) % sizeof(T) != 0) bytes_.push_back(0);
    unsigned char raw[sizeof(T)];
    std::memcpy(raw, &value, sizeof(T));  // x86-64 is little-endian
    bytes_.insert(bytes_.end(), raw, raw + sizeof(T));
  }
  void put_string(const std::string& s) {
    put<std::uint32_t>(static_cast<std::uint32_t>(s.size() + 1));
    bytes_.insert(bytes_.end(), s.begin(), s.end());
    bytes_.push_back(0);
  }
  const std::vector<unsigned char>& bytes() const { return bytes_; }

 private:
  std::vector<unsigned char> bytes_;
};

/// The CDR bytes (with the encapsulation header) Cyclone makes of `sample` of type `desc`: written
/// on a topic of its own and taken back unread with dds_takecdr. Empty on failure.
std::vector<unsigned char> cyclone_cdr(const dds_topic_descriptor_t* desc, const void* sample,
                                       const std::string& topic_name);

/// The domain id of one test: a range of its own (40 ...), so that tests running in parallel do
/// not see each other.
int test_domain(int offset);

/// A played node (tests/ros2/players/player.cpp) as a child process; its stdout is read by lines.
class Player {
 public:
  explicit Player(const std::string& arguments);
  ~Player();
  Player(const Player&) = delete;
  Player& operator=(const Player&) = delete;
  /// Reads every line until the player exits; returns its exit status.
  int finish(std::vector<std::string>& lines);

 private:
  FILE* pipe_ = nullptr;
};

}  // namespace fleetform::testing
