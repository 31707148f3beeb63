// Cost of one formation tick (grid rebuild + desired velocity of every follower) versus fleet
// size: many 8-follower squads on a square lattice, each squad on its own polygon. The point is
// linear scaling: ns per follower per tick should stay flat from 10 to 10,000 followers.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "fleetform/common/rng.hpp"
#include "fleetform/formation/fields.hpp"
#include "fleetform/formation/metrics.hpp"

namespace ff = fleetform;
namespace fm = fleetform::formation;

namespace {

struct Fleet {
  fm::FormationConfig config;
  std::vector<ff::Vec2> points, axles;
  std::vector<double> radii;
  std::vector<std::uint8_t> repulsive;
  std::vector<int> squad_of;          // robot id -> squad
  std::vector<int> leader;            // squad -> leader id
  std::vector<std::vector<int>> ids;  // squad -> follower ids
  std::vector<ff::Vec2> out;
  fm::NeighborGrid grid;
};

Fleet make_fleet(int followers) {
  Fleet f;
  const int per_squad = std::min(followers, 8);
  const int squads = (followers + per_squad - 1) / per_squad;
  const int side = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(squads))));
  const double rho = fm::target_radius(f.config.spacing, per_squad);
  const double pitch = 2.0 * rho + 3.0;  // squads close enough to see each other's edges
  ff::Rng rng(1);
  int remaining = followers;
  for (int s = 0; s < squads; ++s) {
    const ff::Vec2 c((s % side) * pitch, (s / side) * pitch);
    f.leader.push_back(static_cast<int>(f.points.size()));
    f.points.push_back(c);
    f.axles.push_back(c - ff::Vec2(0.8, 0.0));
    f.radii.push_back(0.55);
    f.repulsive.push_back(0);
    f.squad_of.push_back(s);
    f.ids.emplace_back();
    const int n = std::min(per_squad, remaining);
    remaining -= n;
    for (int k = 0; k < n; ++k) {
      // Near (not on) the polygon, so every term is exercised.
      const ff::Vec2 p = fm::slot_position(c, rho, 0.1 * s, per_squad, k) +
                         ff::Vec2(rng.uniform(-0.2, 0.2), rng.uniform(-0.2, 0.2));
      const double heading = rng.uniform(-ff::kPi, ff::kPi);
      f.ids.back().push_back(static_cast<int>(f.points.size()));
      f.points.push_back(p);
      f.axles.push_back(p - 0.8 * ff::Vec2(std::cos(heading), std::sin(heading)));
      f.radii.push_back(0.55);
      f.repulsive.push_back(1);
      f.squad_of.push_back(s);
    }
  }
  f.out.resize(8);
  f.grid.set_cell_size(f.config.sensing_range);
  f.grid.reserve(f.points.size());
  return f;
}

void BM_FormationTick(benchmark::State& state) {
  const int followers = static_cast<int>(state.range(0));
  Fleet f = make_fleet(followers);
  fm::FieldContext ctx;
  ctx.config = &f.config;
  ctx.control_points = f.points;
  ctx.axles = f.axles;
  ctx.body_radii_m = f.radii;
  ctx.pair_repulsive = f.repulsive;
  ctx.grid = &f.grid;
  for (auto _ : state) {
    f.grid.build(f.points);
    for (std::size_t s = 0; s < f.ids.size(); ++s) {
      const auto& ids = f.ids[s];
      ctx.group_size = static_cast<int>(ids.size());
      ctx.target_radius_m = fm::target_radius(f.config.spacing, ctx.group_size);
      ctx.centre = f.points[static_cast<std::size_t>(f.leader[s])];
      ctx.centre_velocity = ff::Vec2(0.3, 0.0);
      fm::desired_point_velocities(ctx, ids, {}, {}, std::span<ff::Vec2>(f.out.data(), ids.size()));
      benchmark::DoNotOptimize(f.out.data());
    }
  }
  // kIsIterationInvariantRate | kInvert gives seconds per (follower * iteration); scaled to ns.
  state.counters["ns_per_follower"] = benchmark::Counter(
      static_cast<double>(followers) * 1e-9,
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_FormationTick)->Arg(10)->Arg(100)->Arg(1000)->Arg(10000);

void BM_FormationMetricsTick(benchmark::State& state) {
  const int followers = static_cast<int>(state.range(0));
  Fleet f = make_fleet(followers);
  std::vector<fm::FormationTracker> trackers;
  for (const auto& ids : f.ids) {
    trackers.emplace_back(fm::target_radius(f.config.spacing, static_cast<int>(ids.size())),
                          f.config.spacing);
  }
  fm::ContactMonitor contacts(f.points.size(), 0.55);
  std::vector<ff::Vec2> squad(8);
  double t = 0.0;
  for (auto _ : state) {
    for (std::size_t s = 0; s < f.ids.size(); ++s) {
      for (std::size_t k = 0; k < f.ids[s].size(); ++k) {
        squad[k] = f.points[static_cast<std::size_t>(f.ids[s][k])];
      }
      trackers[s].add(t, std::span<const ff::Vec2>(squad.data(), f.ids[s].size()),
                      f.points[static_cast<std::size_t>(f.leader[s])]);
    }
    benchmark::DoNotOptimize(contacts.add(f.axles, f.radii));
    t += 0.05;
  }
  state.counters["ns_per_follower"] = benchmark::Counter(
      static_cast<double>(followers) * 1e-9,
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_FormationMetricsTick)->Arg(10)->Arg(100)->Arg(1000)->Arg(10000);

// One big ring of n followers: the metrics' O(n log n) angular sort.
void BM_FormationMeasureOneRing(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const double rho = fm::target_radius(2.0, n);
  std::vector<ff::Vec2> pts;
  for (int k = 0; k < n; ++k) pts.push_back(fm::slot_position(ff::Vec2::Zero(), rho, 0.0, n, k));
  fm::FormationMeasure m(rho, 2.0);
  for (auto _ : state) benchmark::DoNotOptimize(m.measure(pts, ff::Vec2::Zero()));
  state.counters["ns_per_follower"] = benchmark::Counter(
      static_cast<double>(n) * 1e-9,
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_FormationMeasureOneRing)->Arg(10)->Arg(1000)->Arg(10000);

}  // namespace
