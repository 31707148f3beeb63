// The fans at every SIMD level (the arcs of all gathered primitives computed at once with SSE2,
// AVX2 or AVX-512F vectors) against the scalar fan (the arcs one primitive at a time): the same
// ranges bit for bit, on random worlds and fleets of many seeds, including fans that start
// inside an obstacle or a body and fans whose first beam is at any angle (not wrapped).
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "fleetform/common/simd.hpp"
#include "fleetform/world/bodies.hpp"
#include "world_test_helpers.hpp"

namespace fleetform::world {
namespace {

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

std::vector<SimdLevel> vector_levels() {
  std::vector<SimdLevel> levels = supported_simd_levels();
  levels.erase(levels.begin());  // scalar
  return levels;
}

TEST(FanSimd, EveryLevelTheMachineHasIsTested) {
  const std::vector<SimdLevel> levels = vector_levels();
  ASSERT_FALSE(levels.empty());
  EXPECT_EQ(levels.front(), SimdLevel::sse2);  // x86-64's baseline
}

TEST(FanSimd, WorldAndBodyFansEqualTheScalarFanBitForBit) {
  int hits = 0, compared = 0;
  for (std::uint64_t seed = 1; seed <= 30; ++seed) {
    Rng rng(500 + seed);
    WorldConfig c = testing::random_world(rng, 90, 30.0);
    if (seed % 3 != 0) c.bounds = Bounds{Vec2(-2, -2), Vec2(32, 32)};
    const World world(c);
    std::vector<Vec2> centres;
    std::vector<double> radii;
    for (int i = 0; i < 120; ++i) {
      centres.emplace_back(rng.uniform(0, 30), rng.uniform(0, 30));
      radii.push_back(rng.uniform(0.1, 0.6));
    }
    BodyIndex bodies(rng.uniform(0.8, 6.0));
    bodies.build(centres, radii);
    FanScratch scratch;
    for (int trial = 0; trial < 20; ++trial) {
      const int own = static_cast<int>(rng.uniform() * 120);
      const RayFan fan = testing::random_fan(rng, centres[static_cast<std::size_t>(own)]);
      prepare_directions(fan, scratch);
      const std::vector<Vec2> directions = scratch.directions;
      auto cast = [&](SimdLevel level) {
        std::vector<double> out(static_cast<std::size_t>(fan.beams));
        world.raycast_fan(fan, directions, scratch, out, level);
        bodies.raycast_fan(fan, directions, own, scratch, out, level);
        return out;
      };
      const std::vector<double> scalar = cast(SimdLevel::scalar);
      for (const SimdLevel level : vector_levels()) {
        ASSERT_TRUE(same_bits(cast(level), scalar))
            << "seed " << seed << " trial " << trial << " at " << to_string(level);
        ++compared;
      }
      for (double r : scalar) hits += r < fan.max_range_m;
    }
  }
  EXPECT_GT(compared, 30 * 20);
  EXPECT_GT(hits, 10000);  // the fans see things
}

TEST(FanSimd, FansFromInsideReadZeroAtEveryLevel) {
  WorldConfig c;
  c.obstacles = {testing::make_disc(Vec2(0, 0), 1.0),
                 testing::make_wall({Vec2(5, 0), Vec2(8, 0)}, 0.4),
                 testing::make_polygon({Vec2(10, -1), Vec2(12, -1), Vec2(11, 1)})};
  const World world(c);
  const std::vector<Vec2> centres{Vec2(20, 0), Vec2(20.3, 0.1)};
  const std::vector<double> radii{0.5, 0.5};
  BodyIndex bodies(1.5);
  bodies.build(centres, radii);
  FanScratch scratch;
  RayFan fan;
  fan.beams = 37;
  fan.first_angle_rad = -2.0;
  fan.increment_rad = 2.0 * kPi / 37;
  fan.max_range_m = 6.0;
  prepare_directions(fan, scratch);
  const std::vector<Vec2> directions = scratch.directions;
  // Inside the disc, the wall, the polygon (a vertex, an edge, the interior).
  for (const Vec2& o : {Vec2(0.3, -0.2), Vec2(6.0, 0.1), Vec2(11, 0), Vec2(10, -1), Vec2(11, -1)}) {
    fan.origin = o;
    for (const SimdLevel level : supported_simd_levels()) {
      std::vector<double> out(37, 1.0);
      world.raycast_fan(fan, directions, scratch, out, level);
      for (double r : out) ASSERT_EQ(r, 0.0) << o.transpose() << " " << to_string(level);
    }
  }
  // Body 0's lidar inside body 1 (not its own): every beam meets body 1 at 0.
  fan.origin = centres[0];
  for (const SimdLevel level : supported_simd_levels()) {
    std::vector<double> out(37, kNoHit);
    bodies.raycast_fan(fan, directions, 0, scratch, out, level);
    for (double r : out) ASSERT_EQ(r, 0.0) << to_string(level);
  }
}

}  // namespace
}  // namespace fleetform::world
