#pragma once
// Shared pieces of the Python extension module `fleetform._fleetform`: the exception types and
// translators, the YAML <-> Python value conversion of scenario key paths, and Python error
// helpers. Each area binds its classes in its own file (scenario.cpp, simulation.cpp, ...).
#include <pybind11/eval.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>

#include "fleetform/scenario/document.hpp"

namespace fleetform::python {

namespace py = pybind11;

void bind_errors(py::module_& m);
void bind_scenario(py::module_& m);
void bind_controllers(py::module_& m);
void bind_simulation(py::module_& m);
void bind_study(py::module_& m);

/// The Python exception types created by bind_errors (borrowed, alive for the process).
PyObject* scenario_error_type();
PyObject* key_path_error_type();

/// A Python value (number, bool, str, None, list/tuple/ndarray, dict) as YAML flow text, for
/// ScenarioDocument::set. @throws py::type_error for anything else.
std::string to_yaml_text(py::handle value);
/// YAML text (what ScenarioDocument::get returns) as a Python value: plain scalars become bool,
/// int, float or None when they read as one, quoted ones stay str; sequences -> list, maps -> dict.
py::object from_yaml_text(const std::string& yaml_text);

/// A scenario argument: a fleetform.Scenario (copied), a built-in scenario name or the path (str,
/// os.PathLike) of a scenario file; `what` names the argument in errors ("Simulation: scenario").
/// @throws py::type_error for anything else; scenario::ScenarioError when the file cannot be
///         read, is not YAML, is empty or is a directory.
scenario::ScenarioDocument scenario_argument(py::handle value, const std::string& what);

/// Converts a std::filesystem-like Python object (str, os.PathLike) to a string path (see
/// path_argument in arguments.hpp for a message naming the argument).
std::string fspath(py::handle path);

/// json.loads(text).
py::object json_loads(const std::string& text);

/// Takes the current Python error (the error indicator must be set) as the exception object,
/// normalised and with its traceback attached; clears the indicator.
py::object fetch_error();
/// The exception as Python prints it: "Traceback (most recent call last): ...".
std::string format_exception(const py::object& exception);
/// Raises `exception` (an exception object, traceback kept) in Python: sets the error indicator
/// and throws py::error_already_set.
[[noreturn]] void raise_exception(py::object exception);

}  // namespace fleetform::python
