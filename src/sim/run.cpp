#include "fleetform/sim/run.hpp"

#include "fleetform/sim/run_folder_writer.hpp"

namespace fleetform::sim {

RunResult run_scenario(const scenario::Scenario& scenario, const RunOptions& options) {
  Simulation simulation(scenario);
  RunFolderWriter writer(options.output_dir);
  simulation.add_observer(writer);
  for (Observer* o : options.observers) simulation.add_observer(*o);
  RunResult result;
  result.status = simulation.run();
  result.message = simulation.stop_reason();
  result.stopped_at_s = simulation.time_s();
  result.metrics = simulation.metrics();
  return result;
}

}  // namespace fleetform::sim
