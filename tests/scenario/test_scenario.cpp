#include <gtest/gtest.h>

#include <string>

#include "fleetform/scenario/scenario.hpp"

namespace fs = fleetform::scenario;

namespace {
std::vector<fs::Diagnostic> problems(const std::string& yaml) {
  return fs::check_scenario(yaml, "test.yaml");
}
const fs::Diagnostic* find_key(const std::vector<fs::Diagnostic>& list, const std::string& key) {
  for (const fs::Diagnostic& d : list) {
    if (d.key == key) return &d;
  }
  return nullptr;
}
}  // namespace

TEST(Scenario, EveryBuiltinIsValid) {
  ASSERT_FALSE(fs::builtin_scenarios().empty());
  for (const fs::BuiltinScenario& b : fs::builtin_scenarios()) {
    const auto list = problems(b.yaml);
    EXPECT_TRUE(list.empty()) << b.name << ": " << (list.empty() ? "" : list.front().to_string());
    EXPECT_FALSE(b.description.empty()) << b.name;
  }
  for (const char* name : {"paper-fig4a", "paper-fig4b", "paper-fig5a", "paper-fig5b", "paper-fig6",
                           "square", "track-circle", "track-figure8"}) {
    EXPECT_NE(fs::find_builtin(name), nullptr) << name;
  }
}

TEST(Scenario, MisspeltKeyIsReportedWithLineColumnAndSuggestion) {
  const std::string yaml =
      "name: x\n"
      "robot:\n"
      "  mass: 10.0\n"
      "  inertai: 5.0\n";
  const auto list = problems(yaml);
  ASSERT_EQ(list.size(), 1u);
  EXPECT_EQ(list[0].key, "robot.inertai");
  EXPECT_EQ(list[0].line, 4);
  EXPECT_EQ(list[0].column, 3);
  EXPECT_NE(list[0].message.find("did you mean 'inertia'"), std::string::npos) << list[0].message;
  EXPECT_EQ(list[0].to_string().rfind("test.yaml:4:3: robot.inertai: unknown key", 0), 0u)
      << list[0].to_string();
}

TEST(Scenario, AllProblemsReportedInOnePass) {
  const std::string yaml =
      "name: x\n"
      "dt: {physics: 0.01, control: 0.001, log: 0.05}\n"
      "robot:\n"
      "  mass: -1.0\n"
      "  wheel_radius: 0.0\n"
      "  half_track: wide\n"
      "control:\n"
      "  dynamic: {type: magic}\n"
      "colour: red\n";
  const auto list = problems(yaml);
  const fs::Diagnostic* control = find_key(list, "dt.control");
  const fs::Diagnostic* mass = find_key(list, "robot.mass");
  const fs::Diagnostic* wheel = find_key(list, "robot.wheel_radius");
  const fs::Diagnostic* track = find_key(list, "robot.half_track");
  const fs::Diagnostic* type = find_key(list, "control.dynamic.type");
  const fs::Diagnostic* colour = find_key(list, "colour");
  ASSERT_TRUE(control && mass && wheel && track && type && colour) << list.size();
  EXPECT_EQ(mass->line, 4);
  EXPECT_EQ(mass->column, 9);  // the value
  EXPECT_EQ(wheel->line, 5);
  EXPECT_EQ(track->line, 6);
  EXPECT_NE(track->message.find("expected a number"), std::string::npos);
  EXPECT_EQ(type->line, 8);
  EXPECT_NE(type->message.find("nn_velocity"), std::string::npos) << type->message;  // lists names
  EXPECT_EQ(colour->line, 9);
}

TEST(Scenario, RobotEntriesOverrideDefaults) {
  const std::string yaml =
      "robot: {mass: 12.0}\n"
      "leader: {start: [0, 0, 0]}\n"
      "followers:\n"
      "  - {start: [-2, 0, 0], mass: 20.0, friction: {viscous: 3.0}}\n"
      "  - start: [-2, 2, 0]\n"
      "    control: {dynamic: {type: pd}, nominal: {mass: 30.0}}\n"
      "formation: {spacing: 2.6}\n";
  const fs::Scenario sc = fs::parse_scenario(yaml, "t.yaml");
  ASSERT_EQ(sc.followers.size(), 2u);
  EXPECT_DOUBLE_EQ(sc.followers[0].params.mass, 20.0);
  EXPECT_DOUBLE_EQ(sc.followers[0].params.friction.viscous, 3.0);
  EXPECT_DOUBLE_EQ(sc.followers[0].params.inertia, 5.0);
  EXPECT_DOUBLE_EQ(sc.followers[1].params.mass, 12.0);
  EXPECT_EQ(sc.followers[1].control.dynamic.type, "pd");
  EXPECT_EQ(sc.followers[0].control.dynamic.type, "nn_velocity");
  EXPECT_DOUBLE_EQ(sc.followers[1].control.nominal.mass, 30.0);  // a 150 % belief
  EXPECT_DOUBLE_EQ(sc.followers[0].control.nominal.mass, 20.0);  // nominal = truth by default
  EXPECT_EQ(sc.followers[1].name, "follower2");
}

TEST(Scenario, OverrideErrorsPointAtTheEntry) {
  const std::string yaml =
      "leader: {start: [0, 0, 0]}\n"
      "followers:\n"
      "  - start: [-2, 0, 0]\n"
      "  - start: [-2, 2, 0]\n"
      "    inertia: 0.0\n"
      "formation: {spacing: 2.6}\n";
  const auto list = problems(yaml);
  ASSERT_EQ(list.size(), 1u) << list.front().to_string();
  EXPECT_EQ(list[0].key, "followers[1].inertia");
  EXPECT_EQ(list[0].line, 5);
}

TEST(Scenario, FormationGeometryIsChecked) {
  const std::string too_far =
      "leader: {start: [0, 0, 0]}\n"
      "followers: [{start: [-2, 0, 0]}, {start: [-2, 2, 0]}, {start: [-3, 1, 0]}]\n"
      "formation: {spacing: 5.0, sensing_range: 4.0}\n";
  const auto far_list = problems(too_far);
  ASSERT_FALSE(far_list.empty());
  EXPECT_EQ(far_list[0].key, "formation.spacing");
  EXPECT_EQ(far_list[0].line, 3);
  const std::string too_tight =
      "leader: {start: [0, 0, 0]}\n"
      "followers: [{start: [-2, 0, 0]}, {start: [-2, 2, 0]}, {start: [-3, 1, 0]}]\n"
      "formation: {spacing: 1.0}\n";
  const auto tight = problems(too_tight);
  ASSERT_FALSE(tight.empty());
  EXPECT_EQ(tight[0].key, "formation.spacing");
  const std::string no_leader = "followers: [{start: [-2, 0, 0]}]\n";
  EXPECT_NE(find_key(problems(no_leader), "followers"), nullptr);
}

TEST(Scenario, ResolvedYamlRoundTrips) {
  for (const fs::BuiltinScenario& b : fs::builtin_scenarios()) {
    const fs::Scenario sc = fs::parse_scenario(b.yaml, b.name);
    const std::string once = fs::to_yaml(sc);
    const fs::Scenario again = fs::parse_scenario(once, "resolved");
    EXPECT_EQ(fs::to_yaml(again), once) << b.name;
  }
}

TEST(Scenario, PathWithoutTypeIsWaypointsAndHoldDefaultsToStart) {
  const std::string yaml =
      "robots:\n"
      "  - start: [1, 2, 0]\n"
      "    path: {waypoints: [[0, 0], [10, 0]], speed: 0.3}\n"
      "  - start: [1, 2, 0]\n"
      "    path: {type: hold}\n";
  const fs::Scenario sc = fs::parse_scenario(yaml, "t.yaml");
  EXPECT_EQ(sc.robots[0].path->type, fleetform::reference::PathType::waypoints);
  EXPECT_NEAR(sc.robots[1].path->center.x(), 1.0 + 0.8, 1e-12);  // the start control point
  EXPECT_NEAR(sc.robots[1].path->center.y(), 2.0, 1e-12);
}

TEST(Scenario, SyntaxErrorHasLineAndColumn) {
  const auto list = problems("name: [unclosed\nrobot: {mass: 1}\n");
  ASSERT_EQ(list.size(), 1u);
  EXPECT_GT(list[0].line, 0);
  EXPECT_NE(list[0].message.find("YAML syntax error"), std::string::npos);
}

TEST(Scenario, UnknownNameOrFileIsAClearError) {
  try {
    fs::load_scenario("no-such-scenario");
    FAIL() << "expected ScenarioError";
  } catch (const fs::ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("no such file and no built-in scenario"),
              std::string::npos);
  }
}
