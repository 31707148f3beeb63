// metrics.json's "safety" block: robot bodies against the world's obstacles, with and without a
// formation.
#include <gtest/gtest.h>

#include <string>

#include "fleetform/scenario/scenario.hpp"
#include "fleetform/sim/metrics.hpp"
#include "fleetform/sim/simulation.hpp"

namespace fs = fleetform::scenario;
namespace fsim = fleetform::sim;

namespace {

fsim::Metrics run(const std::string& yaml) {
  fsim::Simulation sim(fs::parse_scenario(yaml, "test.yaml"));
  EXPECT_EQ(sim.run(), fsim::Status::finished) << sim.stop_reason();
  return sim.metrics();
}

// One robot driving along y = 0 from x = 0 to x = 6 (the control point, 0.8 m ahead of the axle,
// starts on the path), body radius 0.55 m.
std::string straight_robot(const std::string& obstacles) {
  return "duration: 20\n"
         "robots:\n"
         "  - start: [0, 0, 0]\n"
         "    control: {dynamic: {type: pd}}\n"
         "    path: {waypoints: [[0.8, 0], [6, 0]], speed: 0.5}\n"
         "world: {obstacles: " +
         obstacles + "}\n";
}

}  // namespace

TEST(SafetyMetrics, ARobotDrivingThroughAnObstacleCollidesOnce) {
  const fsim::Metrics m = run(straight_robot("[{center: [3, 0], radius: 0.5}]"));
  EXPECT_FALSE(m.formation.has_value());       // no formation: the count is still there
  EXPECT_EQ(m.safety.obstacle_collisions, 1);  // one contact event, however long it lasts
  ASSERT_TRUE(m.safety.min_obstacle_clearance_m.has_value());
  EXPECT_LT(*m.safety.min_obstacle_clearance_m, -1.0);  // the axle passes the centre
  const std::string json = fsim::to_json(m);
  EXPECT_NE(json.find("\"safety\": {\n    \"obstacle_collisions\": 1,"), std::string::npos) << json;
  EXPECT_LT(json.find("\"control\""), json.find("\"safety\""));
}

TEST(SafetyMetrics, ClearanceWithoutContactAndNullWithoutObstacles) {
  // Passes 2 m beside the axis: clearance 2 - 0.5 - 0.55 = 0.95 m at the closest.
  const fsim::Metrics beside = run(straight_robot("[{center: [3, 2], radius: 0.5}]"));
  EXPECT_EQ(beside.safety.obstacle_collisions, 0);
  ASSERT_TRUE(beside.safety.min_obstacle_clearance_m.has_value());
  EXPECT_NEAR(*beside.safety.min_obstacle_clearance_m, 0.95, 0.05);
  const fsim::Metrics none = run(straight_robot("[]"));
  EXPECT_EQ(none.safety.obstacle_collisions, 0);
  EXPECT_FALSE(none.safety.min_obstacle_clearance_m.has_value());
  EXPECT_NE(fsim::to_json(none).find("\"min_obstacle_clearance_m\": null"), std::string::npos);
  // Two obstacles in a row: two events.
  const fsim::Metrics two =
      run(straight_robot("[{center: [2, 0], radius: 0.3}, {center: [5, 0], radius: 0.3}]"));
  EXPECT_EQ(two.safety.obstacle_collisions, 2);
}

TEST(SafetyMetrics, ALeaderDrivingThroughAnObstacleIsCountedBesideRobotContacts) {
  const std::string yaml =
      "duration: 20\n"
      "leader:\n"
      "  start: [0, 0, 0]\n"
      "  path: {waypoints: [[0.8, 0], [8, 0]], speed: 0.5}\n"
      "followers: [{start: [-2, 0, 0]}, {start: [-2, 2, 0]}, {start: [-3, 1, 0]}]\n"
      "formation: {spacing: 2.6}\n"
      "world: {obstacles: [{center: [4, 0], radius: 0.4}]}\n";
  const fsim::Metrics m = run(yaml);
  ASSERT_TRUE(m.formation.has_value());
  EXPECT_GE(m.safety.obstacle_collisions, 1);
  ASSERT_TRUE(m.safety.min_obstacle_clearance_m.has_value());
  EXPECT_LT(*m.safety.min_obstacle_clearance_m, 0.0);
}
