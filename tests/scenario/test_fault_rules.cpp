// Fault schedules: who can take over a leader when, and the polygon that each fault leaves.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "fleetform/formation/formation_config.hpp"
#include "fleetform/scenario/scenario.hpp"

namespace fs = fleetform::scenario;

namespace {

// Three followers at L = 2.2 m: rho = L / sqrt(3) = 1.27 m clears follower (0.55 m) + leader
// (0.55 m) + margin (0.1 m) = 1.2 m; two followers would give rho = L / 2 = 1.1 m, one rho = L.
/// `followers` followers (at most 4) around a leader with `leader_extra` keys, then `extra`.
std::string scenario(const std::string& extra, int followers = 3,
                     const std::string& leader_extra = "") {
  const char* starts[] = {"[1, 0, 0]", "[-1, 0, 0]", "[0, 1, 0]", "[0, -1, 0]"};
  std::string text =
      "name: f\n"
      "duration: 60\n"
      "leader: {path: {type: circle, center: [0, 0], radius: 5}" +
      leader_extra +
      "}\n"
      "followers:\n";
  for (int i = 0; i < followers; ++i) text += std::string("  - {start: ") + starts[i] + "}\n";
  return text + "formation: {spacing: 2.2}\n" + extra;
}

std::vector<fs::Diagnostic> problems(const std::string& extra, int followers = 3,
                                     const std::string& leader_extra = "") {
  return fs::check_scenario(scenario(extra, followers, leader_extra), "f.yaml");
}

std::vector<std::string> keys(const std::string& extra, int followers = 3,
                              const std::string& leader_extra = "") {
  std::vector<std::string> out;
  for (const fs::Diagnostic& d : problems(extra, followers, leader_extra)) out.push_back(d.key);
  return out;
}

using Keys = std::vector<std::string>;

}  // namespace

TEST(FaultRules, TheBaseScenarioIsValid) {
  EXPECT_EQ(keys(""), Keys{});
  // The polygons the tests rely on, from the rule itself.
  fleetform::formation::FormationConfig config;
  config.spacing = 2.2;
  for (int n : {1, 3, 4}) {
    fleetform::ConfigErrors errors;
    fleetform::formation::validate_geometry(config, n, 0.55, 0.8, 0.55, errors);
    EXPECT_TRUE(errors.empty()) << n;
  }
  fleetform::ConfigErrors errors;
  fleetform::formation::validate_geometry(config, 2, 0.55, 0.8, 0.55, errors);
  EXPECT_FALSE(errors.empty());
}

TEST(FaultRules, ASuccessorMustStillBeInTheWorld) {
  EXPECT_EQ(keys("faults:\n"
                 "  - {robot: follower1, at: 10, kind: remove}\n"
                 "  - {robot: leader, at: 20, kind: stop, successor: follower1}\n"),
            Keys{"faults[1].successor"});
  // Listed after the leader's fault but earlier in time: still gone by then.
  EXPECT_EQ(keys("faults:\n"
                 "  - {robot: leader, at: 20, kind: remove, successor: follower1}\n"
                 "  - {robot: follower1, at: 10, kind: stop}\n"),
            Keys{"faults[0].successor"});
  const auto joins_later = problems(
      "faults:\n"
      "  - {robot: follower1, at: 30, kind: join}\n"
      "  - {robot: leader, at: 20, kind: remove, successor: follower1}\n");
  ASSERT_EQ(joins_later.size(), 1u);
  EXPECT_EQ(joins_later[0].key, "faults[1].successor");
  EXPECT_EQ(joins_later[0].line, 11);
  EXPECT_NE(joins_later[0].message.find("joins"), std::string::npos) << joins_later[0].message;
}

TEST(FaultRules, ASuccessorThatJoinedEarlierIsFine) {
  EXPECT_EQ(keys("faults:\n"
                 "  - {robot: follower4, at: 5, kind: join}\n"
                 "  - {robot: leader, at: 20, kind: remove, successor: follower4}\n"
                 "  - {robot: follower4, at: 40, kind: stop}\n",
                 4),
            Keys{});
}

TEST(FaultRules, EveryPolygonAfterAFaultObeysTheStartRule) {
  // 3 -> 2 followers: rho = 1.1 m < 1.2 m, refused at the fault that leaves two.
  const auto list = problems("faults: [{robot: follower3, at: 10, kind: remove}]\n");
  ASSERT_EQ(list.size(), 1u);
  EXPECT_EQ(list[0].key, "faults[0]");
  EXPECT_NE(list[0].message.find("2 followers"), std::string::npos) << list[0].message;
  // A successor leaves the polygon too.
  EXPECT_EQ(keys("faults: [{robot: leader, at: 10, kind: remove, successor: follower1}]\n"),
            Keys{"faults[0]"});
  // Without a body at the centre (a removed leader and no successor) two followers fit.
  EXPECT_EQ(keys("faults:\n"
                 "  - {robot: leader, at: 5, kind: remove}\n"
                 "  - {robot: follower3, at: 10, kind: remove}\n"),
            Keys{});
  // Down to one follower (rho = L) the polygon fits again, but the stretch at two is refused.
  EXPECT_EQ(keys("faults:\n"
                 "  - {robot: follower3, at: 10, kind: stop}\n"
                 "  - {robot: follower2, at: 20, kind: stop}\n"),
            Keys{"faults[0]"});
  // Two at the start (the third joins later) is the same polygon, refused at the join.
  EXPECT_EQ(keys("faults: [{robot: follower3, at: 10, kind: join}]\n"), Keys{"faults[0]"});
}

TEST(FaultRules, AFaultNeedsItsTime) {
  const auto list = problems("faults: [{robot: follower3, kind: stop}]\n", 4);
  ASSERT_EQ(list.size(), 1u);
  EXPECT_EQ(list[0].key, "faults[0].at");
  EXPECT_EQ(list[0].line, 10);
}

TEST(FaultRules, SensorOutagesNeedSlam) {
  EXPECT_EQ(keys("", 3, ", slam: {sensor: {outages: [[1, 2]]}}"),
            Keys{"leader.slam.sensor.outages"});
}
