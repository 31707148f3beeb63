// Argument checks with messages that name the argument (see arguments.hpp).
#include "arguments.hpp"

#include <cmath>

namespace fleetform::python {
namespace {

/// numbers.Real and numpy.bool_ (None without NumPy), looked up once and kept for the process.
struct NumberTypes {
  PyObject* real = nullptr;
  PyObject* numpy_bool = nullptr;
};

const NumberTypes& number_types() {
  static const NumberTypes types = [] {
    NumberTypes t;
    t.real = py::object(py::module_::import("numbers").attr("Real")).release().ptr();
    try {
      t.numpy_bool = py::object(py::module_::import("numpy").attr("bool_")).release().ptr();
    } catch (py::error_already_set&) {
      t.numpy_bool = nullptr;
    }
    return t;
  }();
  return types;
}

bool is_bool(py::handle value) {
  if (PyBool_Check(value.ptr())) return true;
  const PyObject* numpy_bool = number_types().numpy_bool;
  return numpy_bool && PyObject_IsInstance(value.ptr(), const_cast<PyObject*>(numpy_bool)) == 1;
}

[[noreturn]] void type_error(const std::string& what, const std::string& expected,
                             py::handle value) {
  throw py::type_error(what + " must be " + expected + ", got " + describe(value));
}

}  // namespace

void init_argument_checks() {
  number_types();
}

std::string describe(py::handle value) {
  std::string text;
  PyObject* repr = PyObject_Repr(value.ptr());
  const char* utf8 = repr ? PyUnicode_AsUTF8(repr) : nullptr;
  if (utf8) {
    text = utf8;
  } else {
    PyErr_Clear();
    text = "<unprintable>";
  }
  Py_XDECREF(repr);
  // One line: a multi-line repr (a 2-D array) has its line breaks and their indents collapsed.
  std::string line;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] != '\n') {
      line += text[i];
      continue;
    }
    line += ' ';
    while (i + 1 < text.size() && text[i + 1] == ' ') ++i;
  }
  text = std::move(line);
  constexpr std::size_t kMax = 60;
  if (text.size() > kMax) text = text.substr(0, kMax - 3) + "...";
  return text + " (" + Py_TYPE(value.ptr())->tp_name + ")";
}

bool is_real_number(py::handle value) {
  PyObject* v = value.ptr();
  if (PyFloat_Check(v)) return true;  // float and numpy.float64
  if (PyBool_Check(v)) return false;
  if (PyLong_Check(v)) return true;
  if (PyUnicode_Check(v) || PyBytes_Check(v) || PySequence_Check(v)) return false;
  if (is_bool(value)) return false;
  const int real = PyObject_IsInstance(v, number_types().real);  // NumPy scalars, Fraction
  if (real < 0) PyErr_Clear();
  return real == 1;
}

long long integer_argument(py::handle value, const std::string& what, long long min,
                           long long max) {
  const std::string range = "[" + std::to_string(min) + ", " + std::to_string(max) + "]";
  if (is_bool(value) || PyFloat_Check(value.ptr()) || !PyIndex_Check(value.ptr())) {
    type_error(what, "an integer in " + range, value);
  }
  py::object index = py::reinterpret_steal<py::object>(PyNumber_Index(value.ptr()));
  if (!index) throw py::error_already_set();
  int overflow = 0;
  const long long i = PyLong_AsLongLongAndOverflow(index.ptr(), &overflow);
  if (i == -1 && PyErr_Occurred()) throw py::error_already_set();
  if (overflow != 0 || i < min || i > max) {
    throw py::value_error(what + " must be in " + range + ", got " + describe(value));
  }
  return i;
}

std::uint64_t seed_argument(py::handle value, const std::string& what) {
  const std::string expected = "an integer in [0, 2**64 - 1]";
  if (is_bool(value) || PyFloat_Check(value.ptr()) || !PyIndex_Check(value.ptr())) {
    type_error(what, expected, value);
  }
  py::object index = py::reinterpret_steal<py::object>(PyNumber_Index(value.ptr()));
  if (!index) throw py::error_already_set();
  if (PyObject_RichCompareBool(index.ptr(), py::int_(0).ptr(), Py_LT) == 1) {
    throw py::value_error(what + " must be " + expected + ", got " + describe(value));
  }
  const unsigned long long u = PyLong_AsUnsignedLongLong(index.ptr());
  if (u == static_cast<unsigned long long>(-1) && PyErr_Occurred()) {
    PyErr_Clear();  // OverflowError: say it as the other range errors
    throw py::value_error(what + " must be " + expected + ", got " + describe(value));
  }
  return u;
}

double real_argument(py::handle value, const std::string& what) {
  if (!is_real_number(value)) type_error(what, "a real number", value);
  const double d = PyFloat_AsDouble(value.ptr());
  if (d == -1.0 && PyErr_Occurred()) throw py::error_already_set();
  if (!std::isfinite(d)) throw py::value_error(what + " must be finite, got " + describe(value));
  return d;
}

bool bool_argument(py::handle value, const std::string& what) {
  if (!is_bool(value)) type_error(what, "True or False", value);
  return PyObject_IsTrue(value.ptr()) == 1;
}

std::string string_argument(py::handle value, const std::string& what) {
  if (!PyUnicode_Check(value.ptr())) type_error(what, "a str", value);
  return value.cast<std::string>();
}

std::string path_argument(py::handle value, const std::string& what) {
  py::object path = py::reinterpret_steal<py::object>(PyOS_FSPath(value.ptr()));
  if (!path) {
    PyErr_Clear();
    type_error(what, "a path (str or os.PathLike)", value);
  }
  return path.cast<std::string>();
}

}  // namespace fleetform::python
