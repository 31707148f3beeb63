// fleetform.Scenario (a scenario::ScenarioDocument addressed by key paths), load(), builtins(),
// and the conversion of Python values to and from the YAML text of one key path.
#include "fleetform/scenario/scenario.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string_view>

#include "arguments.hpp"
#include "common.hpp"
#include "fleetform/scenario/document.hpp"

namespace fleetform::python {
namespace {

namespace fs = fleetform::scenario;

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(a[i])) !=
        std::tolower(static_cast<unsigned char>(b[i])))
      return false;
  }
  return true;
}

const std::regex& int_pattern() {
  static const std::regex r("[-+]?[0-9]+");
  return r;
}
const std::regex& float_pattern() {
  static const std::regex r("[-+]?(\\.[0-9]+|[0-9]+(\\.[0-9]*)?)([eE][-+]?[0-9]+)?");
  return r;
}

/// A plain (unquoted) scalar as YAML 1.2 (core schema, plus the 1.1 booleans yaml-cpp reads)
/// would type it.
py::object plain_scalar(const std::string& s) {
  if (s.empty() || s == "~" || iequals(s, "null")) return py::none();
  if (iequals(s, "true") || iequals(s, "yes") || iequals(s, "on")) return py::bool_(true);
  if (iequals(s, "false") || iequals(s, "no") || iequals(s, "off")) return py::bool_(false);
  if (std::regex_match(s, int_pattern())) {
    return py::reinterpret_steal<py::object>(PyLong_FromString(s.c_str(), nullptr, 10));
  }
  if (std::regex_match(s, float_pattern())) return py::float_(std::stod(s));
  if (iequals(s, ".nan")) return py::float_(std::nan(""));
  if (iequals(s, ".inf") || iequals(s, "+.inf")) return py::float_(INFINITY);
  if (iequals(s, "-.inf")) return py::float_(-INFINITY);
  return py::str(s);
}

py::object node_to_python(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Null:
    case YAML::NodeType::Undefined:
      return py::none();
    case YAML::NodeType::Scalar:
      if (node.Tag() == "!") return py::str(node.Scalar());  // quoted: always text
      return plain_scalar(node.Scalar());
    case YAML::NodeType::Sequence: {
      py::list out;
      for (const YAML::Node& item : node) out.append(node_to_python(item));
      return out;
    }
    case YAML::NodeType::Map: {
      py::dict out;
      for (const auto& kv : node) out[node_to_python(kv.first)] = node_to_python(kv.second);
      return out;
    }
  }
  return py::none();
}

/// A string that YAML reads back as the same string without quotes.
bool plain_safe(const std::string& s) {
  static const std::regex safe("[A-Za-z_][A-Za-z0-9_./-]*( [A-Za-z0-9_./-]+)*");
  if (!std::regex_match(s, safe)) return false;
  return py::isinstance<py::str>(plain_scalar(s));
}

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (unsigned char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        if (c < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\x%02x", c);
          out += buf;
        } else {
          out += static_cast<char>(c);
        }
    }
  }
  return out + "\"";
}

void append_yaml(std::string& out, py::handle value, int depth) {
  if (depth > 64) throw py::value_error("scenario value nested too deeply");
  if (value.is_none()) {
    out += "null";
    return;
  }
  if (PyBool_Check(value.ptr())) {
    out += value.ptr() == Py_True ? "true" : "false";
    return;
  }
  if (PyLong_Check(value.ptr())) {
    out += py::str(value).cast<std::string>();
    return;
  }
  if (PyFloat_Check(value.ptr())) {
    const double d = PyFloat_AsDouble(value.ptr());
    if (std::isnan(d)) {
      out += ".nan";
    } else if (std::isinf(d)) {
      out += d > 0 ? ".inf" : "-.inf";
    } else {
      out += py::repr(py::float_(d)).cast<std::string>();  // shortest text that reads back
    }
    return;
  }
  if (PyUnicode_Check(value.ptr())) {
    const std::string s = value.cast<std::string>();
    out += plain_safe(s) ? s : quoted(s);
    return;
  }
  // NumPy scalars and arrays: as the Python values they hold.
  if (py::hasattr(value, "dtype") && py::hasattr(value, "tolist")) {
    append_yaml(out, value.attr("tolist")(), depth + 1);
    return;
  }
  if (PyIndex_Check(value.ptr()) && !PySequence_Check(value.ptr())) {
    append_yaml(out, py::reinterpret_steal<py::object>(PyNumber_Index(value.ptr())), depth + 1);
    return;
  }
  if (PyMapping_Check(value.ptr()) && py::hasattr(value, "items")) {
    out += "{";
    bool first = true;
    for (py::handle item : value.attr("items")()) {
      py::tuple kv = py::reinterpret_borrow<py::tuple>(item);
      if (!PyUnicode_Check(kv[0].ptr())) {
        throw py::type_error("scenario map keys must be str, got " +
                             py::repr(kv[0]).cast<std::string>());
      }
      if (!first) out += ", ";
      first = false;
      const std::string key = kv[0].cast<std::string>();
      out += plain_safe(key) ? key : quoted(key);
      out += ": ";
      append_yaml(out, kv[1], depth + 1);
    }
    out += "}";
    return;
  }
  if (PyList_Check(value.ptr()) || PyTuple_Check(value.ptr()) ||
      (PySequence_Check(value.ptr()) && !PyBytes_Check(value.ptr()))) {
    out += "[";
    bool first = true;
    for (py::handle item : value) {
      if (!first) out += ", ";
      first = false;
      append_yaml(out, item, depth + 1);
    }
    out += "]";
    return;
  }
  if (PyNumber_Check(value.ptr())) {  // e.g. fractions, decimals: as a float
    append_yaml(out, py::float_(py::reinterpret_borrow<py::object>(value)), depth + 1);
    return;
  }
  throw py::type_error("cannot write " + py::repr(value).cast<std::string>() +
                       " into a scenario: use a number, bool, str, None, a list or a dict");
}

/// A ScenarioError with one diagnostic about the file as a whole.
[[noreturn]] void file_error(const std::string& file, const std::string& message) {
  fs::Diagnostic d;
  d.file = file;
  d.message = message;
  throw fs::ScenarioError({d});
}

/// YAML text without a value (nothing, comments only, `~`): what `fleetform run` refuses as "the
/// scenario is empty".
bool empty_yaml(const std::string& text) {
  try {
    const YAML::Node root = YAML::Load(text);
    return !root.IsDefined() || root.IsNull();
  } catch (const YAML::Exception&) {
    return false;  // from_yaml reports it
  }
}

/// A scenario file, or the built-in scenario of that name when no such file exists. A directory
/// and an empty file are refused as `fleetform run` refuses them (ScenarioDocument alone would
/// read both as an empty scenario: every key at its default).
fs::ScenarioDocument load_document(const std::string& name_or_path) {
  std::error_code ec;
  if (std::filesystem::is_directory(name_or_path, ec)) {
    file_error(name_or_path, "is a directory, not a scenario file");
  }
  std::ifstream in(name_or_path, std::ios::binary);
  if (!in) return fs::ScenarioDocument::load(name_or_path);  // a built-in, or why it cannot be read
  std::ostringstream text;
  text << in.rdbuf();
  fs::ScenarioDocument doc = fs::ScenarioDocument::from_yaml(text.str(), name_or_path);
  if (empty_yaml(text.str())) file_error(name_or_path, "the scenario is empty");
  return doc;
}

fs::ScenarioDocument load_argument(py::handle name_or_path) {
  return load_document(path_argument(name_or_path, "load: name_or_path"));
}

}  // namespace

std::string to_yaml_text(py::handle value) {
  std::string out;
  append_yaml(out, value, 0);
  return out;
}

py::object from_yaml_text(const std::string& yaml_text) {
  YAML::Node node;
  try {
    node = YAML::Load(yaml_text);
  } catch (const YAML::Exception&) {
    return py::str(yaml_text);
  }
  return node_to_python(node);
}

fs::ScenarioDocument scenario_argument(py::handle value, const std::string& what) {
  if (py::isinstance<fs::ScenarioDocument>(value)) return value.cast<fs::ScenarioDocument>();
  if (PyUnicode_Check(value.ptr()) || py::hasattr(value, "__fspath__")) {
    return load_document(path_argument(value, what));
  }
  throw py::type_error(what +
                       " must be a fleetform.Scenario, a built-in scenario name or the "
                       "path of a scenario file, got " +
                       describe(value));
}

namespace {

/// A key path argument ("robot.mass").
std::string key_argument(py::handle key) {
  if (!PyUnicode_Check(key.ptr())) {
    throw py::type_error("a scenario key path must be a str such as 'robot.mass', got " +
                         describe(key));
  }
  return key.cast<std::string>();
}

/// Where a Scenario comes from and how it is written out: load, from_yaml, to_yaml, copies, pickle.
void bind_scenario_text(py::class_<fs::ScenarioDocument>& cls) {
  cls.def(py::init<>(), "An empty scenario (every key at its default).")
      .def_static("load", &load_argument, py::arg("name_or_path"),
                  "A scenario file, or the built-in scenario of that name when no such file "
                  "exists (see :func:`builtins`). Raises ScenarioError when the file cannot be "
                  "read, is not YAML or is empty, or names a directory.")
      .def_static(
          "from_yaml",
          [](py::handle text, py::handle file) {
            return fs::ScenarioDocument::from_yaml(string_argument(text, "from_yaml: text"),
                                                   string_argument(file, "from_yaml: file"));
          },
          py::arg("text"), py::arg("file") = "<text>",
          "A scenario from YAML text; ``file`` names it in messages. Raises "
          "ScenarioError for a YAML syntax error (other problems are found by "
          ":meth:`validate` or when a Simulation is built).")
      .def("to_yaml", &fs::ScenarioDocument::to_yaml,
           "The scenario as YAML: only what was written or set (defaults are not filled in).")
      .def_property_readonly("file", &fs::ScenarioDocument::file,
                             "Where the scenario came from: ``builtin:<name>``, a path, or the "
                             "``file`` given to from_yaml.")
      .def(
          "copy", [](const fs::ScenarioDocument& d) { return fs::ScenarioDocument(d); },
          "An independent copy.")
      .def("__copy__", [](const fs::ScenarioDocument& d) { return fs::ScenarioDocument(d); })
      .def(
          "__deepcopy__",
          [](const fs::ScenarioDocument& d, py::handle) { return fs::ScenarioDocument(d); },
          py::arg("memo"))
      .def(py::pickle(
          [](const fs::ScenarioDocument& d) { return py::make_tuple(d.to_yaml(), d.file()); },
          [](py::tuple t) {
            return fs::ScenarioDocument::from_yaml(t[0].cast<std::string>(),
                                                   t[1].cast<std::string>());
          }))
      .def("__repr__", [](const fs::ScenarioDocument& d) {
        return "<fleetform.Scenario " + py::repr(py::str(d.file())).cast<std::string>() + ">";
      });
}

/// Reading values by key path: in, [], get, get_yaml.
void bind_scenario_reads(py::class_<fs::ScenarioDocument>& cls) {
  cls.def(
         "__contains__",
         [](const fs::ScenarioDocument& d, py::handle key) { return d.has(key_argument(key)); },
         py::arg("key"), "True when the key path addresses a value written in the scenario.")
      .def(
          "__getitem__",
          [](const fs::ScenarioDocument& d, py::handle key) {
            return from_yaml_text(d.get(key_argument(key)));
          },
          py::arg("key"),
          "The value at a key path as a Python value (float, int, str, bool, None, list, "
          "dict). Raises KeyPathError when the scenario holds no value there (a default that "
          "was not written: see :meth:`get`).")
      .def(
          "get",
          [](const fs::ScenarioDocument& d, py::handle key, py::object fallback) {
            const std::string path = key_argument(key);
            if (!d.has(path)) return fallback;
            return from_yaml_text(d.get(path));
          },
          py::arg("key"), py::arg("default") = py::none(),
          "The value at a key path, or ``default`` when it is not written in the scenario.")
      .def(
          "get_yaml",
          [](const fs::ScenarioDocument& d, py::handle key) { return d.get(key_argument(key)); },
          py::arg("key"),
          "The value at a key path as YAML flow text (``\"10.0\"``, ``\"[1.0, 2.0]\"``).");
}

/// Writing values by key path: []=, set_yaml, update.
void bind_scenario_writes(py::class_<fs::ScenarioDocument>& cls) {
  cls.def(
         "__setitem__",
         [](fs::ScenarioDocument& d, py::handle key, py::handle value) {
           const std::string path = key_argument(key);
           if (value.is_none()) {
             fs::split_key_path(path);  // a malformed path is still an error
             d.erase(path);
           } else {
             d.set(path, to_yaml_text(value));
           }
         },
         py::arg("key"), py::arg("value"),
         "Sets the value at a key path, creating the maps on the way. Values are written as "
         "YAML: numbers, bools, str, lists/tuples/NumPy arrays and dicts; None erases the "
         "key (it returns to its default). List entries "
         "must exist (``followers[3]`` needs four followers). Raises KeyPathError for a "
         "malformed path, an index out of range or a path through a non-map value.")
      .def(
          "set_yaml",
          [](fs::ScenarioDocument& d, py::handle key, py::handle yaml_value) {
            d.set(key_argument(key), string_argument(yaml_value, "set_yaml: yaml_value"));
          },
          py::arg("key"), py::arg("yaml_value"),
          "Sets the value at a key path from YAML text (``\"{count: 5, layout: ring}\"``).")
      .def(
          "update",
          [](fs::ScenarioDocument& d, py::object values, py::kwargs kwargs) {
            if (!values.is_none()) {
              if (!PyMapping_Check(values.ptr()) || !py::hasattr(values, "items")) {
                throw py::type_error("update: values must be a dict {key path: value}, got " +
                                     describe(values));
              }
              for (py::handle item : values.attr("items")()) {
                py::tuple kv = py::reinterpret_borrow<py::tuple>(item);
                d.set(key_argument(kv[0]), to_yaml_text(kv[1]));
              }
            }
            for (auto kv : kwargs) d.set(kv.first.cast<std::string>(), to_yaml_text(kv.second));
          },
          py::arg("values") = py::none(),
          "Sets several key paths at once: ``sc.update({\"robot.mass\": 12, \"seed\": 3})``. "
          "Keyword arguments work for keys without dots (``sc.update(duration=5)``).");
}

/// Removing values and checking the whole: del, erase, validate, resolved_yaml.
void bind_scenario_checks(py::class_<fs::ScenarioDocument>& cls) {
  cls.def(
         "__delitem__",
         [](fs::ScenarioDocument& d, py::handle key) {
           const std::string path = key_argument(key);
           if (!d.has(path)) throw fs::KeyPathError(path, "no value is written here");
           d.erase(path);
         },
         py::arg("key"),
         "Removes the value at a key path (it returns to its default). Raises KeyPathError "
         "when nothing is written there; :meth:`erase` does not.")
      .def(
          "erase", [](fs::ScenarioDocument& d, py::handle key) { d.erase(key_argument(key)); },
          py::arg("key"),
          "Removes the value at a key path (it returns to its default); no-op when absent.")
      .def(
          "validate",
          [](const fs::ScenarioDocument& d) {
            try {
              d.resolve();
            } catch (const fs::ScenarioError& e) {
              return e.diagnostics();
            }
            return std::vector<fs::Diagnostic>{};
          },
          "Every problem of the scenario as a list of Diagnostic (empty when it is valid). "
          "Lines and columns refer to :meth:`to_yaml`.")
      .def(
          "resolved_yaml", [](const fs::ScenarioDocument& d) { return fs::to_yaml(d.resolve()); },
          "The resolved scenario as YAML, every default filled in (what ``scenario.yaml`` of "
          "a run folder holds). Raises ScenarioError when the scenario is invalid.");
}

/// The module's functions: load, builtins, builtin_descriptions.
void bind_scenario_functions(py::module_& m) {
  m.def("load", &load_argument, py::arg("name_or_path"),
        "Loads a scenario: a file, or the built-in scenario of that name when no such file "
        "exists. Returns a :class:`Scenario`. Raises ScenarioError when it cannot be read (a "
        "directory, an empty file), TypeError when ``name_or_path`` is not a str or a path.");
  m.def(
      "builtins",
      [] {
        std::vector<std::string> names;
        for (const fs::BuiltinScenario& b : fs::builtin_scenarios()) names.push_back(b.name);
        return names;
      },
      "Names of the built-in scenarios (``fleetform.load(name)`` loads one).");
  m.def(
      "builtin_descriptions",
      [] {
        py::dict out;
        for (const fs::BuiltinScenario& b : fs::builtin_scenarios()) {
          out[py::str(b.name)] = b.description;
        }
        return out;
      },
      "The built-in scenarios as a dict: name -> one-line description.");
}

}  // namespace

void bind_scenario(py::module_& m) {
  py::class_<fs::ScenarioDocument> cls(m, "Scenario", R"doc(
A scenario as its author wrote it, addressed by key paths.

Key paths name values as in the scenario file: ``"robot.mass"``, ``"control.dynamic.type"``,
``"followers[1].start"``, ``"leader.slam.sensor.range"``. Setting ``robot.mass`` changes the
default of every robot that does not override it, exactly as editing the file would. Only what is
written (or set) is stored; defaults are filled in by :meth:`resolved_yaml` and when a
:class:`Simulation` is built, which also apply every check of a scenario file.

    sc = fleetform.load("paper-fig5a")
    sc["robot.mass"] = 12.0
    sc["control.dynamic"] = {"type": "pd", "k4": [120, 60]}
    print(sc["robot.mass"], sc.validate())
)doc");
  bind_scenario_text(cls);
  bind_scenario_reads(cls);
  bind_scenario_writes(cls);
  bind_scenario_checks(cls);
  bind_scenario_functions(m);
}

}  // namespace fleetform::python
