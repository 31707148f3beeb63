// `hardware: ros2` and `hardware_timeout` (real robots, docs/ros2.md "Real robots") are checked
// where they are written.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "fleetform/scenario/scenario.hpp"

namespace fs = fleetform::scenario;

namespace {

using Keys = std::vector<std::string>;

Keys keys(const std::string& text) {
  Keys out;
  for (const fs::Diagnostic& d : fs::check_scenario(text, "s.yaml")) out.push_back(d.key);
  return out;
}

const std::string kLeader = "leader: {type: virtual, start: [0, 0, 0]}\n";

}  // namespace

TEST(HardwareKeys, FollowersAndRobotsCanBeRealRobots) {
  const std::string text = kLeader +
                           "followers:\n"
                           "  - {start: [1, 0, 0], hardware: ros2, hardware_timeout: 2.5}\n"
                           "  - {start: [-1, 0, 0]}\n"
                           "robots:\n"
                           "  - {name: rover, start: [5, 5, 0], path: {type: hold}, hardware: "
                           "ros2}\n";
  EXPECT_EQ(keys(text), Keys{});
  const fs::Scenario sc = fs::parse_scenario(text, "s.yaml");
  EXPECT_EQ(sc.followers[0].hardware, fs::Hardware::ros2);
  EXPECT_DOUBLE_EQ(sc.followers[0].hardware_timeout, 2.5);
  EXPECT_EQ(sc.followers[1].hardware, fs::Hardware::none);
  EXPECT_EQ(sc.robots[0].hardware, fs::Hardware::ros2);
  EXPECT_DOUBLE_EQ(sc.robots[0].hardware_timeout, 1.0);  // the default
  // It survives the resolved scenario.yaml; simulated robots do not mention it.
  const std::string yaml = fs::to_yaml(sc);
  const fs::Scenario again = fs::parse_scenario(yaml, "again.yaml");
  EXPECT_EQ(again.followers[0].hardware, fs::Hardware::ros2);
  EXPECT_DOUBLE_EQ(again.followers[0].hardware_timeout, 2.5);
  EXPECT_EQ(again.followers[1].hardware, fs::Hardware::none);
  const fs::Scenario plain =
      fs::parse_scenario(kLeader + "followers:\n  - {start: [1, 0, 0]}\n", "s.yaml");
  EXPECT_EQ(fs::to_yaml(plain).find("hardware"), std::string::npos);
}

TEST(HardwareKeys, BadValuesAreReportedAtTheirKeyAndLine) {
  const std::vector<fs::Diagnostic> d = fs::check_scenario(
      kLeader + "followers:\n  - {start: [1, 0, 0], hardware: ros3}\n", "s.yaml");
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].key, "followers[0].hardware");
  EXPECT_EQ(d[0].line, 3);
  EXPECT_NE(d[0].message.find("ros2"), std::string::npos) << d[0].message;
  EXPECT_EQ(keys(kLeader + "followers:\n  - {start: [1, 0, 0], hardware: ros2, "
                           "hardware_timeout: 0}\n"),
            Keys{"followers[0].hardware_timeout"});
  EXPECT_EQ(keys(kLeader + "followers:\n  - {start: [1, 0, 0], hardware: ros2, "
                           "hardware_timeout: .nan}\n"),
            Keys{"followers[0].hardware_timeout"});
  // The timeout of a simulated robot means nothing, but it is a number all the same.
  EXPECT_EQ(keys(kLeader + "followers:\n  - {start: [1, 0, 0], hardware_timeout: abc}\n"),
            Keys{"followers[0].hardware_timeout"});
}

TEST(HardwareKeys, WhatARealRobotCannotBe) {
  // A leader: the key is not one of its keys.
  EXPECT_EQ(keys("leader: {start: [0, 0, 0], hardware: ros2}\n"), Keys{"leader.hardware"});
  // Driven from outside as well.
  EXPECT_EQ(keys("robots:\n  - {start: [0, 0, 0], hardware: ros2, control: {source: ros2}}\n"),
            Keys{"robots[0].control.source"});
  // With a simulated lidar.
  EXPECT_EQ(keys(kLeader + "followers:\n  - {start: [1, 0, 0], hardware: ros2, lidar: {beams: "
                           "90}}\n"),
            Keys{"followers[0].lidar"});
  // Copied into squads.
  EXPECT_EQ(keys(kLeader + "squads: {count: 2}\nfollowers:\n  - {start: [1, 0, 0], hardware: "
                           "ros2}\n"),
            Keys{"followers[0].hardware"});
  // Joining later.
  EXPECT_EQ(
      keys(kLeader + "followers:\n  - {start: [1, 0, 0], hardware: ros2}\n  - {start: [-1, 0, 0]}\n"
                     "faults: [{robot: follower1, at: 2, kind: join}]\n"),
      Keys{"followers[0].hardware"});
  // `lost` is reported by a run, never scheduled.
  EXPECT_EQ(keys(kLeader + "followers:\n  - {start: [1, 0, 0]}\n  - {start: [-1, 0, 0]}\n"
                           "faults: [{robot: follower1, at: 2, kind: lost}]\n"),
            Keys{"faults[0].kind"});
}

TEST(HardwareKeys, ScenariosBuiltInCodeGetTheSameChecks) {
  fs::Scenario sc = fs::parse_scenario(kLeader + "followers:\n  - {start: [1, 0, 0]}\n", "s.yaml");
  sc.leader->robot.hardware = fs::Hardware::ros2;
  sc.followers[0].hardware = fs::Hardware::ros2;
  sc.followers[0].hardware_timeout = -1.0;
  Keys found;
  for (const fs::Diagnostic& d : fs::validate(sc)) found.push_back(d.key);
  EXPECT_EQ(found, (Keys{"leader.hardware", "followers[0].hardware_timeout"}));
}

TEST(HardwareKeys, TheTurtlebotExampleIsValid) {
  const fs::Scenario sc = fs::load_scenario(FLEETFORM_SOURCE_DIR "/examples/ros2/turtlebots.yaml");
  ASSERT_EQ(sc.followers.size(), 3u);
  for (const fs::RobotSpec& f : sc.followers) EXPECT_EQ(f.hardware, fs::Hardware::ros2) << f.name;
  EXPECT_EQ(sc.followers[0].name, "tb3_0");
}
