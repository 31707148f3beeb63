// The bridge's participants: the loopback configuration by default, the domain id checked.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "fleetform/ros2/bridge.hpp"
#include "fleetform/ros2/participant.hpp"
#include "ros2/dds_test_support.hpp"

namespace fr = fleetform::ros2;
namespace ft = fleetform::testing;

TEST(Ros2Participant, TheEmbeddedConfigurationIsTheLoopbackFile) {
  std::ifstream in(FLEETFORM_SOURCE_DIR "/ros2/cyclonedds-loopback.xml");
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(std::string(fr::loopback_config()), text.str());
  for (const char* needle : {"<NetworkInterface name=\"lo\"/>", "<AllowMulticast>false",
                             "<Peer address=\"127.0.0.1\"/>"}) {
    EXPECT_NE(text.str().find(needle), std::string::npos) << needle;
  }
}

TEST(Ros2Participant, WithoutCyclonedds_uriTheDomainGetsTheLoopbackConfiguration) {
  // The bridge's own default: the domain made with the embedded loopback configuration.
  const std::string saved = std::getenv("CYCLONEDDS_URI");
  unsetenv("CYCLONEDDS_URI");
  fr::NetworkOptions options;
  options.domain_id = ft::test_domain(4);
  fr::Entity participant;
  EXPECT_NO_THROW(participant = fr::make_participant(options));
  setenv("CYCLONEDDS_URI", saved.c_str(), 1);
  EXPECT_GT(participant.get(), 0);
  // A second participant of this process on that domain shares it.
  EXPECT_GT(fr::make_participant(options).get(), 0);
}

TEST(Ros2Participant, DomainIdsAndOptionsAreChecked) {
  fr::NetworkOptions options;
  options.domain_id = 233;
  EXPECT_THROW(fr::make_participant(options), std::invalid_argument);
  fr::BridgeOptions bridge;
  bridge.realtime_factor = -1.0;
  EXPECT_THROW(fr::Bridge{bridge}, std::invalid_argument);
  bridge.realtime_factor = 1.0;
  bridge.network.domain_id = -1;
  EXPECT_THROW(fr::Bridge{bridge}, std::invalid_argument);
}
