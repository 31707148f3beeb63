// The extension module fleetform._fleetform; the package fleetform (python/fleetform/) re-exports
// it. One file per area binds its part: errors.cpp, scenario.cpp, controllers.cpp,
// simulation.cpp, study.cpp.
#include "common.hpp"

PYBIND11_MODULE(_fleetform, m) {
  m.doc() =
      "fleetform: fleets of differential-drive robots in leader-follower formation "
      "(compiled core; use the package `fleetform`).";
  fleetform::python::bind_errors(m);
  fleetform::python::bind_scenario(m);
  fleetform::python::bind_controllers(m);
  fleetform::python::bind_simulation(m);
  fleetform::python::bind_study(m);
#ifdef FLEETFORM_VERSION
  m.attr("__version__") = FLEETFORM_VERSION;
#endif
}
