#pragma once
// One call that runs a scenario to its end and writes its run folder: a Simulation with a
// RunFolderWriter attached (and the caller's own observers). `fleetform run`, the runs of a study
// and the Python module's run() all run scenarios through it. Figures are not drawn here: they
// are the separate fleetform::plot library (`fleetform run` draws them with before_commit).
#include <atomic>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "fleetform/scenario/scenario.hpp"
#include "fleetform/sim/metrics.hpp"
#include "fleetform/sim/simulation.hpp"

namespace fleetform::sim {

struct RunOptions {
  std::filesystem::path output_dir;  // created if missing; empty: no run folder (in memory only)
  std::vector<Observer*> observers;  // also attached (e.g. a progress bar), not owned
  /// Checked after every log tick: once it is true the run stops there, with Status::stopped and
  /// the reason "interrupted", so that every file ends on that tick. Not owned; may be set from a
  /// signal handler or another thread (std::atomic<bool> is lock-free).
  const std::atomic<bool>* stop = nullptr;
  /// Called once the run has ended and its files are complete, with the staging folder that holds
  /// them, before they are moved into output_dir (e.g. to draw figures into it). An exception
  /// thrown here propagates and output_dir is left as it was.
  std::function<void(const std::filesystem::path& staging_dir)> before_commit;
  /// Called once the simulation is built and its observers attached, before its first step (e.g.
  /// to replace controllers or keep a pointer to it for a stop request from elsewhere).
  std::function<void(Simulation& simulation)> on_start;
  /// How the engine computes its ticks (threads, plant kernel): the files are the same for every
  /// thread count. @pre simulation.threads >= 0 and simulation.grain >= 0 (else
  /// std::invalid_argument).
  SimulationOptions simulation;
};

struct RunResult {
  Status status = Status::finished;
  std::string message;        // why the run stopped early (empty when finished)
  double stopped_at_s = 0.0;  // simulated time reached
  Metrics metrics;
  bool diverged() const { return status == Status::diverged; }
  bool stopped() const { return status == Status::stopped; }
  bool stuck() const { return status == Status::stuck; }
};

/// Runs the scenario and writes scenario.yaml, fleet.csv, robots.csv, metrics.json and the other
/// files of docs/outputs.md into options.output_dir (unless it is empty). The files are written
/// into a staging folder next to it and moved into output_dir when the run has ended (finished,
/// diverged or stopped): until then, and whenever this throws, output_dir keeps its earlier
/// contents. Never throws for a diverging simulation: the result says so, and what was computed
/// until then is written. @throws scenario::ScenarioError for an invalid scenario, io::WriteError
/// (a std::runtime_error naming the file) when a file cannot be written, and what before_commit or
/// an observer throws.
RunResult run_scenario(const scenario::Scenario& scenario, const RunOptions& options);

}  // namespace fleetform::sim
