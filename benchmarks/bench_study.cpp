// Studies: the speed-up of 2 jobs over 1 on many short runs (overhead-dominated) and on runs of a
// formation (the simulation dominates), and the overhead per run beyond the simulation itself
// (planning, metrics flattening, the journal, the result files).
#include <benchmark/benchmark.h>

#include <chrono>
#include <filesystem>
#include <vector>

#include "fleetform/plot/study_plots.hpp"
#include "fleetform/sim/simulation.hpp"
#include "fleetform/study/study.hpp"

namespace st = fleetform::study;

namespace {

/// 24 runs of a 2 s single-robot circle (a few ms each): overhead-dominated on purpose.
const char* kStudy =
    "name: bench\n"
    "scenario: track-circle\n"
    "duration: 2\n"
    "overrides: {output: {robots_csv: false}}\n"
    "seeds: 6\n"
    "parameters: {control.dynamic.type: [pd, nn_velocity], robot.mass: [10, 20]}\n";

/// 12 runs of paper-fig5b's three-follower formation over 30 s (about 20 ms each).
const char* kFormationStudy =
    "name: bench-formation\n"
    "scenario: paper-fig5b\n"
    "duration: 30\n"
    "overrides: {output: {robots_csv: false}}\n"
    "seeds: 6\n"
    "parameters: {robot.mass: [10, 20]}\n";

void run_study_benchmark(benchmark::State& state, const char* text) {
  const st::Study study = st::parse_study(text, "bench.yaml");
  st::StudyOptions options;
  options.output_dir = std::filesystem::temp_directory_path() / "fleetform-bench-study";
  options.jobs = static_cast<int>(state.range(0));
  std::size_t runs = 0;
  for (auto _ : state) runs += st::run_study(study, options).records.size();
  state.counters["runs_per_s"] = benchmark::Counter(double(runs), benchmark::Counter::kIsRate);
}

void BM_Study(benchmark::State& state) {
  run_study_benchmark(state, kStudy);
}
BENCHMARK(BM_Study)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_FormationStudy(benchmark::State& state) {
  run_study_benchmark(state, kFormationStudy);
}
BENCHMARK(BM_FormationStudy)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

/// 24 runs of 20 s of paper-fig4a's formation (2 to 7 followers, 4 seeds) and the study's
/// figures, as `fleetform sweep -j N`: the runs on N threads, then the figures on N processes.
const char* kFigureStudy =
    "name: bench-figures\n"
    "scenario: paper-fig4a\n"
    "duration: 20\n"
    "seeds: 4\n"
    "overrides: {followers: {count: 3, layout: cluster}, formation.spacing: 2.6}\n"
    "parameters: {followers.count: [2, 3, 4, 5, 6, 7]}\n";

void BM_StudyWithFigures(benchmark::State& state) {
  const st::Study study = st::parse_study(kFigureStudy, "bench.yaml");
  st::StudyOptions options;
  options.output_dir = std::filesystem::temp_directory_path() / "fleetform-bench-study-figures";
  options.jobs = static_cast<int>(state.range(0));
  std::size_t figures = 0;
  double runs_s = 0.0, figures_s = 0.0;  // wall time of the two parts
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    st::run_study(study, options);
    const auto t1 = std::chrono::steady_clock::now();
    figures += fleetform::plot::render_study_plots(options.output_dir, options.jobs).size();
    runs_s += std::chrono::duration<double>(t1 - t0).count();
    figures_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["files_per_study"] = static_cast<double>(figures) / n;
  state.counters["runs_s"] = runs_s / n;
  state.counters["figures_s"] = figures_s / n;
}
BENCHMARK(BM_StudyWithFigures)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

/// The same runs one after the other with the bare engine: the difference to BM_Study/1 per run
/// is the study's overhead.
void BM_BareRuns(benchmark::State& state) {
  const st::Plan plan = st::plan_study(st::parse_study(kStudy, "bench.yaml"));
  // Built outside the timing: a study builds each run's scenario when it runs (Plan::scenario),
  // which is part of the study's overhead measured against these runs.
  std::vector<fleetform::scenario::Scenario> scenarios;
  for (const st::PlannedRun& run : plan.runs) scenarios.push_back(plan.scenario(run));
  for (auto _ : state) {
    for (const fleetform::scenario::Scenario& scenario : scenarios) {
      fleetform::sim::Simulation sim(scenario, {.threads = 1});  // as each run of a study
      sim.run();
      benchmark::DoNotOptimize(sim.metrics_json());
    }
  }
  state.counters["runs_per_s"] = benchmark::Counter(double(plan.runs.size() * state.iterations()),
                                                    benchmark::Counter::kIsRate);
}
BENCHMARK(BM_BareRuns)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
