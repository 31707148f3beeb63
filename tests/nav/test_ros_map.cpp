// The ROS map writer: a round trip through the world's map_server reader, the image bytes, and
// write errors that name the file.
#include <gtest/gtest.h>

#include "fleetform/io/files.hpp"
#include "fleetform/nav/ros_map_writer.hpp"
#include "fleetform/world/occupancy_grid.hpp"
#include "test_files.hpp"

namespace fleetform::nav {
namespace {

world::OccupancyGrid sample_grid() {
  world::OccupancyGrid g;
  g.width = 5;
  g.height = 3;
  g.resolution_m = 0.05;
  g.origin = Vec3(-12.35, 0.1, 0.25);
  // Row 0 (bottom) first: every class of value map_saver distinguishes.
  g.cells = {0,  100, -1,  25,  26,  //
             64, 65,  99,  0,   0,   //
             -1, -1,  100, 100, 0};
  return g;
}

TEST(RosMapWriter, RoundTripsThroughTheMapServerReader) {
  const auto dir = testing::fresh_dir("nav_ros_map");
  const world::OccupancyGrid g = sample_grid();
  write_ros_map(dir / "map.yaml", g);
  ASSERT_TRUE(std::filesystem::exists(dir / "map.pgm"));
  const world::OccupancyGrid back = world::load_map(dir / "map.yaml");
  EXPECT_EQ(back.width, g.width);
  EXPECT_EQ(back.height, g.height);
  EXPECT_EQ(back.resolution_m, g.resolution_m);
  EXPECT_EQ(back.origin, g.origin);
  const std::vector<std::int8_t> expected = {0,  100, -1,  0,   -1,  //
                                             -1, 100, 100, 0,   0,   //
                                             -1, -1,  100, 100, 0};
  EXPECT_EQ(back.cells, expected);
  // Trinary cells come back exactly.
  world::OccupancyGrid trinary = back;
  write_ros_map(dir / "again.yaml", trinary);
  EXPECT_EQ(world::load_map(dir / "again.yaml").cells, trinary.cells);
}

TEST(RosMapWriter, WritesMapSaversFilesTopRowFirst) {
  const auto dir = testing::fresh_dir("nav_ros_map_bytes");
  world::OccupancyGrid g;
  g.width = 2;
  g.height = 2;
  g.resolution_m = 0.1;
  g.cells = {0, 100, -1, 0};  // bottom row: free, occupied; top row: unknown, free
  write_ros_map(dir / "room map.yaml", g);
  const std::string pgm = testing::read_file(dir / "room map.pgm");
  const std::string header = "P5\n# CREATOR: fleetform 0.100 m/pix\n2 2\n255\n";
  ASSERT_EQ(pgm.size(), header.size() + 4);
  EXPECT_EQ(pgm.substr(0, header.size()), header);
  EXPECT_EQ(static_cast<unsigned char>(pgm[header.size() + 0]), 205);
  EXPECT_EQ(static_cast<unsigned char>(pgm[header.size() + 1]), 254);
  EXPECT_EQ(static_cast<unsigned char>(pgm[header.size() + 2]), 254);
  EXPECT_EQ(static_cast<unsigned char>(pgm[header.size() + 3]), 0);
  EXPECT_EQ(testing::read_file(dir / "room map.yaml"),
            "image: \"room map.pgm\"\nmode: trinary\nresolution: 0.1\norigin: [0, 0, 0]\n"
            "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
  EXPECT_EQ(world::load_map(dir / "room map.yaml").cells, g.cells);
}

TEST(RosMapWriter, AWriteFailureNamesTheFile) {
  const auto dir = testing::fresh_dir("nav_ros_map_error");
  const auto yaml = dir / "missing" / "map.yaml";
  try {
    write_ros_map(yaml, sample_grid());
    FAIL() << "expected io::WriteError";
  } catch (const io::WriteError& e) {
    EXPECT_EQ(e.path(), dir / "missing" / "map.pgm");
    EXPECT_NE(std::string(e.what()).find("map.pgm"), std::string::npos) << e.what();
  }
}

TEST(RosMapWriter, RefusesABadGrid) {
  const auto dir = testing::fresh_dir("nav_ros_map_bad");
  world::OccupancyGrid g = sample_grid();
  g.cells.pop_back();
  EXPECT_THROW(write_ros_map(dir / "map.yaml", g), std::invalid_argument);
  g = sample_grid();
  g.resolution_m = 0.0;
  EXPECT_THROW(write_ros_map(dir / "map.yaml", g), std::invalid_argument);
  EXPECT_THROW(write_ros_map(dir / "map.pgm", sample_grid()), std::invalid_argument);
  EXPECT_FALSE(std::filesystem::exists(dir / "map.yaml"));
  EXPECT_FALSE(std::filesystem::exists(dir / "map.pgm"));
}

}  // namespace
}  // namespace fleetform::nav
