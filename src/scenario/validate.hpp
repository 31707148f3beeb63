#pragma once
// Validation shared by the YAML reader (which places each error at its line and column) and the
// public scenario::validate (for scenarios built in code).
#include "fleetform/common/config_error.hpp"
#include "fleetform/scenario/scenario.hpp"

namespace fleetform::scenario {

/// Every problem of the scenario, keyed by its full key path ("followers[1].mass").
ConfigErrors validation_errors(const Scenario& scenario);

}  // namespace fleetform::scenario
