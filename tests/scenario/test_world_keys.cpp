// The world keys of a scenario: polygons, walls, bounds, a map file, lidars and scans_every --
// read, validated at their line and column, and written back.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "fleetform/scenario/scenario.hpp"

namespace fs = fleetform::scenario;

namespace {
const std::string kBase =
    "name: w\n"
    "leader:\n"
    "  start: [0.0, 0.0, 0.0]\n"
    "  path: {type: waypoints, waypoints: [[0.8, 0.0], [10.0, 0.0]], speed: 0.3}\n";

const fs::Diagnostic* find_key(const std::vector<fs::Diagnostic>& list, const std::string& key) {
  for (const fs::Diagnostic& d : list) {
    if (d.key == key) return &d;
  }
  return nullptr;
}
std::string all(const std::vector<fs::Diagnostic>& list) {
  std::string text;
  for (const auto& d : list) text += d.to_string() + "\n";
  return text;
}
}  // namespace

TEST(WorldKeys, ShapesBoundsLidarAndScansReadAndRoundTrip) {
  const std::string yaml = kBase +
                           "  lidar: {beams: 90, fov_deg: 180, range: 5.0, range_noise: 0.0, "
                           "rate: 10}\n"
                           "world:\n"
                           "  bounds: [[-5.0, -5.0], [20.0, 5.0]]\n"
                           "  obstacles:\n"
                           "    - {polygon: [[3.0, 2.0], [4.0, 2.0], [4.0, 3.0]]}\n"
                           "    - {center: [5.0, -2.0], radius: 0.5}\n"
                           "    - {wall: [[0.0, 4.0], [10.0, 4.0], [10.0, 3.0]], thickness: 0.3}\n"
                           "output: {scans_every: 3}\n";
  const fs::Scenario sc = fs::parse_scenario(yaml, "w.yaml");
  ASSERT_EQ(sc.world.obstacles.size(), 1u);
  ASSERT_EQ(sc.world.shapes.size(), 2u);
  EXPECT_EQ(sc.world.shapes[0].kind, fleetform::world::ObstacleKind::polygon);
  EXPECT_EQ(sc.world.shapes[1].kind, fleetform::world::ObstacleKind::wall);
  EXPECT_EQ(sc.world.shapes[1].points.size(), 3u);
  EXPECT_DOUBLE_EQ(sc.world.shapes[1].thickness_m, 0.3);
  ASSERT_TRUE(sc.world.bounds);
  EXPECT_DOUBLE_EQ(sc.world.bounds->max.x(), 20.0);
  ASSERT_TRUE(sc.leader->robot.lidar);
  EXPECT_EQ(sc.leader->robot.lidar->beams, 90);
  EXPECT_DOUBLE_EQ(sc.leader->robot.lidar->fov_deg, 180.0);
  EXPECT_EQ(sc.output.scans_every, 3);
  const std::string written = fs::to_yaml(sc);
  const fs::Scenario again = fs::parse_scenario(written, "again.yaml");
  EXPECT_EQ(fs::to_yaml(again), written);
  EXPECT_EQ(again.world.shapes.size(), 2u);
  EXPECT_TRUE(again.leader->robot.lidar);
  // Without the keys nothing new is written (existing scenario.yaml files stay the same).
  const std::string plain = fs::to_yaml(fs::parse_scenario(kBase, "plain.yaml"));
  for (const char* key : {"lidar", "bounds", "map", "scans_every"}) {
    EXPECT_EQ(plain.find(key), std::string::npos) << key;
  }
}

TEST(WorldKeys, RobotDefaultsLidarReachesEveryEntry) {
  const std::string yaml = kBase +
                           "robot: {lidar: {beams: 12}}\n"
                           "followers:\n"
                           "  - start: [-1.5, -1.5, 0.0]\n"
                           "  - {start: [-1.5, 1.5, 0.0], lidar: {range: 3.0}}\n"
                           "formation: {spacing: 2.5, sensing_range: 4.0}\n";
  const fs::Scenario sc = fs::parse_scenario(yaml, "w.yaml");
  ASSERT_TRUE(sc.leader->robot.lidar);
  EXPECT_EQ(sc.leader->robot.lidar->beams, 12);
  ASSERT_TRUE(sc.followers[1].lidar);
  EXPECT_EQ(sc.followers[1].lidar->beams, 12);  // inherited
  EXPECT_DOUBLE_EQ(sc.followers[1].lidar->range_m, 3.0);
}

TEST(WorldKeys, GeometryErrorsArePlacedAtTheObstacleInFileOrder) {
  // A disc after a polygon: validation numbers discs first, the file the other way round.
  const std::string yaml = kBase +
                           "world:\n"
                           "  obstacles:\n"
                           "    - {polygon: [[3.0, 2.0], [4.0, 3.0], [4.0, 2.0], [3.0, 3.0]]}\n"
                           "    - {center: [5.0, -2.0], radius: -1.0}\n"
                           "    - {wall: [[1.0, 4.0], [1.0, 4.0]], thickness: 0.3}\n";
  const auto list = fs::check_scenario(yaml, "w.yaml");
  const fs::Diagnostic* disc = find_key(list, "world.obstacles[1].radius");
  ASSERT_NE(disc, nullptr) << all(list);
  EXPECT_EQ(disc->line, 8);
  bool polygon = false, wall = false;
  for (const fs::Diagnostic& d : list) {
    if (d.key.rfind("world.obstacles[0].polygon", 0) == 0) {
      polygon = true;
      EXPECT_EQ(d.line, 7) << d.to_string();
    }
    if (d.key.rfind("world.obstacles[2].wall", 0) == 0) {
      wall = true;
      EXPECT_EQ(d.line, 9) << d.to_string();
    }
  }
  EXPECT_TRUE(polygon) << all(list);  // self-intersecting (a bow tie)
  EXPECT_TRUE(wall) << all(list);     // a zero-length segment
}

TEST(WorldKeys, StartsAndLandmarksInsideAnyObstacleAreRefused) {
  const std::string yaml = kBase +
                           "world:\n"
                           "  landmarks: [[6.0, 4.0], [1.0, 1.0]]\n"
                           "  obstacles:\n"
                           "    - {polygon: [[-1.0, -1.0], [1.0, -1.0], [1.0, 0.5], [-1.0, 0.5]]}\n"
                           "    - {wall: [[5.0, 4.0], [7.0, 4.0]], thickness: 0.4}\n";
  const auto list = fs::check_scenario(yaml, "w.yaml");
  const fs::Diagnostic* start = find_key(list, "leader.start");
  ASSERT_NE(start, nullptr) << all(list);
  EXPECT_NE(start->message.find("inside an obstacle"), std::string::npos);
  EXPECT_EQ(start->line, 3);
  EXPECT_NE(find_key(list, "world.landmarks[0]"), nullptr) << all(list);
  EXPECT_EQ(find_key(list, "world.landmarks[1]"), nullptr) << all(list);
  // Outside the bounds is inside the outer wall.
  const auto outside =
      fs::check_scenario(kBase + "world: {bounds: [[2.0, -5.0], [9.0, 5.0]]}\n", "w.yaml");
  EXPECT_NE(find_key(outside, "leader.start"), nullptr) << all(outside);
}

TEST(WorldKeys, BadLidarScansEveryBoundsAndMapAreReported) {
  const std::string yaml = kBase +
                           "  lidar: {beams: 0, rate: 500}\n"
                           "world:\n"
                           "  bounds: [[0.0, 0.0]]\n"
                           "  map: no-such-map.yaml\n"
                           "output: {scans_every: 0}\n";
  const auto list = fs::check_scenario(yaml, "dir/w.yaml");
  EXPECT_NE(find_key(list, "leader.lidar.beams"), nullptr) << all(list);
  EXPECT_NE(find_key(list, "leader.lidar.rate"), nullptr) << all(list);  // > 1 / dt.control
  EXPECT_NE(find_key(list, "output.scans_every"), nullptr) << all(list);
  EXPECT_NE(find_key(list, "world.bounds"), nullptr) << all(list);
  const fs::Diagnostic* map = find_key(list, "world.map");
  ASSERT_NE(map, nullptr) << all(list);
  EXPECT_EQ(map->line, 8);
  EXPECT_NE(map->message.find("no-such-map.yaml"), std::string::npos) << map->message;
}

TEST(WorldKeys, MapPathIsRelativeToTheScenarioFile) {
  const std::filesystem::path dir =
      std::filesystem::path(FLEETFORM_BINARY_DIR) / "test-output" / "world-keys-map";
  std::filesystem::create_directories(dir / "maps");
  {
    std::ofstream(dir / "maps" / "m.pgm", std::ios::binary) << "P5\n4 4\n255\n"
                                                            << std::string(16, '\xfe');
    std::ofstream(dir / "maps" / "m.yaml")
        << "image: m.pgm\nresolution: 1.0\norigin: [-2.0, -2.0, 0.0]\nnegate: 0\n"
           "occupied_thresh: 0.65\nfree_thresh: 0.196\n";
    std::ofstream(dir / "s.yaml") << "name: m\nrobots:\n  - {start: [0.0, 0.0, 0.0], path: "
                                     "{type: hold}}\nworld: {map: maps/m.yaml}\n";
  }
  const fs::Scenario sc = fs::load_scenario((dir / "s.yaml").string());
  EXPECT_TRUE(std::filesystem::path(sc.world.map).is_absolute()) << sc.world.map;
  EXPECT_TRUE(std::filesystem::exists(sc.world.map)) << sc.world.map;
  // Written back absolute: the run folder's scenario.yaml reads from anywhere.
  EXPECT_EQ(fs::parse_scenario(fs::to_yaml(sc), "elsewhere.yaml").world.map, sc.world.map);
}

TEST(WorldKeys, MapEveryMustBeFiniteAndNotNegative) {
  for (const char* bad : {"-0.5", ".nan", ".inf"}) {
    SCOPED_TRACE(bad);
    const std::string yaml = kBase + "output: {map_every: " + bad + "}\n";
    const auto list = fs::check_scenario(yaml, "dir/w.yaml");
    const fs::Diagnostic* d = find_key(list, "output.map_every");
    ASSERT_NE(d, nullptr) << all(list);
    EXPECT_EQ(d->line, 5) << all(list);
    EXPECT_EQ(d->file, "dir/w.yaml");
  }
  for (const char* good : {"0", "0.25", "2"}) {
    const std::string yaml = kBase + "output: {map_every: " + good + "}\n";
    EXPECT_EQ(find_key(fs::check_scenario(yaml, "dir/w.yaml"), "output.map_every"), nullptr)
        << good;
  }
  // Not given: 1 s, and not written back; given: written back.
  const fs::Scenario sc = fs::parse_scenario(kBase, "w.yaml");
  EXPECT_EQ(sc.output.map_every_or_default_s(), 1.0);
  EXPECT_EQ(fs::to_yaml(sc).find("map_every"), std::string::npos);
  const fs::Scenario set = fs::parse_scenario(kBase + "output: {map_every: 2.5}\n", "w.yaml");
  EXPECT_EQ(set.output.map_every_or_default_s(), 2.5);
  const fs::Scenario again = fs::parse_scenario(fs::to_yaml(set), "again.yaml");
  EXPECT_EQ(again.output.map_every_s, 2.5);
}
