// Whole-system cost against fleet size, threads and plant kernel (docs/benchmarks.md): squads of
// a leader and four followers (full dynamics, NN control, potential fields, spatial-grid neighbour
// search), reported as robot-seconds simulated per wall-second and as the real-time factor.
//
//   BM_Fleet/followers:F/control_us:C/physics_us:P/threads:T/batched:B/csv:W
//     T threads (SimulationOptions::threads), B = 1: the batched plant, W = 0: in memory,
//     W >= 1: the run folder is written into a scratch folder with robots.csv at every W-th log
//     tick (output.robots_every = W; log every 0.1 s).
// Only run() is timed (building the fleet, about 15 us per robot, is not). cpu_util is the
// process's CPU time over that wall time: 2 = both cores busy all along; below the thread count
// when other processes had the cores.
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

#include "fleetform/scenario/scenario.hpp"
#include "fleetform/sim/run_folder_writer.hpp"
#include "fleetform/sim/simulation.hpp"

namespace fs = fleetform::scenario;
namespace fsim = fleetform::sim;

namespace {

fs::Scenario fleet(int followers, double control_s, double physics_s) {
  fs::Scenario sc = fs::parse_scenario(fs::find_builtin("fleet-1000")->yaml, "fleet-1000");
  sc.squads.count = followers / 4;
  sc.squads.columns = std::max(1, static_cast<int>(std::lround(std::sqrt(sc.squads.count))));
  sc.dt.control = control_s;
  sc.dt.physics = physics_s;
  sc.dt.log = 0.1;
  sc.output = {false, false, false};  // no figures; robots.csv only when asked
  return sc;
}

double process_cpu_s() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_utime.tv_sec + u.ru_stime.tv_sec + 1e-6 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

/// Wall and process CPU seconds of the timed parts of a benchmark.
struct Clock {
  double wall_s = 0.0, cpu_s = 0.0;
  std::chrono::steady_clock::time_point wall0;
  double cpu0 = 0.0;
  void start() {
    wall0 = std::chrono::steady_clock::now();
    cpu0 = process_cpu_s();
  }
  void stop() {
    wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    cpu_s += process_cpu_s() - cpu0;
  }
};

/// One run: the engine alone (nothing touches the disk), or with the run folder writer attached
/// (its files written, fsync'ed and moved into place at the end, as by `fleetform run`).
void simulate(benchmark::State& state, Clock& clock, const fs::Scenario& sc,
              const fsim::SimulationOptions& options, bool write_folder) {
  state.PauseTiming();
  auto simulation = std::make_unique<fsim::Simulation>(sc, options);
  std::unique_ptr<fsim::RunFolderWriter> writer;
  if (write_folder) {
    writer = std::make_unique<fsim::RunFolderWriter>(std::filesystem::temp_directory_path() /
                                                     "fleetform-bench-sim");
    simulation->add_observer(*writer);
  }
  clock.start();
  state.ResumeTiming();
  simulation->run();
  state.PauseTiming();
  clock.stop();
  benchmark::DoNotOptimize(simulation->metrics());
  simulation.reset();
  writer.reset();
  state.ResumeTiming();
}

void BM_Fleet(benchmark::State& state) {
  const int followers = static_cast<int>(state.range(0));
  const double control_s = 1e-6 * static_cast<double>(state.range(1));
  const double physics_s = 1e-6 * static_cast<double>(state.range(2));
  fsim::SimulationOptions options;
  options.threads = static_cast<int>(state.range(3));
  options.batched_plant = state.range(4) != 0;
  const bool write_folder = state.range(5) != 0;
  fs::Scenario sc = fleet(followers, control_s, physics_s);
  sc.output.robots_csv = write_folder;
  sc.output.robots_every = static_cast<int>(std::max<std::int64_t>(1, state.range(5)));
  // About a second of wall time per run on one core (1 ms control: one sub-step per tick).
  const double robot_ticks = physics_s < control_s ? 4e5 : 1.5e6;
  sc.duration =
      std::clamp(std::round(robot_ticks * control_s / followers * 10.0) / 10.0, 0.2, 10.0);
  const int robots = followers + sc.squads.count;
  Clock clock;
  for (auto _ : state) simulate(state, clock, sc, options, write_folder);
  const double sim_seconds = sc.duration * static_cast<double>(state.iterations());
  state.counters["robots"] = robots;
  state.counters["robot_s_per_wall_s"] =
      benchmark::Counter(robots * sim_seconds, benchmark::Counter::kIsRate);
  state.counters["realtime_factor"] = benchmark::Counter(sim_seconds, benchmark::Counter::kIsRate);
  state.counters["cpu_util"] = clock.cpu_s / clock.wall_s;
}

/// followers x {10 ms / 1 ms, 1 ms / 1 ms} x threads {1, 2} x plant {scalar, batched} x csv
/// {none, every log tick}; and robots.csv every 10th log tick for the large fleets.
void fleet_arguments(benchmark::internal::Benchmark* b) {
  b->ArgNames({"followers", "control_us", "physics_us", "threads", "batched", "csv"});
  for (int batched : {0, 1}) {
    for (int threads : {1, 2}) {
      for (int followers : {1000, 10000}) {
        b->Args({followers, 10000, 1000, threads, batched, 10});
      }
    }
  }
  for (int csv : {0, 1}) {
    for (int batched : {0, 1}) {
      for (int threads : {1, 2}) {
        for (int followers : {100, 1000, 10000}) {
          b->Args({followers, 10000, 1000, threads, batched, csv});
        }
        for (int followers : {100, 1000}) b->Args({followers, 1000, 1000, threads, batched, csv});
      }
    }
  }
}

/// 1,000 followers in one formation: a ring around a virtual leader driving a straight line, full
/// dynamics, nn_velocity, grid neighbour search; in memory. Arguments: control and physics
/// periods (us), threads, batched kernels (0/1). The SIMD level is the process's: run the
/// binary under FLEETFORM_SIMD=sse2|avx2|avx512|scalar.
constexpr const char* kOneFormation = R"(name: one-formation
duration: 1.0
seed: 1
dt: {physics: 0.001, control: 0.01, log: 0.1}
robot:
  friction: {viscous: 2.0, coulomb: 1.0}
  disturbance: {amplitude: 1.0, frequency: 0.5}
control:
  kinematic: {type: lookahead, kp: 1.0}
  dynamic: {type: nn_velocity}
leader:
  type: virtual
  start: [0.0, 0.0, 0.0]
  path: {type: waypoints, waypoints: [[0.0, 0.0], [1000.0, 0.0]], speed: 0.3}
followers: {count: 1000, layout: ring}
formation: {spacing: 2.0, sensing_range: 4.0, attraction_gain: 4.0, repulsion_gain: 4.0}
output: {plots: false, replay: false, robots_csv: false}
)";

void BM_OneFormation(benchmark::State& state) {
  fs::Scenario sc = fs::parse_scenario(kOneFormation, "one-formation");
  sc.dt.control = 1e-6 * static_cast<double>(state.range(0));
  sc.dt.physics = 1e-6 * static_cast<double>(state.range(1));
  sc.duration = sc.dt.control < 5e-3 ? 0.5 : 2.0;
  fsim::SimulationOptions options;
  options.threads = static_cast<int>(state.range(2));
  options.batched_plant = state.range(3) != 0;
  Clock clock;
  for (auto _ : state) simulate(state, clock, sc, options, false);
  const double sim_seconds = sc.duration * static_cast<double>(state.iterations());
  state.counters["robot_steps_per_wall_s"] =
      benchmark::Counter(1000.0 * sim_seconds / sc.dt.control, benchmark::Counter::kIsRate);
  state.counters["realtime_factor"] = benchmark::Counter(sim_seconds, benchmark::Counter::kIsRate);
  state.counters["cpu_util"] = clock.cpu_s / clock.wall_s;
}
BENCHMARK(BM_OneFormation)
    ->ArgNames({"control_us", "physics_us", "threads", "batched"})
    ->Args({10000, 1000, 1, 1})
    ->Args({10000, 1000, 2, 1})
    ->Args({1000, 1000, 1, 1})
    ->Args({1000, 1000, 2, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_PaperFig6(benchmark::State& state) {
  fs::Scenario sc = fs::parse_scenario(fs::find_builtin("paper-fig6")->yaml, "paper-fig6");
  sc.output = {false, false, false};
  fsim::SimulationOptions options;
  options.threads = static_cast<int>(state.range(0));
  Clock clock;
  for (auto _ : state) simulate(state, clock, sc, options, false);
  state.counters["realtime_factor"] =
      benchmark::Counter(sc.duration * state.iterations(), benchmark::Counter::kIsRate);
}

}  // namespace

BENCHMARK(BM_Fleet)->Apply(fleet_arguments)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_PaperFig6)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
