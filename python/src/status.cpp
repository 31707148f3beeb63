// The status enums of the Python package (see status.hpp). Status's members are generated from
// EnumNames<sim::Status>, so they are the spellings of the C++ library (metrics, messages).
#include "status.hpp"

#include <array>
#include <string_view>

namespace fleetform::python {
namespace {

// enum.StrEnum (Python >= 3.11), or the same thing built from str and enum.Enum before it.
constexpr const char* kEnumBaseSource = R"PY(
import enum

if hasattr(enum, "StrEnum"):
    NamedEnum = enum.StrEnum
else:
    class NamedEnum(str, enum.Enum):
        def __str__(self):
            return self.value

        __format__ = str.__format__
)PY";

// The spellings of study::RunStatus in results.csv, in the order of the C++ enum.
constexpr std::array<std::string_view, 4> kRunStatusNames = {"ok", "diverged", "failed", "stopped"};

/// The members of fleetform.Status, indexed by the position of the value in EnumNames.
std::array<PyObject*, EnumNames<sim::Status>::values.size()> g_status_members{};

template <class Names>
py::object make_enum(py::handle base, const char* name, const Names& names, const char* doc) {
  py::list members;
  for (std::string_view n : names)
    members.append(py::make_tuple(py::str(n.data(), n.size()), py::str(n.data(), n.size())));
  py::object type =
      base(name, members, py::arg("module") = "fleetform", py::arg("qualname") = name);
  type.attr("__doc__") = doc;
  return type;
}

}  // namespace

py::object status_object(sim::Status status) {
  const auto& values = EnumNames<sim::Status>::values;
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (values[i].first == status) return py::reinterpret_borrow<py::object>(g_status_members[i]);
  }
  throw std::logic_error("a sim::Status without a name");
}

void bind_status(py::module_& m) {
  py::dict scope;
  scope["__builtins__"] = py::module_::import("builtins");
  scope["__name__"] = "fleetform";
  py::exec(kEnumBaseSource, scope);
  const py::object base = scope["NamedEnum"];

  std::array<std::string_view, EnumNames<sim::Status>::values.size()> status_names{};
  for (std::size_t i = 0; i < status_names.size(); ++i) {
    status_names[i] = EnumNames<sim::Status>::values[i].second;
  }
  const py::object status = make_enum(
      base, "Status", status_names,
      "How a simulation stands: ``running`` (more ticks to go), ``finished`` (the duration was "
      "reached), ``diverged`` (a command or a state became non-finite; see ``stop_reason``) or "
      "``stopped`` (request_stop, Ctrl-C, a Python controller that raised). A str enum: "
      "``Status.finished == \"finished\"`` and ``str(Status.finished) == \"finished\"``.");
  for (std::size_t i = 0; i < status_names.size(); ++i) {
    // Kept for the life of the process, as the module keeps the type.
    py::object member = status.attr(py::str(status_names[i].data(), status_names[i].size()));
    g_status_members[i] = member.release().ptr();
  }
  m.attr("Status") = status;
  m.attr("RunStatus") = make_enum(
      base, "RunStatus", kRunStatusNames,
      "How one run of a study ended, the ``status`` column of results.csv: ``ok`` (finished), "
      "``diverged``, ``failed`` (the run could not be built or raised; see ``message``) or "
      "``stopped`` (the study was interrupted). A str enum, like :class:`Status`.");
}

}  // namespace fleetform::python
