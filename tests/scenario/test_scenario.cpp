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

namespace {
std::string all(const std::vector<fs::Diagnostic>& list) {
  std::string text;
  for (const fs::Diagnostic& d : list) text += d.to_string() + "\n";
  return text;
}
/// A valid formation scenario to break one key of; `extra` is appended at the top level.
std::string formation_yaml(const std::string& extra = "") {
  return "leader: {start: [0, 0, 0], path: {waypoints: [[0, 0], [10, 0]]}}\n"
         "followers: [{start: [-2, 0, 0]}, {start: [-2, 2, 0]}, {start: [-3, 1, 0]}]\n"
         "formation: {spacing: 2.6}\n" +
         extra;
}
}  // namespace

TEST(Scenario, DuplicateKeysAreReportedAtTheSecondOccurrence) {
  const std::string yaml =
      "name: x\n"
      "robot:\n"
      "  mass: 10.0\n"
      "  inertia: 5.0\n"
      "  mass: 12.0\n"
      "control:\n"
      "  dynamic: {type: pd, k4: [1, 1], k4: [2, 2]}\n"
      "name: y\n";
  const auto list = problems(yaml);
  ASSERT_EQ(list.size(), 3u) << all(list);
  const fs::Diagnostic* mass = find_key(list, "robot.mass");
  ASSERT_NE(mass, nullptr) << all(list);
  EXPECT_EQ(mass->line, 5);
  EXPECT_EQ(mass->column, 3);
  EXPECT_EQ(mass->message, "duplicate key 'mass' (first at line 3)");
  const fs::Diagnostic* k4 = find_key(list, "control.dynamic.k4");
  ASSERT_NE(k4, nullptr) << all(list);
  EXPECT_EQ(k4->line, 7);
  EXPECT_EQ(k4->message, "duplicate key 'k4' (first at line 7)");
  const fs::Diagnostic* name = find_key(list, "name");
  ASSERT_NE(name, nullptr) << all(list);
  EXPECT_EQ(name->line, 8);
  // The first occurrence is the one read (as yaml-cpp's lookup does).
  const std::string nested =
      "control: {dynamic: {type: nn_velocity, network: {hidden: 4, hidden: 5}}}\n";
  const auto hidden = problems(nested);
  ASSERT_EQ(hidden.size(), 1u) << all(hidden);
  EXPECT_EQ(hidden[0].key, "control.dynamic.network.hidden");
  EXPECT_NE(hidden[0].message.find("duplicate key 'hidden'"), std::string::npos);
}

TEST(Scenario, ASecondDocumentIsAnError) {
  const auto list = problems("name: x\n---\nname: y\nduration: 5\n");
  ASSERT_EQ(list.size(), 1u) << all(list);
  EXPECT_EQ(list[0].line, 3);
  EXPECT_NE(list[0].message.find("second YAML document"), std::string::npos);
  // A leading `---` and a trailing one with nothing after it are fine.
  EXPECT_TRUE(problems("---\nname: x\n").empty()) << all(problems("---\nname: x\n"));
  EXPECT_TRUE(problems("name: x\n---\n").empty());
}

TEST(Scenario, EmptyValuesAreErrorsExceptForSections) {
  const std::string yaml =
      "name: x\n"
      "duration: ~\n"
      "robot:\n"
      "  mass:\n"
      "  inertia: 5.0\n"
      "control:\n"
      "  dynamic: {type: pd, k4: null}\n";
  const auto list = problems(yaml);
  ASSERT_EQ(list.size(), 3u) << all(list);
  const fs::Diagnostic* duration = find_key(list, "duration");
  const fs::Diagnostic* mass = find_key(list, "robot.mass");
  const fs::Diagnostic* k4 = find_key(list, "control.dynamic.k4");
  ASSERT_TRUE(duration && mass && k4) << all(list);
  EXPECT_EQ(mass->message, "no value given (remove the key to use the default)");
  EXPECT_EQ(mass->line, 4);  // at the key, not at the next line where yaml-cpp puts the value
  EXPECT_EQ(mass->column, 3);
  EXPECT_EQ(duration->line, 2);
  EXPECT_EQ(k4->line, 7);
  // An empty section reads as the section with its defaults (e.g. every child commented out).
  EXPECT_TRUE(problems("robot:\n  # mass: 12\nformation:\n").empty());
  EXPECT_NE(find_key(problems("control: {dynamic: {type: ~}}\n"), "control.dynamic.type"), nullptr);
}

TEST(Scenario, UnterminatedQuoteIsReportedWhereItOpens) {
  // yaml-cpp reads the rest of the file into the string without an error.
  const auto list = problems("name: \"abc\nrobot:\n  mass: 10\nduration: 5\n");
  ASSERT_EQ(list.size(), 1u) << all(list);
  EXPECT_EQ(list[0].key, "name");
  EXPECT_EQ(list[0].line, 1);
  EXPECT_EQ(list[0].column, 7);
  EXPECT_NE(list[0].message.find("unterminated quoted string"), std::string::npos);
  const auto single = problems("description: 'it''s fine'\nname: 'abc\nduration: 5\n");
  ASSERT_EQ(single.size(), 1u) << all(single);
  EXPECT_EQ(single[0].line, 2);
  // Inside a flow list yaml-cpp fails at the end of the file: the error is moved to the quote.
  const auto flow = problems("name: x\nrobot: {mass: 10}\nleader: {start: [\"1, 0, 0]}\n");
  ASSERT_EQ(flow.size(), 1u) << all(flow);
  EXPECT_EQ(flow[0].line, 3);
  EXPECT_EQ(flow[0].column, 18);
  EXPECT_NE(flow[0].message.find("never closed"), std::string::npos) << flow[0].message;
  // An unclosed bracket: at the end of the file, with the hint.
  const auto bracket = problems("name: x\nleader: {start: [1, 0, 0\n");
  ASSERT_EQ(bracket.size(), 1u) << all(bracket);
  EXPECT_NE(bracket[0].message.find("YAML syntax error"), std::string::npos);
  EXPECT_NE(bracket[0].message.find("unterminated quote or bracket?"), std::string::npos)
      << bracket[0].message;
  // Quotes that close, across lines too, are fine.
  EXPECT_TRUE(problems("name: \"a\n  b\"\ndescription: 'x: \"y'\n").empty());
}

TEST(Scenario, NumbersBeyondRangeAreErrorsNotTypeMismatches) {
  const auto list = problems("seed: 99999999999999999999999\nrobot: {mass: 1e400}\n");
  const fs::Diagnostic* seed = find_key(list, "seed");
  const fs::Diagnostic* mass = find_key(list, "robot.mass");
  ASSERT_TRUE(seed && mass) << all(list);
  EXPECT_NE(seed->message.find("out of range"), std::string::npos) << seed->message;
  EXPECT_NE(mass->message.find("beyond the range of a number"), std::string::npos);
}

TEST(Scenario, NonFiniteAndHugeNumbersFailAtTheirKey) {
  const std::string yaml =
      "leader:\n"
      "  start: [0, .nan, 0]\n"
      "  path: {waypoints: [[0, 0], [2e6, 0]], speed: 0.3}\n"
      "followers:\n"
      "  - start: [-2, 0, .inf]\n"
      "  - start: [-2, 2, 0]\n"
      "    friction: {viscous: 1e13}\n"
      "  - start: [-3, 1, 0]\n"
      "formation: {spacing: 2.6, obstacle_repulsion_gain: 1e300}\n"
      "control: {dynamic: {type: pd, k4: [100, .nan]}}\n"
      "squads: {count: 2, offset: [1e7, 0]}\n"
      "world:\n"
      "  landmarks: [[0, 0], [-1e9, 0]]\n"
      "  obstacles: [{center: [5, 1e7], radius: 1}, {center: [5, 5], radius: 2e6}]\n";
  const auto list = problems(yaml);
  for (const char* key : {"leader.start", "leader.path.waypoints[1]", "followers[0].start",
                          "followers[1].friction.viscous", "formation.obstacle_repulsion_gain",
                          "control.dynamic.k4", "squads.offset", "world.landmarks[1]",
                          "world.obstacles[0].center", "world.obstacles[1].radius"}) {
    EXPECT_NE(find_key(list, key), nullptr) << key << "\n" << all(list);
  }
  const fs::Diagnostic* waypoint = find_key(list, "leader.path.waypoints[1]");
  ASSERT_NE(waypoint, nullptr);
  EXPECT_EQ(waypoint->line, 3);
  EXPECT_EQ(waypoint->column, 30);
  // One message per problem: k4's own check already names the NaN gain.
  int k4 = 0;
  for (const fs::Diagnostic& d : list) k4 += d.key.rfind("control.dynamic.k4", 0) == 0;
  EXPECT_EQ(k4, 1) << all(list);
  // The farthest squad copy counts, not only the offset between neighbours.
  const auto far =
      problems(formation_yaml("squads: {count: 400, columns: 20, offset: [6e4, 10]}\n"));
  ASSERT_NE(find_key(far, "squads.offset"), nullptr) << all(far);
  EXPECT_NE(find_key(far, "squads.offset")->message.find("farthest copy"), std::string::npos);
  // A scenario built in code gets the same checks.
  fs::Scenario sc = fs::parse_scenario(formation_yaml(), "t.yaml");
  sc.world.obstacles.push_back({fleetform::Vec2(NAN, 0.0), 1.0});
  sc.leader->robot.params.payload.mass = 1e20;
  const auto code = fs::validate(sc);
  EXPECT_NE(find_key(code, "world.obstacles[0].center"), nullptr) << all(code);
  EXPECT_NE(find_key(code, "leader.payload.mass"), nullptr) << all(code);
}

TEST(Scenario, TickCountsMustFit) {
  const auto long_run = problems(formation_yaml("duration: 1e17\n"));
  const fs::Diagnostic* duration = find_key(long_run, "duration");
  ASSERT_NE(duration, nullptr) << all(long_run);
  EXPECT_EQ(duration->message,
            "too many control ticks: 1e19 (duration / dt.control); the limit is 1e10");
  EXPECT_EQ(duration->line, 4);
  EXPECT_NE(find_key(long_run, "dt.physics"), nullptr) << all(long_run);

  const auto fine = problems(formation_yaml("duration: 10\ndt: {physics: 1e-300}\n"));
  const fs::Diagnostic* physics = find_key(fine, "dt.physics");
  ASSERT_NE(physics, nullptr) << all(fine);
  EXPECT_NE(physics->message.find("too many physics steps"), std::string::npos);
  const fs::Diagnostic* substeps = find_key(fine, "dt.control");
  ASSERT_NE(substeps, nullptr) << all(fine);
  EXPECT_NE(substeps->message.find("dt.control / dt.physics = 1e298"), std::string::npos)
      << substeps->message;

  const auto log = problems(formation_yaml("dt: {log: 1e300}\n"));
  ASSERT_NE(find_key(log, "dt.log"), nullptr) << all(log);
  const auto short_run = problems(formation_yaml("duration: 0.004\n"));
  ASSERT_NE(find_key(short_run, "duration"), nullptr) << all(short_run);
  EXPECT_NE(find_key(short_run, "duration")->message.find("shorter than one control tick"),
            std::string::npos);
}

TEST(Scenario, SlamScanRateFitsTheControlTicks) {
  auto with_rate = [](const std::string& rate) {
    return "leader:\n"
           "  start: [0, 0, 0]\n"
           "  slam: {enabled: true, sensor: {rate: " +
           rate +
           "}}\n"
           "world: {landmarks: [[3, 0]]}\n";
  };
  EXPECT_TRUE(problems(with_rate("10")).empty()) << all(problems(with_rate("10")));
  EXPECT_TRUE(problems(with_rate("100")).empty());   // a scan every tick
  EXPECT_TRUE(problems(with_rate("0.01")).empty());  // below 1/duration: only the scan at t = 0
  const auto fast = problems(with_rate("1e9"));
  ASSERT_EQ(fast.size(), 1u) << all(fast);
  EXPECT_EQ(fast[0].key, "leader.slam.sensor.rate");
  EXPECT_EQ(fast[0].line, 3);
  EXPECT_NE(fast[0].message.find("<= 1 / dt.control = 100 Hz"), std::string::npos);
  const auto slow = problems(with_rate("1e-300"));
  ASSERT_EQ(slow.size(), 1u) << all(slow);
  EXPECT_NE(slow[0].message.find("too low"), std::string::npos) << slow[0].message;
  const auto uneven = problems(with_rate("30"));
  ASSERT_EQ(uneven.size(), 1u) << all(uneven);
  EXPECT_NE(uneven[0].message.find("whole number of control ticks"), std::string::npos);
  EXPECT_NE(uneven[0].message.find("33.3333 or 25 Hz"), std::string::npos) << uneven[0].message;
}

TEST(Scenario, LogStepsPerFileAreAtLeastOneAtTheirLine) {
  EXPECT_TRUE(problems("name: x\noutput: {robots_every: 10, nn_every: 5}\n").empty());
  for (const std::string key : {"robots_every", "nn_every"}) {
    for (const std::string bad : {"0", "-3"}) {
      const auto list = problems("name: x\noutput:\n  " + key + ": " + bad + "\n");
      ASSERT_EQ(list.size(), 1u) << all(list);
      EXPECT_EQ(list[0].key, "output." + key);
      EXPECT_EQ(list[0].line, 3);
      EXPECT_NE(list[0].message.find("must be >= 1"), std::string::npos) << list[0].message;
    }
  }
}

// yaml-cpp 0.7's LoadAll loops forever on these; they must be syntax errors at the token.
TEST(Scenario, ATokenThatCannotStartAValueIsASyntaxErrorNotAHang) {
  for (const std::string text : {",", "name: x\n---\n,\n", "!tag ,"}) {
    SCOPED_TRACE(text);
    const auto list = problems(text);
    ASSERT_EQ(list.size(), 1u) << all(list);
    EXPECT_NE(list[0].message.find("YAML syntax error"), std::string::npos) << list[0].message;
    EXPECT_GT(list[0].line, 0);
  }
}

TEST(Scenario, TextsWithControlCharactersSurviveTheRoundTrip) {
  for (const std::string name : {"a\r", "tab\there", "line\nbreak", "\r\n"}) {
    fs::Scenario sc;
    sc.name = name;
    sc.description = name + "!";
    const std::string yaml = fs::to_yaml(sc);
    const fs::Scenario back = fs::parse_scenario(yaml, "round-trip.yaml");
    EXPECT_EQ(back.name, name) << yaml;
    EXPECT_EQ(back.description, name + "!") << yaml;
    EXPECT_EQ(fs::to_yaml(back), yaml);
  }
}

TEST(Scenario, SizesAreBoundedBeforeAnythingIsAllocated) {
  const auto squads = problems(formation_yaml("squads: {count: 100000}\n"));
  const fs::Diagnostic* count = find_key(squads, "squads.count");
  ASSERT_NE(count, nullptr) << all(squads);
  EXPECT_EQ(count->message,
            "too many robots: 400000 (squads.count * (followers + 1) + robots); the limit is "
            "200000");
  EXPECT_NE(find_key(problems(formation_yaml("squads: {count: 2000000000}\n")), "squads.count"),
            nullptr);
  const auto hidden = problems(
      formation_yaml("control: {dynamic: {type: nn_velocity, network: {hidden: 20000}}}\n"));
  const fs::Diagnostic* h = find_key(hidden, "control.dynamic.network.hidden");
  ASSERT_NE(h, nullptr) << all(hidden);
  EXPECT_NE(h->message.find("10000"), std::string::npos);
  // Each network fits, but not a fleet of them.
  const auto fleet =
      problems(formation_yaml("control: {dynamic: {type: nn_velocity, network: {hidden: 10000}}}\n"
                              "squads: {count: 1000, columns: 40, offset: [12, 12]}\n"));
  const fs::Diagnostic* total = find_key(fleet, "leader.control.dynamic.network.hidden");
  ASSERT_NE(total, nullptr) << all(fleet);
  EXPECT_NE(total->message.find("4e7 hidden units"), std::string::npos) << total->message;
  const auto landmarks = problems(
      "leader: {start: [0, 0, 0], slam: {enabled: true}}\n"
      "world: {generate_landmarks: {count: 20000, min_corner: [0, 0], max_corner: [1e4, 1e4]}}\n");
  EXPECT_NE(find_key(landmarks, "world.generate_landmarks.count"), nullptr) << all(landmarks);
  const auto packed = problems(
      "leader: {start: [0, 0, 0], slam: {enabled: true}}\n"
      "world: {generate_landmarks: {count: 100, min_corner: [0, 0], max_corner: [5, 5],\n"
      "                             min_separation: 2}}\n");
  const fs::Diagnostic* fit = find_key(packed, "world.generate_landmarks.count");
  ASSERT_NE(fit, nullptr) << all(packed);
  EXPECT_NE(fit->message.find("cannot fit"), std::string::npos);
  EXPECT_NE(find_key(problems("leader: {start: [0, 0, 0], slam: {max_landmarks: 100000}}\n"),
                     "leader.slam.max_landmarks"),
            nullptr);
}

TEST(Scenario, KeysWithoutEffectAreErrors) {
  const auto unused =
      problems(formation_yaml("world: {generate_landmarks: {count: 5, max_corner: [10, 10]}}\n"));
  ASSERT_NE(find_key(unused, "world.generate_landmarks"), nullptr) << all(unused);
  // A standalone robot without a path would drive to the origin.
  const auto pathless = problems("robots: [{start: [3, 4, 0]}]\n");
  ASSERT_EQ(pathless.size(), 1u) << all(pathless);
  EXPECT_EQ(pathless[0].key, "robots[0].path");
  EXPECT_EQ(pathless[0].line, 1);
}
