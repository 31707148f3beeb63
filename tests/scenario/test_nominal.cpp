// control.nominal (what computed torque believes) is checked like the robot's own parameters.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "fleetform/scenario/scenario.hpp"

namespace fs = fleetform::scenario;

namespace {

const std::string kBase =
    "name: n\n"
    "robots:\n"
    "  - {start: [0, 0, 0], path: {type: hold}%s}\n";

std::vector<std::string> keys(const std::string& top, const std::string& entry = "") {
  std::string text = kBase;
  text.replace(text.find("%s"), 2, entry);
  std::vector<std::string> out;
  for (const fs::Diagnostic& d : fs::check_scenario(top + text, "n.yaml")) out.push_back(d.key);
  return out;
}

using Keys = std::vector<std::string>;

}  // namespace

TEST(Nominal, ParametersAreCheckedLikeTheRobots) {
  EXPECT_EQ(keys(""), Keys{});
  EXPECT_EQ(keys("control: {dynamic: {type: computed_torque}, nominal: {mass: -5}}\n"),
            Keys{"control.nominal.mass"});
  EXPECT_EQ(keys("", ", control: {nominal: {inertia: 0, wheel_radius: .nan}}"),
            (Keys{"robots[0].control.nominal.inertia", "robots[0].control.nominal.wheel_radius"}));
  // body_radius >= half_track holds for the nominal robot too.
  EXPECT_EQ(keys("", ", control: {nominal: {half_track: 0.9}}"),
            Keys{"robots[0].control.nominal.body_radius"});
}

TEST(Nominal, AnErrorIsReportedOnceWhereItIsWritten) {
  // A bad nominal default is not repeated for every robot that inherits it.
  EXPECT_EQ(keys("control: {nominal: {mass: -5}}\n"), Keys{"control.nominal.mass"});
  // The nominal parameters start from the robot's own: a bad mass is the robot's error only.
  EXPECT_EQ(keys("", ", mass: -1"), Keys{"robots[0].mass"});
}

TEST(Nominal, IsReportedAtItsLine) {
  const auto list = fs::check_scenario(
      "name: n\ncontrol:\n  nominal:\n    mass: -5\nrobots: [{start: [0, 0, 0], path: {type: "
      "hold}}]\n",
      "n.yaml");
  ASSERT_EQ(list.size(), 1u);
  EXPECT_EQ(list[0].line, 4);
  EXPECT_EQ(list[0].column, 11);
}
