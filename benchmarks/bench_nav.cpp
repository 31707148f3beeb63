// Cost of the navigation calls an engine makes per tick or per re-plan: integrating one lidar scan
// into a 400 x 400 log-odds grid (64 and 360 beams, range 8 m, in a cluttered world), A* across a
// 400 x 400 grid (alone, and with the inflation a re-plan needs), the path check, and one dynamic
// window choice against a 360-beam scan.
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "fleetform/common/rng.hpp"
#include "fleetform/nav/dwa.hpp"
#include "fleetform/nav/grid_planner.hpp"
#include "fleetform/nav/log_odds_grid.hpp"
#include "fleetform/world/lidar.hpp"

namespace ff = fleetform;
namespace fn = fleetform::nav;
namespace fw = fleetform::world;

namespace {

constexpr int kCells = 400;  // 40 m at 0.1 m

// 150 discs in a 40 m x 40 m room.
fw::World make_world() {
  ff::Rng rng(1);
  fw::WorldConfig c;
  c.bounds = fw::Bounds{ff::Vec2(0, 0), ff::Vec2(40, 40)};
  for (int i = 0; i < 150; ++i) {
    fw::ObstacleConfig o;
    o.center = ff::Vec2(rng.uniform(1, 39), rng.uniform(1, 39));
    o.radius_m = rng.uniform(0.2, 0.8);
    c.obstacles.push_back(o);
  }
  return fw::World(c);
}

struct Scan {
  std::vector<double> angles, ranges;
};

Scan scan_at(const fw::World& world, const ff::Vec3& pose, int beams) {
  fw::LidarConfig lidar;
  lidar.beams = beams;
  Scan s{std::vector<double>(beams), std::vector<double>(beams)};
  for (int k = 0; k < beams; ++k) s.angles[k] = fw::beam_angle_rad(lidar, k);
  ff::Rng rng(2);
  fw::scan(world, fw::BodyIndex(), pose, -1, lidar, rng, s.ranges);
  return s;
}

fn::LogOddsConfig grid_config() {
  fn::LogOddsConfig c;
  c.width = c.height = kCells;
  return c;
}

void BM_IntegrateScan(benchmark::State& state) {
  const fw::World world = make_world();
  const ff::Vec3 pose(20.0, 20.0, 0.3);
  const Scan s = scan_at(world, pose, static_cast<int>(state.range(0)));
  fn::LogOddsGrid grid(grid_config());
  for (auto _ : state) {
    grid.integrate_scan(pose, s.angles, s.ranges, 8.0);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));  // beams
}
BENCHMARK(BM_IntegrateScan)->Arg(64)->Arg(360)->Unit(benchmark::kMicrosecond);

// The world rasterised at 0.1 m: about 2 % of the cells occupied.
fw::OccupancyGrid world_grid() {
  const fw::World world = make_world();
  fw::OccupancyGrid g;
  g.width = g.height = kCells;
  g.resolution_m = 0.1;
  g.cells.resize(static_cast<std::size_t>(kCells) * kCells);
  for (int row = 0; row < kCells; ++row) {
    for (int col = 0; col < kCells; ++col) {
      const bool hit = world.signed_distance(ff::Vec2(0.1 * col + 0.05, 0.1 * row + 0.05)) <= 0.05;
      g.cells[static_cast<std::size_t>(row) * kCells + col] =
          hit ? fw::kCellOccupied : fw::kCellUnknown;
    }
  }
  return g;
}

const ff::Vec2 kStart(1.0, 1.0), kGoal(39.0, 38.0);

void BM_AStar400(benchmark::State& state) {
  const fw::OccupancyGrid g = world_grid();
  fn::PlannerWorkspace ws;
  fn::Path path;
  fn::inflate(g, 0.3, ws);
  const std::vector<std::uint8_t> blocked(ws.blocked.begin(), ws.blocked.end());
  for (auto _ : state) {
    fn::astar(blocked, kCells, kCells, 0.1, {10, 10}, {390, 380}, ws, path);
    benchmark::DoNotOptimize(path.cost_m);
  }
  if (path.status != fn::PlanStatus::found) state.SkipWithError("no path");
  state.counters["path_cells"] = static_cast<double>(path.cells.size());
}
BENCHMARK(BM_AStar400)->Unit(benchmark::kMillisecond);

void BM_Replan400(benchmark::State& state) {  // inflation (distance transform) + A*
  const fw::OccupancyGrid g = world_grid();
  fn::PlannerWorkspace ws;
  fn::Path path;
  for (auto _ : state) {
    fn::plan(g, kStart, kGoal, 0.3, ws, path);
    benchmark::DoNotOptimize(path.cost_m);
  }
  if (path.status != fn::PlanStatus::found) state.SkipWithError("no path");
}
BENCHMARK(BM_Replan400)->Unit(benchmark::kMillisecond);

void BM_PathIsFree400(benchmark::State& state) {
  const fw::OccupancyGrid g = world_grid();
  fn::PlannerWorkspace ws;
  fn::Path path;
  fn::plan(g, kStart, kGoal, 0.3, ws, path);
  for (auto _ : state) benchmark::DoNotOptimize(fn::path_is_free(g, 0.3, path));
}
BENCHMARK(BM_PathIsFree400)->Unit(benchmark::kMicrosecond);

void BM_DwaChoose(benchmark::State& state) {
  const fw::World world = make_world();
  const Scan s = scan_at(world, ff::Vec3(20.0, 20.0, 0.3), 360);
  const fn::DwaPlanner planner{fn::DwaConfig{}};
  for (auto _ : state) {
    const fn::DwaCommand cmd =
        planner.choose(0.3, 0.1, ff::Vec2(3.0, 1.0), s.angles, s.ranges, 8.0);
    benchmark::DoNotOptimize(cmd.v_mps);
  }
}
BENCHMARK(BM_DwaChoose)->Unit(benchmark::kMicrosecond);

}  // namespace
