#include "fleetform/sim/run.hpp"

#include <optional>

#include "fleetform/sim/run_folder_writer.hpp"

namespace fleetform::sim {

RunResult run_scenario(const scenario::Scenario& scenario, const RunOptions& options) {
  Simulation simulation(scenario, options.simulation);
  std::optional<RunFolderWriter> writer;
  if (!options.output_dir.empty()) {
    writer.emplace(options.output_dir, RunFolderWriter::Commit::by_caller);
    simulation.add_observer(*writer);
  }
  for (Observer* o : options.observers) simulation.add_observer(*o);
  if (options.on_start) options.on_start(simulation);
  // Stop requests are honoured right after a log tick, so that the CSV files (written at log
  // ticks) and metrics.json all end on the same time.
  while (simulation.step() == Status::running) {
    if (options.stop && options.stop->load(std::memory_order_relaxed) && simulation.is_log_tick()) {
      simulation.request_stop("interrupted");
    }
  }
  if (writer) {
    if (options.before_commit) options.before_commit(writer->staging_dir());
    writer->commit();
  }
  RunResult result;
  result.status = simulation.status();
  result.message = simulation.stop_reason();
  result.stopped_at_s = simulation.time_s();
  result.metrics = simulation.metrics();
  return result;
}

}  // namespace fleetform::sim
