#pragma once
// Shared helpers for the simulation tests: run a scenario from YAML text into a fresh folder.
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "fleetform/scenario/scenario.hpp"
#include "fleetform/sim/run.hpp"
#include "test_files.hpp"

namespace fleetform::testing {

/// A finished run as the tests read it: the typed result, and metrics.json as written to disk.
struct TestRun {
  sim::RunResult result;
  bool diverged = false;
  std::string message;
  double stopped_at_s = 0.0;
  nlohmann::ordered_json metrics;  // parsed from the metrics.json file the run wrote
};

inline TestRun run_quiet(const scenario::Scenario& sc, const std::filesystem::path& dir,
                         const sim::SimulationOptions& simulation = {}) {
  sim::RunOptions options;
  options.output_dir = dir;
  options.simulation = simulation;
  TestRun run;
  run.result = sim::run_scenario(sc, options);
  run.diverged = run.result.diverged();
  run.message = run.result.message;
  run.stopped_at_s = run.result.stopped_at_s;
  std::ifstream in(dir / "metrics.json", std::ios::binary);
  run.metrics = nlohmann::ordered_json::parse(in);
  return run;
}

inline bool sanitizer_build() {
  return std::getenv("FLEETFORM_SANITIZER_BUILD") != nullptr;
}

}  // namespace fleetform::testing
