// Cost of the world queries at fleet scale: 1,000 robots, each with a 64-beam lidar (range 8 m,
// 360 deg), in a 100 m x 100 m world of 500 obstacles (discs, concave polygons, walls) inside an
// outer wall. BM_ScanAll: one scan of every robot, on one thread and over oneTBB (each robot its
// own noise stream, so the result is the same for any thread count); BM_NearestPerRobot: the
// signed distance and nearest point at every robot's position.
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <vector>

#include "fleetform/common/rng.hpp"
#include "fleetform/world/lidar.hpp"

namespace ff = fleetform;
namespace fw = fleetform::world;

namespace {

constexpr int kRobots = 1000;
constexpr int kObstacles = 500;
constexpr double kSide_m = 100.0;

fw::WorldConfig make_world() {
  ff::Rng rng(1);
  fw::WorldConfig c;
  c.bounds = fw::Bounds{ff::Vec2(0, 0), ff::Vec2(kSide_m, kSide_m)};
  for (int i = 0; i < kObstacles; ++i) {
    const ff::Vec2 centre(rng.uniform(2, kSide_m - 2), rng.uniform(2, kSide_m - 2));
    fw::ObstacleConfig o;
    if (i % 3 == 0) {
      o.center = centre;
      o.radius_m = rng.uniform(0.2, 1.0);
    } else if (i % 3 == 1) {
      o.kind = fw::ObstacleKind::polygon;
      const int n = 3 + i % 6;
      for (int k = 0; k < n; ++k) {
        const double a = 2.0 * ff::kPi * (k + rng.uniform(0.1, 0.9)) / n;
        o.points.push_back(centre + rng.uniform(0.3, 1.5) * ff::Vec2(std::cos(a), std::sin(a)));
      }
    } else {
      o.kind = fw::ObstacleKind::wall;
      o.thickness_m = 0.1;
      o.points = {centre, centre + ff::Vec2(rng.uniform(-3, 3), rng.uniform(-3, 3))};
      o.points.push_back(o.points.back() + ff::Vec2(rng.uniform(-3, 3), rng.uniform(-3, 3)));
    }
    c.obstacles.push_back(o);
  }
  return c;
}

struct Fleet {
  fw::World world{make_world()};
  fw::LidarConfig lidar;
  std::vector<ff::Vec3> poses;
  std::vector<ff::Vec2> centres;
  std::vector<double> radii;
  fw::BodyIndex bodies{4.0};  // cells of half the lidar range: few buckets per fan
  std::vector<ff::Rng> rngs;
  std::vector<double> ranges;

  Fleet() {
    lidar.beams = 64;
    lidar.fov_deg = 360.0;
    lidar.range_m = 8.0;
    lidar.range_noise_m = 0.01;
    ff::Rng rng(2);
    while (static_cast<int>(poses.size()) < kRobots) {
      const ff::Vec2 p(rng.uniform(1, kSide_m - 1), rng.uniform(1, kSide_m - 1));
      if (world.signed_distance(p) < 0.6) continue;  // a body of 0.5 m, clear of obstacles
      poses.emplace_back(p.x(), p.y(), rng.uniform(-ff::kPi, ff::kPi));
      centres.push_back(p);
      radii.push_back(0.5);
    }
    bodies.reserve(kRobots);
    bodies.build(centres, radii);
    for (int i = 0; i < kRobots; ++i) rngs.emplace_back(ff::Rng::derive_seed(3, i));
    ranges.resize(static_cast<std::size_t>(kRobots) * lidar.beams);
  }

  void scan_robot(int i) {
    fw::scan(world, bodies, poses[i], i, lidar, rngs[i],
             std::span<double>(ranges.data() + static_cast<std::size_t>(i) * lidar.beams,
                               static_cast<std::size_t>(lidar.beams)));
  }
};

Fleet& fleet() {
  static Fleet f;
  return f;
}

void BM_ScanAll(benchmark::State& state) {
  Fleet& f = fleet();
  const int threads = static_cast<int>(state.range(0));
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  for (auto _ : state) {
    f.bodies.build(f.centres, f.radii);  // the bodies move every tick
    if (threads == 1) {
      for (int i = 0; i < kRobots; ++i) f.scan_robot(i);
    } else {
      tbb::parallel_for(0, kRobots, [&f](int i) { f.scan_robot(i); });
    }
    benchmark::DoNotOptimize(f.ranges.data());
  }
  state.counters["beams"] = kRobots * f.lidar.beams;
  state.counters["ns_per_beam"] = benchmark::Counter(
      static_cast<double>(kRobots) * f.lidar.beams,
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_ScanAll)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_NearestPerRobot(benchmark::State& state) {
  Fleet& f = fleet();
  double sum = 0.0;
  for (auto _ : state) {
    for (int i = 0; i < kRobots; ++i) sum += f.world.nearest(f.centres[i]).signed_distance_m;
  }
  benchmark::DoNotOptimize(sum);
  state.counters["ns_per_robot"] = benchmark::Counter(
      kRobots, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_NearestPerRobot)->Unit(benchmark::kMicrosecond);

void BM_RaycastOne(benchmark::State& state) {
  Fleet& f = fleet();
  int i = 0;
  double sum = 0.0;
  for (auto _ : state) {
    const double a = 0.37 * i;
    sum += f.world.raycast(f.centres[i % kRobots], ff::Vec2(std::cos(a), std::sin(a)), 8.0);
    ++i;
  }
  benchmark::DoNotOptimize(sum);
}
BENCHMARK(BM_RaycastOne);

}  // namespace
