// The leader's navigation keys: read with their defaults, written back, and refused at their line
// and column when they contradict the rest of the scenario.
#include <gtest/gtest.h>

#include <string>

#include "fleetform/scenario/scenario.hpp"

namespace fs = fleetform::scenario;

namespace {
const std::string kNav =
    "name: n\n"
    "leader:\n"
    "  start: [0.0, 0.0, 0.0]\n"
    "  lidar: {beams: 90, range: 5.0}\n"
    "  navigation: {goals: [[5.0, 1.0], [8.0, -1.0]], goal_tolerance: 0.4, map: unknown,\n"
    "               grid_resolution: 0.05, clearance: body, replan_period: 2.0}\n"
    "world:\n"
    "  bounds: [[-2.0, -3.0], [10.0, 3.0]]\n";

std::string all(const std::vector<fs::Diagnostic>& list) {
  std::string text;
  for (const auto& d : list) text += d.to_string() + "\n";
  return text;
}
const fs::Diagnostic* find_key(const std::vector<fs::Diagnostic>& list, const std::string& key) {
  for (const fs::Diagnostic& d : list) {
    if (d.key == key) return &d;
  }
  return nullptr;
}
}  // namespace

TEST(NavigationKeys, ReadWithDefaultsAndWrittenBack) {
  const fs::Scenario sc = fs::parse_scenario(kNav, "n.yaml");
  ASSERT_TRUE(sc.leader->navigation);
  const fs::NavigationConfig& nav = *sc.leader->navigation;
  ASSERT_EQ(nav.goals.size(), 2u);
  EXPECT_DOUBLE_EQ(nav.goals[1].x(), 8.0);
  EXPECT_DOUBLE_EQ(nav.goal_tolerance, 0.4);
  EXPECT_EQ(nav.map, fs::NavigationMap::unknown);
  EXPECT_DOUBLE_EQ(nav.grid_resolution, 0.05);
  EXPECT_EQ(nav.clearance, fs::NavigationClearance::body);
  EXPECT_EQ(nav.planner, fs::NavigationPlanner::astar);  // default
  EXPECT_EQ(nav.local, fs::NavigationLocal::dwa);        // default
  EXPECT_DOUBLE_EQ(nav.replan_period, 2.0);
  EXPECT_FALSE(sc.leader->robot.path);
  const std::string written = fs::to_yaml(sc);
  EXPECT_NE(written.find("navigation"), std::string::npos);
  const fs::Scenario again = fs::parse_scenario(written, "again.yaml");
  EXPECT_EQ(fs::to_yaml(again), written);
  ASSERT_TRUE(again.leader->navigation);
  EXPECT_EQ(again.leader->navigation->clearance, fs::NavigationClearance::body);
}

TEST(NavigationKeys, RefusedWithAPathWithoutALidarAndOutsideTheBounds) {
  const std::string yaml =
      "name: n\n"
      "leader:\n"
      "  start: [0.0, 0.0, 0.0]\n"
      "  path: {type: waypoints, waypoints: [[0.8, 0.0], [10.0, 0.0]]}\n"
      "  navigation:\n"
      "    goals: [[5.0, 1.0], [50.0, 0.0]]\n"
      "    goal_tolerance: 0.0\n"
      "    planner: dijkstra\n"
      "world:\n"
      "  bounds: [[-2.0, -3.0], [10.0, 3.0]]\n";
  const auto d = fs::check_scenario(yaml, "n.yaml");
  const std::string text = all(d);
  EXPECT_TRUE(find_key(d, "leader.path")) << text;
  EXPECT_TRUE(find_key(d, "leader.navigation.map")) << text;  // unknown needs a lidar
  const fs::Diagnostic* goal = find_key(d, "leader.navigation.goals[1]");
  ASSERT_TRUE(goal) << text;
  EXPECT_NE(goal->message.find("bounds"), std::string::npos);
  const fs::Diagnostic* tol = find_key(d, "leader.navigation.goal_tolerance");
  ASSERT_TRUE(tol) << text;
  EXPECT_EQ(tol->line, 7) << text;  // placed at the key in the file
  EXPECT_TRUE(find_key(d, "leader.navigation.planner")) << text;
}

TEST(NavigationKeys, KnownMapNeedsNoLidarAndGoalsAreRequired) {
  const std::string known =
      "name: n\n"
      "leader:\n"
      "  start: [0.0, 0.0, 0.0]\n"
      "  navigation: {goals: [[5.0, 1.0]], map: known}\n";
  EXPECT_TRUE(fs::check_scenario(known, "n.yaml").empty())
      << all(fs::check_scenario(known, "n.yaml"));
  const std::string none =
      "name: n\n"
      "leader:\n"
      "  start: [0.0, 0.0, 0.0]\n"
      "  navigation: {goals: [], map: known}\n";
  EXPECT_TRUE(find_key(fs::check_scenario(none, "n.yaml"), "leader.navigation.goals"));
}
