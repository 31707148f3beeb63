#pragma once
// fleetform.Status (how a simulation stands: sim::Status) and fleetform.RunStatus (how one run of
// a study ended, results.csv's `status`) as real Python enums: enum.StrEnum, so that a member is
// also its name as a str ("finished" == fleetform.Status.finished, str() gives the name) and code
// written against the plain strings keeps working.
#include "common.hpp"
#include "fleetform/sim/simulation.hpp"

namespace fleetform::python {

void bind_status(py::module_& m);

/// The fleetform.Status member of `status` (bind_status must have run).
py::object status_object(sim::Status status);

}  // namespace fleetform::python
