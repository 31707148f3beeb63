// Reading map_server maps: PGM and PNG images written here, YAML keys, semantics and errors.
#include <gtest/gtest.h>
#include <png.h>

#include <cmath>
#include <cstring>
#include <fstream>

#include "fleetform/world/grid_map.hpp"
#include "fleetform/world/occupancy_grid.hpp"
#include "test_files.hpp"

namespace fleetform::world {
namespace {

namespace fs = std::filesystem;

// A 3 x 2 image, row 0 at the top: values chosen around the default thresholds.
//   p = (255 - v)/255:  v = 0 -> 1.0 (occupied), 254 -> 0.004 (free), 200 -> 0.216 (unknown),
//   100 -> 0.608 (unknown), 80 -> 0.686 (occupied), 210 -> 0.176 (free)
const std::vector<std::uint8_t> kPixels = {0, 254, 200, 100, 80, 210};

void write_pgm(const fs::path& path, int w, int h, const std::vector<std::uint8_t>& pixels) {
  std::ofstream out(path, std::ios::binary);
  out << "P5\n# written by the test\n" << w << " " << h << "\n255\n";
  out.write(reinterpret_cast<const char*>(pixels.data()),
            static_cast<std::streamsize>(pixels.size()));
}

void write_png(const fs::path& path, int w, int h, const std::vector<std::uint8_t>& pixels,
               bool alpha = false) {
  png_image image;
  std::memset(&image, 0, sizeof image);
  image.version = PNG_IMAGE_VERSION;
  image.width = static_cast<png_uint_32>(w);
  image.height = static_cast<png_uint_32>(h);
  image.format = alpha ? PNG_FORMAT_GA : PNG_FORMAT_GRAY;
  ASSERT_TRUE(png_image_write_to_file(&image, path.c_str(), 0, pixels.data(), 0, nullptr))
      << image.message;
}

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

std::string error_of(const fs::path& yaml) {
  try {
    load_map(yaml);
  } catch (const MapError& e) {
    return e.what();
  }
  return "no error";
}

TEST(MapFiles, PgmTrinaryWithDefaultThresholdsAndRowOrder) {
  const fs::path dir = fleetform::testing::fresh_dir("world/map_pgm");
  fs::create_directories(dir / "maps" / "images");
  write_pgm(dir / "maps" / "images" / "m.pgm", 3, 2, kPixels);
  write_text(dir / "maps" / "m.yaml",
             "image: images/m.pgm\nresolution: 0.5\norigin: [1.0, 2.0, 0.0]\n");
  const OccupancyGrid g = load_map(dir / "maps" / "m.yaml");
  ASSERT_EQ(g.width, 3);
  ASSERT_EQ(g.height, 2);
  EXPECT_EQ(g.resolution_m, 0.5);
  // Image row 0 (0, 254, 200) is the top row of the map, grid row 1.
  EXPECT_EQ(g.at(0, 1), kCellOccupied);
  EXPECT_EQ(g.at(1, 1), kCellFree);
  EXPECT_EQ(g.at(2, 1), kCellUnknown);
  EXPECT_EQ(g.at(0, 0), kCellUnknown);
  EXPECT_EQ(g.at(1, 0), kCellOccupied);
  EXPECT_EQ(g.at(2, 0), kCellFree);
  // The origin is the lower-left corner of the lower-left pixel.
  const GridMap m(g);
  EXPECT_TRUE(m.contains(Vec2(1.6, 2.1)));   // col 1, row 0
  EXPECT_TRUE(m.contains(Vec2(1.1, 2.9)));   // col 0, row 1
  EXPECT_FALSE(m.contains(Vec2(1.1, 2.4)));  // col 0, row 0: unknown, free by default
  EXPECT_FALSE(m.contains(Vec2(0.9, 2.9)));  // left of the map
}

TEST(MapFiles, PngNegateAndThresholdsGiveTheSameCellsAsMapServer) {
  const fs::path dir = fleetform::testing::fresh_dir("world/map_png");
  write_png(dir / "m.png", 3, 2, kPixels);
  write_text(dir / "m.yaml",
             "image: m.png\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: 1\noccupied_thresh: 0.7\n"
             "free_thresh: 0.3\nmode: trinary\n");
  const OccupancyGrid g = load_map(dir / "m.yaml");
  // With negate p = v / 255: 0 -> 0 free, 254 -> 0.996 occupied, 200 -> 0.784 occupied,
  // 100 -> 0.392 unknown, 80 -> 0.314 unknown, 210 -> 0.824 occupied.
  EXPECT_EQ(g.at(0, 1), kCellFree);
  EXPECT_EQ(g.at(1, 1), kCellOccupied);
  EXPECT_EQ(g.at(2, 1), kCellOccupied);
  EXPECT_EQ(g.at(0, 0), kCellUnknown);
  EXPECT_EQ(g.at(1, 0), kCellUnknown);
  EXPECT_EQ(g.at(2, 0), kCellOccupied);
}

TEST(MapFiles, ThresholdsAreStrict) {
  // p = (255 - v)/255 exactly at the thresholds stays unknown: v = 51 -> p = 0.8, v = 204 -> 0.2.
  const fs::path dir = fleetform::testing::fresh_dir("world/map_strict");
  write_pgm(dir / "m.pgm", 2, 1, {51, 204});
  write_text(
      dir / "m.yaml",
      "image: m.pgm\nresolution: 1\norigin: [0, 0, 0]\noccupied_thresh: 0.8\nfree_thresh: 0.2\n");
  const OccupancyGrid g = load_map(dir / "m.yaml");
  EXPECT_EQ(g.at(0, 0), kCellUnknown);
  EXPECT_EQ(g.at(1, 0), kCellUnknown);
}

TEST(MapFiles, ScaleModeAndAlpha) {
  const fs::path dir = fleetform::testing::fresh_dir("world/map_scale");
  // Gray + alpha pixels: (100, opaque) -> p 0.608 in between; (100, half) -> unknown.
  write_png(dir / "m.png", 2, 1, {100, 255, 100, 128}, true);
  write_text(dir / "m.yaml", "image: m.png\nresolution: 1\norigin: [0, 0, 0]\nmode: scale\n");
  const OccupancyGrid g = load_map(dir / "m.yaml");
  const double p = (255.0 - 100.0) / 255.0;
  EXPECT_EQ(g.at(0, 0),
            static_cast<std::int8_t>(1 + std::lround(98.0 * (p - 0.196) / (0.65 - 0.196))));
  EXPECT_EQ(g.at(1, 0), kCellUnknown);
  EXPECT_FALSE(GridMap(g).solid(0, 0));
  EXPECT_TRUE(GridMap(g, false, 1).solid(0, 0));
}

TEST(MapFiles, OriginWithYawRotatesTheMapAboutItsLowerLeftCorner) {
  const fs::path dir = fleetform::testing::fresh_dir("world/map_yaw");
  // 2 x 1 image: the right pixel occupied.
  write_pgm(dir / "m.pgm", 2, 1, {255, 0});
  write_text(dir / "m.yaml", "image: m.pgm\nresolution: 1.0\norigin: [5, 5, 1.5707963267948966]\n");
  const GridMap m(load_map(dir / "m.yaml"));
  // Yaw 90 degrees: the map's +x is the world's +y, so cell (1, 0) covers x in [4, 5], y in [6, 7].
  EXPECT_TRUE(m.contains(Vec2(4.5, 6.5)));
  EXPECT_FALSE(m.contains(Vec2(4.5, 5.5)));
  EXPECT_FALSE(m.contains(Vec2(6.5, 5.5)));
  EXPECT_NEAR(m.raycast(Vec2(4.5, 0.0), Vec2(0, 1), 10.0), 6.0, 1e-12);
}

TEST(MapFiles, ErrorsNameTheFileAndLine) {
  const fs::path dir = fleetform::testing::fresh_dir("world/map_errors");
  write_pgm(dir / "ok.pgm", 3, 2, kPixels);
  const auto check = [&](const std::string& yaml, const std::string& expected) {
    write_text(dir / "m.yaml", yaml);
    const std::string e = error_of(dir / "m.yaml");
    EXPECT_NE(e.find(expected), std::string::npos) << "got: " << e;
    EXPECT_NE(e.find("m.yaml"), std::string::npos) << e;
  };
  check("image: ok.pgm\nresolution: 1\n", "origin: missing");
  check("image: ok.pgm\nresolution: 1\norigin: [0, 0]\n",
        "m.yaml:3:9: origin: expected [x, y, yaw]");
  check("image: ok.pgm\nresolution: -1\norigin: [0, 0, 0]\n",
        "m.yaml:2:13: resolution: must be > 0");
  check("image: ok.pgm\nresolution: 1\norigin: [0, 0, 0]\nmode: raw\n", "m.yaml:4:7: mode: `raw`");
  check("image: ok.pgm\nresolution: 1\norigin: [0, 0, 0]\nmode: fancy\n",
        "'trinary', 'scale' or 'raw'");
  check("image: ok.pgm\nresolution: 1\norigin: [0, 0, 0]\nnegat: 1\n",
        "m.yaml:4:1: negat: unknown key (did you mean `negate`?)");
  check("image: ok.pgm\nresolution: 1\norigin: [0, 0, x]\n",
        "m.yaml:3:16: origin[2]: expected a finite number");
  check("image: ok.pgm\nresolution: 1\norigin: [0, 0, 0]\nfree_thresh: 0.9\n",
        "free_thresh: must be <= occupied_thresh");
  check("image: ok.pgm\nresolution: [1\n", "m.yaml:");
  EXPECT_NE(error_of(dir / "absent.yaml").find("absent.yaml: cannot open"), std::string::npos);

  // Image problems name the image file.
  write_text(dir / "m.yaml", "image: nothing.pgm\nresolution: 1\norigin: [0, 0, 0]\n");
  EXPECT_NE(error_of(dir / "m.yaml").find("nothing.pgm: cannot open"), std::string::npos);
  write_text(dir / "bad.pgm", "P5\n3 2\n255\n\x01");  // truncated pixel data
  write_text(dir / "m.yaml", "image: bad.pgm\nresolution: 1\norigin: [0, 0, 0]\n");
  EXPECT_NE(error_of(dir / "m.yaml").find("bad.pgm: not a valid PGM/PPM/PAM image"),
            std::string::npos)
      << error_of(dir / "m.yaml");
  write_text(dir / "bad.png", "\x89PNG\r\n\x1a\nnot really");
  write_text(dir / "m.yaml", "image: bad.png\nresolution: 1\norigin: [0, 0, 0]\n");
  EXPECT_NE(error_of(dir / "m.yaml").find("bad.png: not a valid PNG image"), std::string::npos)
      << error_of(dir / "m.yaml");
  write_text(dir / "text.jpg", "GIF89a....");
  write_text(dir / "m.yaml", "image: text.jpg\nresolution: 1\norigin: [0, 0, 0]\n");
  EXPECT_NE(error_of(dir / "m.yaml").find("text.jpg: the map image is neither"), std::string::npos);
}

TEST(MapFiles, TheOfficeMapOfTheProjectLoads) {
  const OccupancyGrid g =
      load_map(fs::path(FLEETFORM_SOURCE_DIR) / "scenarios" / "maps" / "office.yaml");
  EXPECT_EQ(g.resolution_m, 0.05);
  EXPECT_NEAR(g.width * g.resolution_m, 20.0, 1.0);
  EXPECT_NEAR(g.height * g.resolution_m, 12.0, 1.0);
  const GridMap m(g);
  // The outer walls are solid, the corridor is free.
  EXPECT_TRUE(m.contains(Vec2(0.02, 6.0)));
  EXPECT_FALSE(m.contains(Vec2(10.0, 6.0)));
}

}  // namespace
}  // namespace fleetform::world
