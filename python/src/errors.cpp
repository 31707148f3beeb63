// Exceptions: the C++ ones become Python exceptions with the same information.
//   scenario::ScenarioError   -> fleetform.ScenarioError (ValueError) with .diagnostics
//   scenario::KeyPathError    -> fleetform.KeyPathError (KeyError and ValueError) with .key_path
//   io::WriteError            -> OSError(errno, message, path)
//   std::invalid_argument     -> ValueError (pybind11's own translation)
#include <cerrno>

#include "common.hpp"
#include "fleetform/io/files.hpp"
#include "fleetform/scenario/document.hpp"
#include "fleetform/scenario/scenario.hpp"

namespace fleetform::python {
namespace {

// The exception classes are plain Python classes (so that they pickle, print and subclass like
// any other), defined when the module is imported.
constexpr const char* kExceptionSource = R"PY(
class ScenarioError(ValueError):
    """A scenario (or study) with problems.

    ``str(error)`` lists every problem, one per line; ``diagnostics`` holds them as
    :class:`fleetform.Diagnostic` objects (file, line, column, key, message). Lines and columns
    refer to the file that was read or, for an edited scenario, to ``Scenario.to_yaml()``.
    """

    def __init__(self, message="", diagnostics=()):
        super().__init__(message)
        self.diagnostics = list(diagnostics)


class KeyPathError(KeyError, ValueError):
    """A scenario key path that does not address a value, or cannot be created.

    Raised by ``Scenario[...]`` for a key that is not written in the scenario, a malformed path
    (``"robot..mass"``), an index out of range (``"followers[9]"``) or a path through a value that
    is not a map. ``key_path`` is the path; ``str(error)`` the reason.
    """

    def __init__(self, message="", key_path=""):
        super().__init__(message)
        self.key_path = key_path

    def __str__(self):
        return str(self.args[0]) if self.args else ""
)PY";

PyObject* g_scenario_error = nullptr;
PyObject* g_key_path_error = nullptr;

py::list diagnostics_list(const std::vector<scenario::Diagnostic>& diagnostics) {
  py::list out;
  for (const scenario::Diagnostic& d : diagnostics) out.append(py::cast(d));
  return out;
}

}  // namespace

PyObject* scenario_error_type() { return g_scenario_error; }
PyObject* key_path_error_type() { return g_key_path_error; }

py::object fetch_error() {
  PyObject *type = nullptr, *value = nullptr, *traceback = nullptr;
  PyErr_Fetch(&type, &value, &traceback);
  PyErr_NormalizeException(&type, &value, &traceback);
  if (traceback && value) PyException_SetTraceback(value, traceback);
  Py_XDECREF(type);
  Py_XDECREF(traceback);
  if (!value) {
    return py::reinterpret_steal<py::object>(
        PyObject_CallFunction(PyExc_SystemError, "s", "fleetform: no Python error was set"));
  }
  return py::reinterpret_steal<py::object>(value);
}

std::string format_exception(const py::object& exception) {
  try {
    py::object lines = py::module_::import("traceback").attr("format_exception")(exception);
    return py::str("").attr("join")(lines).cast<std::string>();
  } catch (py::error_already_set&) {
    return py::repr(exception).cast<std::string>();
  }
}

void raise_exception(py::object exception) {
  PyObject* value = exception.release().ptr();
  PyObject* type = reinterpret_cast<PyObject*>(Py_TYPE(value));
  Py_INCREF(type);
  PyErr_Restore(type, value, PyException_GetTraceback(value));  // the original traceback
  throw py::error_already_set();
}

std::string fspath(py::handle path) {
  return py::module_::import("os").attr("fspath")(path).cast<std::string>();
}

py::object json_loads(const std::string& text) {
  return py::module_::import("json").attr("loads")(text);
}

void bind_errors(py::module_& m) {
  py::class_<scenario::Diagnostic>(m, "Diagnostic",
                                   "One problem of a scenario or study: where it is and what it "
                                   "is. ``str(d)`` is ``file:line:column: key: message``.")
      .def(py::init([](std::string file, int line, int column, std::string key,
                       std::string message) {
             return scenario::Diagnostic{std::move(file), line, column, std::move(key),
                                         std::move(message)};
           }),
           py::arg("file") = "", py::arg("line") = 0, py::arg("column") = 0, py::arg("key") = "",
           py::arg("message") = "", "A diagnostic from its parts (mostly for tests).")
      .def_readonly("file", &scenario::Diagnostic::file,
                    "The file (or ``builtin:<name>``, ``<text>``, the scenario's name).")
      .def_readonly("line", &scenario::Diagnostic::line, "1-based line; 0 when unknown.")
      .def_readonly("column", &scenario::Diagnostic::column, "1-based column; 0 when unknown.")
      .def_readonly("key", &scenario::Diagnostic::key,
                    "Full key path of the offending value, e.g. ``followers[2].mass``.")
      .def_readonly("message", &scenario::Diagnostic::message, "What is wrong.")
      .def("to_dict",
           [](const scenario::Diagnostic& d) {
             py::dict out;
             out["file"] = d.file;
             out["line"] = d.line;
             out["column"] = d.column;
             out["key"] = d.key;
             out["message"] = d.message;
             return out;
           },
           "The diagnostic as a dict with the keys file, line, column, key, message.")
      .def("__str__", &scenario::Diagnostic::to_string)
      .def("__repr__",
           [](const scenario::Diagnostic& d) {
             return "Diagnostic(file=" + py::repr(py::str(d.file)).cast<std::string>() +
                    ", line=" + std::to_string(d.line) + ", column=" + std::to_string(d.column) +
                    ", key=" + py::repr(py::str(d.key)).cast<std::string>() +
                    ", message=" + py::repr(py::str(d.message)).cast<std::string>() + ")";
           })
      .def("__eq__",
           [](const scenario::Diagnostic& a, const scenario::Diagnostic& b) {
             return a.file == b.file && a.line == b.line && a.column == b.column &&
                    a.key == b.key && a.message == b.message;
           })
      .def("__hash__", [](const scenario::Diagnostic& d) {
        return py::hash(py::make_tuple(d.file, d.line, d.column, d.key, d.message));
      });

  py::dict scope;
  scope["__builtins__"] = py::module_::import("builtins");
  scope["__name__"] = "fleetform";
  py::exec(kExceptionSource, scope);
  g_scenario_error = scope["ScenarioError"].ptr();
  g_key_path_error = scope["KeyPathError"].ptr();
  Py_INCREF(g_scenario_error);  // kept for the life of the process
  Py_INCREF(g_key_path_error);
  m.attr("ScenarioError") = scope["ScenarioError"];
  m.attr("KeyPathError") = scope["KeyPathError"];

  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const scenario::KeyPathError& e) {
      py::object error = py::reinterpret_borrow<py::object>(g_key_path_error)(e.what(),
                                                                               e.key_path());
      PyErr_SetObject(g_key_path_error, error.ptr());
    } catch (const scenario::ScenarioError& e) {
      py::object error = py::reinterpret_borrow<py::object>(g_scenario_error)(
          e.what(), diagnostics_list(e.diagnostics()));
      PyErr_SetObject(g_scenario_error, error.ptr());
    } catch (const io::WriteError& e) {
      py::object error = py::reinterpret_borrow<py::object>(PyExc_OSError)(
          e.error_number(), e.what(), e.path().string());
      PyErr_SetObject(PyExc_OSError, error.ptr());
    }
  });
}

}  // namespace fleetform::python
