// The events stage: the per-tick event arrays (Simulation::fault_events(), message_events()) are
// emptied before the stages of a tick fill them, and the metrics' per-control-tick sums.
#include "sim/metrics_recorder.hpp"
#include "sim/stages/stages.hpp"

namespace fleetform::sim::stages {

bool begin_events(const Model&, Data& d, const StageContext&) {
  d.fault_events.clear();
  d.message_events.clear();
  return true;
}

bool record_control(const Model& m, Data& d, const StageContext&) {
  d.recorder->control_tick(m, d);
  return true;
}

}  // namespace fleetform::sim::stages
