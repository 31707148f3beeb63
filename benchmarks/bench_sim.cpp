// Whole-system cost against fleet size (targets in docs/benchmarks.md): squads of a leader and
// four followers (full dynamics, NN control, potential fields, spatial-grid neighbour search),
// reported as robot-seconds simulated per wall-second and as the real-time factor.
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>

#include "fleetform/scenario/scenario.hpp"
#include "fleetform/sim/simulation.hpp"

namespace fs = fleetform::scenario;

namespace {

fs::Scenario fleet(int followers, double control_s, double physics_s) {
  fs::Scenario sc = fs::parse_scenario(fs::find_builtin("fleet-1000")->yaml, "fleet-1000");
  sc.squads.count = followers / 4;
  sc.squads.columns = std::max(1, static_cast<int>(std::lround(std::sqrt(sc.squads.count))));
  sc.dt.control = control_s;
  sc.dt.physics = physics_s;
  sc.dt.log = 0.1;
  sc.output = {false, false, false};  // no robots.csv: measure the simulation, not the disk
  return sc;
}

/// One in-memory run: the engine with no observer, so nothing touches the disk.
fleetform::sim::Metrics simulate(const fs::Scenario& sc) {
  fleetform::sim::Simulation simulation(sc);
  simulation.run();
  return simulation.metrics();
}

void run(benchmark::State& state, double control_s, double physics_s) {
  const int followers = static_cast<int>(state.range(0));
  fs::Scenario sc = fleet(followers, control_s, physics_s);
  sc.duration = followers >= 10000 ? 0.5 : 2.0;
  const int robots = followers + sc.squads.count;
  for (auto _ : state) benchmark::DoNotOptimize(simulate(sc));
  const double sim_seconds = sc.duration * state.iterations();
  state.counters["robots"] = robots;
  state.counters["robot_s_per_wall_s"] =
      benchmark::Counter(robots * sim_seconds, benchmark::Counter::kIsRate);
  state.counters["realtime_factor"] = benchmark::Counter(sim_seconds, benchmark::Counter::kIsRate);
}

void BM_Fleet_Control10ms_Physics1ms(benchmark::State& state) {
  run(state, 0.01, 0.001);
}
void BM_Fleet_Control10ms_Physics10ms(benchmark::State& state) {
  run(state, 0.01, 0.01);
}
void BM_Fleet_Control1ms_Physics1ms(benchmark::State& state) {
  run(state, 0.001, 0.001);
}

void BM_PaperFig6(benchmark::State& state) {
  fs::Scenario sc = fs::parse_scenario(fs::find_builtin("paper-fig6")->yaml, "paper-fig6");
  sc.output = {false, false, false};
  for (auto _ : state) benchmark::DoNotOptimize(simulate(sc));
  state.counters["realtime_factor"] =
      benchmark::Counter(sc.duration * state.iterations(), benchmark::Counter::kIsRate);
}

}  // namespace

BENCHMARK(BM_Fleet_Control10ms_Physics1ms)
    ->Arg(12)
    ->Arg(100)
    ->Arg(1000)
    ->Arg(10000)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_Fleet_Control10ms_Physics10ms)
    ->Arg(12)
    ->Arg(100)
    ->Arg(1000)
    ->Arg(10000)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_Fleet_Control1ms_Physics1ms)
    ->Arg(100)
    ->Arg(1000)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_PaperFig6)->Unit(benchmark::kMillisecond)->UseRealTime();
