// Validation of the geometry: every problem with its key path.
#include <gtest/gtest.h>

#include <limits>

#include "fleetform/world/world.hpp"

namespace fleetform::world {
namespace {

ObstacleConfig polygon(std::vector<Vec2> points) {
  ObstacleConfig o;
  o.kind = ObstacleKind::polygon;
  o.points = std::move(points);
  return o;
}

ObstacleConfig wall(std::vector<Vec2> points, double thickness) {
  ObstacleConfig o;
  o.kind = ObstacleKind::wall;
  o.points = std::move(points);
  o.thickness_m = thickness;
  return o;
}

std::string keys(const ConfigErrors& errors) {
  std::string text;
  for (const ConfigError& e : errors) text += e.key + ": " + e.message + "\n";
  return text;
}

TEST(WorldConfig, AValidWorldHasNoProblems) {
  WorldConfig c;
  c.bounds = Bounds{Vec2(-5, -5), Vec2(30, 20)};
  c.obstacles.push_back({});
  c.obstacles.push_back(polygon({{8, 0}, {10, 0}, {10, 3}, {8, 3}}));
  c.obstacles.push_back(polygon({{8, 3}, {8, 0}, {10, 0}, {10, 3}}));  // clockwise too
  c.obstacles.push_back(wall({{12, -2}, {12, 4}, {16, 4}}, 0.1));
  EXPECT_TRUE(validate(c).empty()) << keys(validate(c));
}

TEST(WorldConfig, PolygonProblemsNameTheVertex) {
  WorldConfig c;
  c.obstacles.push_back({});
  c.obstacles.push_back({});
  c.obstacles.push_back({});
  c.obstacles.push_back(polygon({{0, 0}, {1, 0}, {std::numeric_limits<double>::quiet_NaN(), 1}}));
  ConfigErrors e = validate(c);
  ASSERT_EQ(e.size(), 1u) << keys(e);
  EXPECT_EQ(e[0].key, "obstacles[3].polygon[2]");

  c.obstacles[3] = polygon({{0, 0}, {2, 2}, {2, 0}, {0, 2}});  // a bow tie
  e = validate(c);
  ASSERT_EQ(e.size(), 1u) << keys(e);
  EXPECT_EQ(e[0].key, "obstacles[3].polygon[2]");
  EXPECT_NE(e[0].message.find("simple"), std::string::npos);

  c.obstacles[3] = polygon({{0, 0}, {1, 1}, {2, 2}});  // collinear: zero area / folding
  e = validate(c);
  ASSERT_FALSE(e.empty());
  EXPECT_EQ(e[0].key.rfind("obstacles[3].polygon", 0), 0u) << keys(e);

  c.obstacles[3] = polygon({{0, 0}, {1, 0}});
  e = validate(c);
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].key, "obstacles[3].polygon");
  EXPECT_NE(e[0].message.find("at least 3"), std::string::npos);

  c.obstacles[3] = polygon({{0, 0}, {1, 0}, {1, 0}, {0, 1}});
  e = validate(c);
  ASSERT_EQ(e.size(), 1u) << keys(e);
  EXPECT_EQ(e[0].key, "obstacles[3].polygon[2]");

  // Touching itself at a vertex of a non-adjacent edge is not simple either.
  c.obstacles[3] = polygon({{0, 0}, {4, 0}, {4, 4}, {2, 0}, {0, 4}});
  EXPECT_FALSE(validate(c).empty());
}

TEST(WorldConfig, WallDiscAndBoundsProblems) {
  WorldConfig c;
  c.bounds = Bounds{Vec2(1, 0), Vec2(0, 5)};
  c.obstacles.push_back(wall({{0, 0}, {0, 0}, {1, 0}}, 0.0));
  ObstacleConfig disc;
  disc.radius_m = -1.0;
  c.obstacles.push_back(disc);
  c.obstacles.push_back(wall({{0, 0}}, 0.1));
  const ConfigErrors e = validate(c);
  ASSERT_EQ(e.size(), 5u) << keys(e);
  EXPECT_EQ(e[0].key, "bounds");
  EXPECT_EQ(e[1].key, "obstacles[0].wall[1]");
  EXPECT_NE(e[1].message.find("zero-length"), std::string::npos);
  EXPECT_EQ(e[2].key, "obstacles[0].thickness");
  EXPECT_EQ(e[3].key, "obstacles[1].radius");
  EXPECT_EQ(e[4].key, "obstacles[2].wall");
}

TEST(WorldConfig, WorldRefusesAnInvalidConfigListingTheKeys) {
  WorldConfig c;
  c.obstacles.push_back(polygon({{0, 0}, {2, 2}, {2, 0}, {0, 2}}));
  try {
    World w(c);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("obstacles[0].polygon[2]"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace fleetform::world
