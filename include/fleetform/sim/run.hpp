#pragma once
// One call that runs a scenario to its end and writes its run folder: a Simulation with a
// RunFolderWriter attached (and the caller's own observers). Figures are not drawn here: they
// are the separate fleetform::plot library (`fleetform run` draws them after the run).
#include <filesystem>
#include <string>
#include <vector>

#include "fleetform/scenario/scenario.hpp"
#include "fleetform/sim/metrics.hpp"
#include "fleetform/sim/simulation.hpp"

namespace fleetform::sim {

struct RunOptions {
  std::filesystem::path output_dir;  // created if missing
  std::vector<Observer*> observers;  // also attached (e.g. a progress bar), not owned
};

struct RunResult {
  Status status = Status::finished;
  std::string message;        // why the run stopped early (empty when finished)
  double stopped_at_s = 0.0;  // simulated time reached
  Metrics metrics;
  bool diverged() const { return status == Status::diverged; }
};

/// Runs the scenario and writes scenario.yaml, fleet.csv, robots.csv, metrics.json and the other
/// files of docs/outputs.md into options.output_dir.
/// Never throws for a diverging simulation: the result says so, and what was computed until then
/// is written. @throws scenario::ScenarioError for an invalid scenario, std::runtime_error for
/// I/O failures.
RunResult run_scenario(const scenario::Scenario& scenario, const RunOptions& options);

}  // namespace fleetform::sim
