#pragma once
// One run of a scenario: wires sense -> estimate -> reference -> track -> actuate -> physics ->
// record (DESIGN.md section 1) and writes the run folder (docs/outputs.md).
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "fleetform/scenario/scenario.hpp"

namespace fleetform::sim {

struct RunOptions {
  std::filesystem::path output_dir;  // created if missing
  bool quiet = false;                // no progress bar, no summary
  bool progress = true;              // progress bar on stderr (only if stderr is a terminal)
  bool figures = true;               // plots/ and replay.html (also needs scenario.output.*)
};

struct RunResult {
  bool diverged = false;
  std::string message;        // why the run stopped early (empty on success)
  double stopped_at_s = 0.0;  // simulated time reached
  nlohmann::ordered_json metrics;
};

/// Runs the scenario and writes scenario.yaml, robots.csv, metrics.json (and the optional files).
/// Never throws for a diverging simulation: the result says so, and what was computed until then
/// is written. Throws std::runtime_error for I/O failures.
RunResult run_scenario(const scenario::Scenario& scenario, const RunOptions& options);

}  // namespace fleetform::sim
