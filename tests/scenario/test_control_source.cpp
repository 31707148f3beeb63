// `control.source: ros2` (a robot driven by velocity commands) and `control.command_timeout`
// are checked where they are written.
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

}  // namespace

TEST(ControlSource, StandaloneRobotDrivenByCommandsNeedsNoPath) {
  const std::string text =
      "robots:\n"
      "  - {name: rover, start: [1, 2, 0.5], control: {source: ros2, command_timeout: 0.25}}\n";
  EXPECT_EQ(keys(text), Keys{});
  const fs::Scenario sc = fs::parse_scenario(text, "s.yaml");
  EXPECT_EQ(sc.robots[0].control.source, fs::ReferenceSource::ros2);
  EXPECT_DOUBLE_EQ(sc.robots[0].control.command_timeout, 0.25);
  // It survives the resolved scenario.yaml.
  const fs::Scenario again = fs::parse_scenario(fs::to_yaml(sc), "again.yaml");
  EXPECT_EQ(again.robots[0].control.source, fs::ReferenceSource::ros2);
  EXPECT_DOUBLE_EQ(again.robots[0].control.command_timeout, 0.25);
  // Without the source a path is still needed.
  EXPECT_EQ(keys("robots:\n  - {name: rover, start: [0, 0, 0]}\n"), Keys{"robots[0].path"});
}

TEST(ControlSource, DefaultIsThePathAndIsNotWritten) {
  const fs::Scenario sc =
      fs::parse_scenario("robots:\n  - {start: [0, 0, 0], path: {type: hold}}\n", "s.yaml");
  EXPECT_EQ(sc.robots[0].control.source, fs::ReferenceSource::path);
  EXPECT_EQ(fs::to_yaml(sc).find("source"), std::string::npos);
}

TEST(ControlSource, BadValuesAreReportedAtTheirKey) {
  const std::vector<fs::Diagnostic> d = fs::check_scenario(
      "robots:\n  - {start: [0, 0, 0], control: {source: joystick}}\n", "s.yaml");
  ASSERT_FALSE(d.empty());
  EXPECT_EQ(d[0].key, "robots[0].control.source");
  EXPECT_EQ(d[0].line, 2);
  EXPECT_NE(d[0].message.find("ros2"), std::string::npos) << d[0].message;
  EXPECT_EQ(keys("robots:\n  - {start: [0, 0, 0], control: {source: ros2, command_timeout: 0}}\n"),
            Keys{"robots[0].control.command_timeout"});
  EXPECT_EQ(
      keys("robots:\n  - {start: [0, 0, 0], control: {source: ros2, command_timeout: .inf}}\n"),
      Keys{"robots[0].control.command_timeout"});
}

TEST(ControlSource, NotForFollowersNorVirtualLeaders) {
  const std::string followers =
      "  - {start: [-1, 0, 0], control: {source: ros2}}\n"
      "  - {start: [-1, 1, 0]}\n"
      "  - {start: [-1, -1, 0]}\n";
  EXPECT_EQ(keys("leader: {start: [0, 0, 0], control: {source: ros2}}\n"
                 "formation: {spacing: 2.5}\nfollowers:\n" +
                 followers),
            Keys{"followers[0].control.source"});
  EXPECT_EQ(keys("leader: {type: virtual, start: [0, 0, 0], control: {source: ros2}}\n"
                 "followers:\n  - {start: [-1, 1, 0]}\n  - {start: [-1, -1, 0]}\n"),
            Keys{"leader.control.source"});
}

TEST(ControlSource, TheRos2ExampleIsValid) {
  const fs::Scenario sc = fs::load_scenario(FLEETFORM_SOURCE_DIR "/examples/ros2/teleop.yaml");
  ASSERT_TRUE(sc.leader.has_value());
  EXPECT_EQ(sc.leader->robot.control.source, fs::ReferenceSource::ros2);
  EXPECT_EQ(sc.followers.size(), 3u);
}
