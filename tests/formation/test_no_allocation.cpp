// docs/design.md §1.3: no heap allocation in the per-tick hot path. Counts global operator new
// calls around a warm tick (grid rebuild, group field, metrics).
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

#include "allocation_counter.hpp"
#include "fleetform/common/rng.hpp"
#include "fleetform/formation/communication.hpp"
#include "fleetform/formation/fields.hpp"
#include "fleetform/formation/metrics.hpp"
#include "formation_test_world.hpp"

namespace fleetform::formation {
namespace {

TEST(FormationHotPath, WarmTickDoesNotAllocate) {
  if (!FLEETFORM_COUNT_ALLOCATIONS) GTEST_SKIP() << "allocation counting is off under ASan";
  Rng rng(3);
  testing::TestWorld w(Vec2(0.0, 0.0), 0.55);
  w.config.sensing_noise = 0.01;
  const int n = 200;
  for (int k = 0; k < n; ++k) {
    const Vec2 p(rng.uniform(-15, 15), rng.uniform(-15, 15));
    w.add_follower(p, p - Vec2(0.8, 0.0), 0.55);
  }
  w.obstacles.push_back({Vec2(2.0, 2.0), 1.0});
  std::vector<int> ids;
  for (int id = 1; id <= n; ++id) ids.push_back(id);
  std::vector<Vec2> out(ids.size());
  FormationTracker tracker(target_radius(2.0, n), 2.0);
  ContactMonitor contacts(w.points.size(), 0.55);
  Rng noise(5);
  auto tick = [&](double t) {
    FieldContext ctx = w.context();  // rebuilds the grid
    desired_point_velocities(ctx, ids, {}, {}, out, &noise);
    for (std::size_t k = 0; k < out.size(); ++k) w.points[k + 1] += 0.01 * out[k];
    tracker.add(t, std::span<const Vec2>(w.points.data() + 1, ids.size()), w.points[0]);
    contacts.add(w.axles, w.radii);
  };
  tick(0.0);  // warm-up: containers reach their capacity
  tick(0.01);
  const long before = g_allocations.load();
  for (int s = 2; s < 12; ++s) tick(0.01 * s);
  EXPECT_EQ(g_allocations.load() - before, 0);
  EXPECT_GT(contacts.last().min_distance_m, 0.0);
}

TEST(FormationHotPath, BroadcastChannelDoesNotAllocatePerTick) {
  if (!FLEETFORM_COUNT_ALLOCATIONS) GTEST_SKIP() << "allocation counting is off under ASan";
  // Every control tick (rate 0) with 0.5 s of latency: 51 messages in flight at once.
  CommunicationConfig c;
  c.latency = 0.5;
  c.loss = 0.2;
  BroadcastChannel channel(c, 7, 0.01);
  const std::size_t slots = channel.capacity();
  const long before = g_allocations.load();
  double sum = 0.0;
  for (int k = 0; k < 2000; ++k) {
    const double t = 0.01 * k;
    channel.offer(t, Vec2(t, 0.0), Vec2(1.0, 0.0));
    sum += channel.belief(t).point.x();
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
  EXPECT_EQ(channel.capacity(), slots);  // sized at construction, never grown
  EXPECT_GT(sum, 0.0);
}

}  // namespace
}  // namespace fleetform::formation
