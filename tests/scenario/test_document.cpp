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

// A value quoted where it was written stays text: yaml-cpp's emitter alone would write "12" as 12.
TEST(ScenarioDocument, QuotedValuesKeepTheirQuotes) {
  fs::ScenarioDocument doc = fs::ScenarioDocument::from_yaml(
      "name: \"12\"\ndescription: 'true'\nrobot: {mass: 12}\nworld: {landmarks: [[1, 2]]}\n",
      "t.yaml");
  EXPECT_EQ(doc.get("name"), "\"12\"");
  EXPECT_EQ(doc.get("description"), "\"true\"");
  EXPECT_EQ(doc.get("robot.mass"), "12");
  EXPECT_EQ(doc.get("world.landmarks"), "[[1, 2]]");
  doc.set("robots", "[{name: \"007\", start: [0, 0, 0], path: {type: hold}}]");
  EXPECT_EQ(doc.get("robots[0].name"), "\"007\"");
  const std::string yaml = doc.to_yaml();
  EXPECT_NE(yaml.find("name: \"12\""), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("landmarks: [[1, 2]]"), std::string::npos) << yaml;  // flow stays flow
  EXPECT_EQ(doc.resolve().name, "12");
  EXPECT_EQ(doc.resolve().description, "true");
}

// What no edit can mend is reported against the text as written, at its line.
TEST(ScenarioDocument, DuplicateKeysSecondDocumentsAndOpenQuotesFailAtTheirLine) {
  auto first_problem = [](const std::string& yaml) {
    try {
      fs::ScenarioDocument::from_yaml(yaml, "mine.yaml");
    } catch (const fs::ScenarioError& e) {
      return e.diagnostics().front();
    }
    return fs::Diagnostic{};
  };
  const fs::Diagnostic dup = first_problem("name: a\nrobot:\n  mass: 1\n  mass: 2\n");
  EXPECT_EQ(dup.file, "mine.yaml");
  EXPECT_EQ(dup.line, 4);
  EXPECT_EQ(dup.key, "robot.mass");
  EXPECT_NE(dup.message.find("duplicate key 'mass' (first at line 3)"), std::string::npos);
  const fs::Diagnostic listed =
      first_problem("robots:\n  - {name: a, name: b, start: [0, 0, 0]}\n");
  EXPECT_EQ(listed.key, "robots[0].name");
  const fs::Diagnostic second = first_problem("name: a\n---\nname: b\n");
  EXPECT_EQ(second.line, 3);
  EXPECT_NE(second.message.find("second YAML document"), std::string::npos);
  const fs::Diagnostic quote = first_problem("name: a\ndescription: \"open\nduration: 3\n");
  EXPECT_EQ(quote.line, 2);
  EXPECT_NE(first_problem(",").message.find("YAML syntax error"), std::string::npos);
  EXPECT_NO_THROW(fs::ScenarioDocument::from_yaml("name: a\n---\n", "trailing.yaml"));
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

namespace {

TEST(Faults, AreReadWrittenAndChecked) {
  const std::string base = fs::find_builtin("paper-fig5b")->yaml;
  const fs::Scenario sc =
      fs::parse_scenario(base +
                             "faults:\n"
                             "  - {robot: follower5, at: 40.0, kind: join}\n"
                             "  - {robot: leader, at: 60.0, kind: remove, successor: follower1}\n"
                             "communication: {latency: 0.2, rate: 10.0, loss: 0.3}\n",
                         "f.yaml");
  ASSERT_EQ(sc.faults.size(), 2u);
  EXPECT_EQ(sc.faults[1].kind, fs::FaultKind::remove);
  EXPECT_EQ(sc.faults[1].successor, "follower1");
  EXPECT_EQ(sc.communication.loss, 0.3);
  EXPECT_EQ(fs::to_yaml(fs::parse_scenario(fs::to_yaml(sc), "again")), fs::to_yaml(sc));

  auto keys = [&](const std::string& extra) {
    std::vector<std::string> out;
    for (const auto& d : fs::check_scenario(base + extra, "f.yaml")) out.push_back(d.key);
    return out;
  };
  using Keys = std::vector<std::string>;
  EXPECT_EQ(keys("faults: [{robot: folower2, at: 1, kind: stop}]\n"), Keys{"faults[0].robot"});
  EXPECT_EQ(keys("faults: [{robot: follower2, at: -1, kind: stop}]\n"), Keys{"faults[0].at"});
  EXPECT_EQ(keys("faults: [{robot: follower2, at: 1, kind: explode}]\n"), Keys{"faults[0].kind"});
  EXPECT_EQ(keys("faults: [{robot: follower2, at: 1, kind: stop, successor: follower1}]\n"),
            Keys{"faults[0].successor"});
  EXPECT_EQ(keys("faults: [{robot: leader, at: 1, kind: stop, successor: leader}]\n"),
            Keys{"faults[0].successor"});
  EXPECT_EQ(keys("faults: [{robot: follower2, at: 1, kind: remove}, {robot: follower2, at: 2, "
                 "kind: stop}]\n"),
            Keys{"faults"});
  EXPECT_EQ(keys("communication: {loss: 1.0, latency: -1}\n"),
            (Keys{"communication.latency", "communication.loss"}));
  EXPECT_EQ(keys("faults: [{robot: follower2, at: 1, kind: stop, color: red}]\n"),
            Keys{"faults[0].color"});
}

TEST(SensorOutages, AreIntervalsInsideTheRun) {
  fs::ScenarioDocument doc = fs::ScenarioDocument::load("paper-fig6");
  doc.set("leader.slam.sensor.outages", "[[30, 45], [60, 61]]");
  const fs::Scenario sc = doc.resolve();
  EXPECT_TRUE(sc.leader->slam.sensor.in_outage(31.0));
  EXPECT_FALSE(sc.leader->slam.sensor.in_outage(50.0));
  doc.set("leader.slam.sensor.outages", "[[45, 30]]");
  EXPECT_THROW(doc.resolve(), fs::ScenarioError);
}

}  // namespace
