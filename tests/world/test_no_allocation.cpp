// No heap allocation in the per-tick queries: counts global operator new calls around warm scans,
// distance queries and ray casts (the BodyIndex rebuilt as every tick does).
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

#include "fleetform/world/lidar.hpp"
#include "world_test_helpers.hpp"

// AddressSanitizer has its own operator new/delete; replacing them there mixes allocators.
#if defined(__SANITIZE_ADDRESS__)
#define FLEETFORM_COUNT_ALLOCATIONS 0
#else
#define FLEETFORM_COUNT_ALLOCATIONS 1
#endif

namespace {
std::atomic<long> g_allocations{0};
}

#if FLEETFORM_COUNT_ALLOCATIONS
void* operator new(std::size_t size) {
  ++g_allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) {
  return operator new(size);
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}
#endif

namespace fleetform::world {
namespace {

TEST(WorldHotPath, WarmQueriesAndScansDoNotAllocate) {
  if (!FLEETFORM_COUNT_ALLOCATIONS) GTEST_SKIP() << "allocation counting is off under ASan";
  Rng rng(4);
  WorldConfig c = testing::random_world(rng, 60, 30.0);
  c.bounds = Bounds{Vec2(-2, -2), Vec2(32, 32)};
  OccupancyGrid g;
  g.width = g.height = 20;
  g.resolution_m = 0.5;
  g.cells.assign(400, kCellFree);
  g.cells[210] = kCellOccupied;
  const World world(c, GridMap(g));
  std::vector<Vec2> centres;
  std::vector<double> radii;
  for (int i = 0; i < 50; ++i) {
    centres.emplace_back(rng.uniform(0, 30), rng.uniform(0, 30));
    radii.push_back(0.5);
  }
  BodyIndex bodies(4.0);
  bodies.reserve(centres.size());
  LidarConfig lidar;
  lidar.beams = 90;
  std::vector<double> ranges(lidar.beams);
  FanScratch scratch;
  double sum = 0.0;
  auto tick = [&] {
    bodies.build(centres, radii);
    for (std::size_t i = 0; i < centres.size(); ++i) {
      scan(world, bodies, Vec3(centres[i].x(), centres[i].y(), 0.3), static_cast<int>(i), lidar,
           rng, ranges, scratch);
      sum += ranges[0] + world.nearest(centres[i]).signed_distance_m +
             world.raycast(centres[i], Vec2(0.6, 0.8), 8.0) +
             bodies.raycast(centres[i], Vec2(0.6, 0.8), 8.0, static_cast<int>(i));
    }
  };
  tick();  // warm: the scratch grows to the world's and the fleet's size
  const long before = g_allocations.load();
  for (int k = 0; k < 3; ++k) tick();
  EXPECT_EQ(g_allocations.load() - before, 0);
  EXPECT_FALSE(std::isnan(sum));  // the results are used (and kNoHit is +infinity)
}

}  // namespace
}  // namespace fleetform::world
