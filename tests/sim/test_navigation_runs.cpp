// Runs with a navigating leader: it maps an unknown world from its lidar, re-plans when a wall it
// had not seen blocks its path, reaches its goals without touching anything, ends `stuck` when
// no path exists, and gives the same bytes on one and two threads.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "fleetform/scenario/scenario.hpp"
#include "fleetform/sim/simulation.hpp"
#include "fleetform/study/study.hpp"
#include "sim_fixture.hpp"

namespace fs = fleetform::scenario;
namespace fsim = fleetform::sim;
namespace ft = fleetform::testing;
using fleetform::Vec2;

namespace {

// A wall across the straight line from the start to the goal, open at its upper end: the first
// plan (unknown cells free) runs into it, the lidar sees it, the leader re-plans round it.
std::string wall_world(const std::string& map, const std::string& goals) {
  return "name: nav\n"
         "duration: 60.0\n"
         "leader:\n"
         "  start: [0.0, 0.0, 0.0]\n"
         "  lidar: {beams: 90, fov_deg: 360, range: 4.0, range_noise: 0.01, rate: 10}\n"
         "  navigation: {goals: " +
         goals + ", map: " + map +
         ", clearance: body}\n"
         "world:\n"
         "  bounds: [[-2.0, -4.0], [10.0, 4.0]]\n"
         "  obstacles:\n"
         "    - {wall: [[4.0, -4.0], [4.0, 1.5]], thickness: 0.2}\n";
}

}  // namespace

TEST(NavigationRuns, LeaderFindsItsWayRoundAWallItDidNotKnow) {
  const fs::Scenario sc = fs::parse_scenario(wall_world("unknown", "[[8.0, 0.0]]"), "nav.yaml");
  fsim::Simulation sim(sc);
  sim.run();
  EXPECT_EQ(sim.status(), fsim::Status::finished) << sim.stop_reason();
  const fsim::Metrics m = sim.metrics();
  ASSERT_TRUE(m.navigation);
  EXPECT_EQ(m.navigation->goals_reached, 1);
  EXPECT_GE(m.navigation->replans, 1);  // the straight first plan was blocked by the wall
  EXPECT_GT(m.navigation->min_clearance_m, 0.0);
  EXPECT_EQ(m.safety.obstacle_collisions, 0);
  EXPECT_GT(m.navigation->path_length_m, 8.0 + 1.0);  // round the wall, not through it
  EXPECT_GT(m.navigation->map_iou, 0.2);
  ASSERT_NE(sim.navigation_grid(), nullptr);
  // The leader stops at its goal: its axle is within the tolerance at the end.
  const auto& leader = sim.robots()[0].state;
  EXPECT_LT((Vec2(leader.x, leader.y) - Vec2(8.0, 0.0)).norm(), 0.3 + 0.05);
}

TEST(NavigationRuns, AKnownMapPlansRoundTheWallAtOnce) {
  const fs::Scenario sc =
      fs::parse_scenario(wall_world("known", "[[8.0, 0.0], [0.0, 0.0]]"), "nav.yaml");
  fsim::Simulation sim(sc);
  sim.run();
  const fsim::Metrics m = sim.metrics();
  ASSERT_TRUE(m.navigation);
  EXPECT_EQ(m.navigation->goals_reached, 2) << sim.stop_reason();
  EXPECT_EQ(m.navigation->replans, 0);  // the map was right from the start
  EXPECT_TRUE(std::isnan(m.navigation->map_iou));
  EXPECT_EQ(m.safety.obstacle_collisions, 0);
}

TEST(NavigationRuns, AWalledInGoalEndsTheRunStuckWithItsFiles) {
  std::string yaml = wall_world("known", "[[8.0, 0.0]]");
  yaml += "    - {wall: [[4.0, 1.5], [4.0, 4.0]], thickness: 0.2}\n";  // the gap closed
  const fs::Scenario sc = fs::parse_scenario(yaml, "stuck.yaml");
  const auto dir = std::filesystem::temp_directory_path() / "fleetform_nav_stuck";
  std::filesystem::remove_all(dir);
  const ft::TestRun run = ft::run_quiet(sc, dir);
  EXPECT_EQ(run.result.status, fsim::Status::stuck);
  EXPECT_TRUE(run.result.stuck());
  EXPECT_NE(run.message.find("stuck"), std::string::npos) << run.message;
  EXPECT_NE(run.message.find("no_path"), std::string::npos) << run.message;
  EXPECT_TRUE(run.metrics.contains("stuck"));
  EXPECT_EQ(run.metrics["navigation"]["goals_reached"], 0);
  EXPECT_TRUE(std::filesystem::exists(dir / "fleet.csv"));
  // The map it knew is written even though the run ended early.
  EXPECT_TRUE(std::filesystem::exists(dir / "map.yaml"));
  EXPECT_TRUE(std::filesystem::exists(dir / "map.pgm"));
  std::filesystem::remove_all(dir);
}

TEST(NavigationRuns, SameBytesOnOneAndTwoThreads) {
  std::string yaml = wall_world("unknown", "[[8.0, 0.0]]");
  yaml.replace(yaml.find("duration: 60.0"), 14, "duration: 12.0");
  yaml +=
      "followers:\n"
      "  - start: [-0.8, 1.3, 0.0]\n"
      "  - start: [-0.8, -1.3, 0.0]\n"
      "formation: {spacing: 2.6, sensing_range: 4.0}\n";
  const fs::Scenario sc = fs::parse_scenario(yaml, "nav.yaml");
  const std::string one = ft::run_bytes(sc, 1), two = ft::run_bytes(sc, 2);
  EXPECT_FALSE(one.empty());
  EXPECT_EQ(one, two);
}

// The built-in unknown-office: the navigating leader maps two rooms, finds the doorway between
// them (narrower than the pentagon) and leads the followers through it in line; over ten seeds
// (the lidar's range noise and the network weights change) nothing touches anything and every
// goal is reached.
TEST(NavigationRuns, UnknownOfficeReachesEveryGoalInColumnWithoutCollisionsOverTenSeeds) {
  const auto builtin = fs::find_builtin("unknown-office");
  ASSERT_TRUE(builtin);
  fs::Scenario sc = fs::parse_scenario(builtin->yaml, "unknown-office");
  const int goals = static_cast<int>(sc.leader->navigation->goals.size());
  for (unsigned seed = 1; seed <= 10; ++seed) {
    sc.seed = seed;
    fsim::Simulation sim(sc);
    sim.run();
    const fsim::Metrics m = sim.metrics();
    ASSERT_TRUE(m.navigation && m.formation);
    EXPECT_EQ(m.navigation->goals_reached, goals) << "seed " << seed << ": " << sim.stop_reason();
    EXPECT_EQ(m.safety.obstacle_collisions, 0) << "seed " << seed;
    EXPECT_EQ(m.formation->collisions, 0) << "seed " << seed;
    ASSERT_TRUE(m.formation->column_time_s);
    EXPECT_GT(*m.formation->column_time_s, 0.0) << "seed " << seed;  // through the door in line
  }
}

// A robot that stopped on the leader's way (a `stop` fault) is not a teammate to look through:
// the leader maps it, plans and steers round it and reaches its goal, never touching it. (Its
// scan used to be masked for every other robot, stopped ones included: it drove into it.)
TEST(NavigationRuns, LeaderGoesRoundARobotThatStoppedOnItsWay) {
  const std::string yaml =
      "name: nav-stopped\n"
      "duration: 40.0\n"
      "robot: {half_track: 0.15, body_radius: 0.2}\n"
      "leader:\n"
      "  start: [0.0, 0.0, 0.0]\n"
      "  lidar: {beams: 90, fov_deg: 360, range: 4.0, range_noise: 0.01, rate: 10}\n"
      "  navigation: {goals: [[8.0, 0.0]], map: unknown, clearance: body}\n"
      "robots:\n"
      "  - {name: blocker, start: [4.0, 0.0, 1.5708], path: {type: hold}}\n"
      "faults:\n"
      "  - {robot: blocker, at: 0.0, kind: stop}\n"
      "world:\n"
      "  bounds: [[-2.0, -4.0], [10.0, 4.0]]\n";
  const fs::Scenario sc = fs::parse_scenario(yaml, "nav-stopped.yaml");
  fsim::Simulation sim(sc);
  std::size_t leader = 0, blocker = 0;
  for (std::size_t i = 0; i < sim.robots().size(); ++i) {
    (sim.robots()[i].name == "blocker" ? blocker : leader) = i;
  }
  ASSERT_NE(leader, blocker);
  double closest_m = 1e9;
  while (sim.status() == fsim::Status::running) {
    sim.step();
    const auto& l = sim.robots()[leader].state;
    const auto& b = sim.robots()[blocker].state;
    closest_m = std::min(closest_m, std::hypot(l.x - b.x, l.y - b.y));
  }
  EXPECT_EQ(sim.status(), fsim::Status::finished) << sim.stop_reason();
  const fsim::Metrics m = sim.metrics();
  ASSERT_TRUE(m.navigation);
  EXPECT_EQ(m.navigation->goals_reached, 1);
  // The blocker never moved (stopped from t = 0) and the bodies never touched.
  EXPECT_NEAR(sim.robots()[blocker].state.x, 4.0, 1e-9);
  EXPECT_GT(closest_m, 0.2 + 0.2);
  std::printf("stopped robot: closest axle distance %.3f m, path %.2f m, %d re-plans\n", closest_m,
              m.navigation->path_length_m, m.navigation->replans);
}

namespace {

/// The run of the built-in study `clutter` at `density` (its `description`) and `seed`.
fs::Scenario clutter_run(const std::string& density, std::uint64_t seed) {
  const fleetform::study::Plan plan =
      fleetform::study::plan_study(fleetform::study::load_study("clutter"));
  for (const fleetform::study::PlannedRun& run : plan.runs) {
    if (plan.combinations[run.combination][0] == density && run.seed == seed) {
      return plan.scenario(run);
    }
  }
  ADD_FAILURE() << "clutter has no run at density " << density << ", seed " << seed;
  return {};
}

}  // namespace

// The leader's local planner sees the followers that cannot give way. In the clutter study's
// forest of 20.8 obstacles per 100 m^2 (seed 3) the leader, its scan masked for every teammate,
// turned at t = 40.4 s into a follower standing against a trunk (v = 0.01 m/s): axles 0.36 m
// apart, bodies of 0.2 m. Kept in the local planner's scan while it is pressed against the
// world, the follower is driven round.
TEST(NavigationRuns, TheLeaderDrivesIntoNoFollowerInADenseForest) {
  fs::Scenario sc = clutter_run("20.8", 3);
  sc.duration = 45.0;
  fsim::Simulation sim(sc);
  sim.run();
  const fsim::Metrics m = sim.metrics();
  ASSERT_TRUE(m.formation);
  EXPECT_EQ(m.formation->collisions, 0);
  EXPECT_GT(m.formation->min_robot_distance_m, 0.4);  // two body radii
}

// The formation's wide way is worth a detour, not any: in the forest of 15.6 (seed 2) the preferred
// clearance (polygon radius + body, 0.89 m, no gap of the forest is that wide) found a way
// through the unknown cells round the forest again and again, and the leader explored for it
// until the 80 s ran out. Taking the fallback's path once the wide one is longer by 20 % and
// 3 m, it crosses the forest (in 57 s).
TEST(NavigationRuns, TheLeaderCrossesADenseForestInsteadOfExploringForAWideWay) {
  const fs::Scenario sc = clutter_run("15.6", 2);
  fsim::Simulation sim(sc);
  sim.run();
  const fsim::Metrics m = sim.metrics();
  ASSERT_TRUE(m.navigation && m.formation);
  EXPECT_EQ(m.navigation->goals_reached, 1) << sim.stop_reason();
  EXPECT_EQ(m.formation->collisions, 0);
  EXPECT_EQ(m.safety.obstacle_collisions, 0);
}
