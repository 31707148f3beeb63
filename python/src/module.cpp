// The extension module fleetform._fleetform; the package fleetform (python/fleetform/) re-exports
// it. One file per area binds its part: errors.cpp, status.cpp, scenario.cpp, controllers.cpp,
// simulation.cpp, study.cpp; arguments.cpp checks what Python passes in.
#include "arguments.hpp"
#include "common.hpp"
#include "status.hpp"

#ifndef FLEETFORM_VERSION
#error "FLEETFORM_VERSION (the CMake project VERSION) must be defined"
#endif

PYBIND11_MODULE(_fleetform, m) {
  m.doc() =
      "fleetform: fleets of differential-drive robots in leader-follower formation "
      "(compiled core; use the package `fleetform`).";
  fleetform::python::init_argument_checks();
  fleetform::python::bind_errors(m);
  fleetform::python::bind_status(m);
  fleetform::python::bind_scenario(m);
  fleetform::python::bind_controllers(m);
  fleetform::python::bind_simulation(m);
  fleetform::python::bind_study(m);
  m.attr("__version__") = FLEETFORM_VERSION;  // project()'s VERSION (python/CMakeLists.txt)
}
