// Key-path access to a scenario document: values as written, defaults inherited after set().
#include <gtest/gtest.h>

#include "fleetform/scenario/document.hpp"

namespace fs = fleetform::scenario;

namespace {

TEST(KeyPath, SplitsKeysAndIndices) {
  const auto parts = fs::split_key_path("followers[12].control.dynamic.k4");
  ASSERT_EQ(parts.size(), 5u);
  EXPECT_EQ(parts[0].key, "followers");
  EXPECT_EQ(parts[1].index, 12);
  EXPECT_EQ(parts[2].key, "control");
  EXPECT_EQ(parts[4].key, "k4");
  for (const char* bad : {"", ".", "a.", ".a", "a..b", "a[", "a[x]", "a[-1]", "a[1]b", "a[]"}) {
    EXPECT_THROW(fs::split_key_path(bad), fs::KeyPathError) << bad;
  }
}

TEST(ScenarioDocument, SetDefaultReachesEveryRobotThatDoesNotOverride) {
  fs::ScenarioDocument doc = fs::ScenarioDocument::load("paper-fig5a");
  EXPECT_EQ(doc.file(), "builtin:paper-fig5a");
  doc.set("robot.mass", "14.5");
  doc.set("followers[1].mass", "20");
  const fs::Scenario sc = doc.resolve();
  EXPECT_EQ(sc.robot.mass, 14.5);
  EXPECT_EQ(sc.leader->robot.params.mass, 14.5);
  EXPECT_EQ(sc.followers[0].params.mass, 14.5);
  EXPECT_EQ(sc.followers[1].params.mass, 20.0);
  EXPECT_EQ(doc.get("robot.mass"), "14.5");
  EXPECT_TRUE(doc.has("followers[1].mass"));
  EXPECT_FALSE(doc.has("followers[0].mass"));
}

TEST(ScenarioDocument, SetCreatesMapsAndReplacesControllers) {
  fs::ScenarioDocument doc = fs::ScenarioDocument::load("track-circle");
  doc.set("control.dynamic", "{type: pd, k4: [80, 40]}");
  doc.set("world.obstacles", "[{center: [20, 20], radius: 1}]");
  doc.set("leader.slam.sensor.range", "5");  // creates leader.slam.sensor
  EXPECT_EQ(doc.get("leader.slam.sensor.range"), "5");
  doc.erase("leader");
  const fs::Scenario sc = doc.resolve();
  EXPECT_EQ(sc.control.dynamic.type, "pd");
  EXPECT_EQ(sc.robots[0].control.dynamic.type, "pd");
  ASSERT_EQ(sc.world.obstacles.size(), 1u);
  EXPECT_EQ(sc.world.obstacles[0].radius_m, 1.0);
}

TEST(ScenarioDocument, BadPathsAndValuesAreErrors) {
  fs::ScenarioDocument doc = fs::ScenarioDocument::load("paper-fig5a");
  EXPECT_THROW(doc.set("followers[7].mass", "1"), fs::KeyPathError);  // three followers
  EXPECT_THROW(doc.set("name.first", "x"), fs::KeyPathError);         // name is text
  EXPECT_THROW(doc.set("robot[0]", "1"), fs::KeyPathError);           // robot is a map
  EXPECT_THROW(doc.get("robot.colour"), fs::KeyPathError);
  EXPECT_THROW(doc.set("robot.mass", "[1, 2"), fs::ScenarioError);
  // A value of the wrong kind is accepted by set and reported by resolve, at its key.
  doc.set("robot.mass", "heavy");
  try {
    doc.resolve();
    FAIL() << "expected ScenarioError";
  } catch (const fs::ScenarioError& e) {
    ASSERT_FALSE(e.diagnostics().empty());
    EXPECT_EQ(e.diagnostics()[0].key, "robot.mass");
  }
}

TEST(ScenarioDocument, CopiesAreIndependent) {
  const fs::ScenarioDocument a = fs::ScenarioDocument::load("square");
  fs::ScenarioDocument b = a;
  b.set("robot.mass", "30");
  EXPECT_FALSE(a.has("robot.mass") && a.get("robot.mass") == "30");
  EXPECT_EQ(b.get("robot.mass"), "30");
  EXPECT_EQ(fs::ScenarioDocument::from_yaml(a.to_yaml()).to_yaml(), a.to_yaml());
}

}  // namespace
