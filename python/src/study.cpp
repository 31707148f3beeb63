// Studies: fleetform._fleetform._sweep runs a study (study::run_study) into a folder; the package's
// sweep() (python/fleetform/_study.py) reads its results.csv. The study runs on its own threads
// while the calling thread, without the GIL, checks for Ctrl-C every 50 ms.
#include "fleetform/study/study.hpp"

#include <chrono>
#include <future>
#include <limits>

#include "arguments.hpp"
#include "common.hpp"

namespace fleetform::python {
namespace {

namespace st = fleetform::study;

st::Study as_study(py::handle study) {
  if (PyDict_Check(study.ptr()) || (!PyUnicode_Check(study.ptr()) && py::hasattr(study, "items"))) {
    return st::parse_study(to_yaml_text(study), "<dict>");
  }
  if (!PyUnicode_Check(study.ptr()) && !py::hasattr(study, "__fspath__")) {
    throw py::type_error(
        "sweep: study must be a study file, a built-in study name or a dict with "
        "the keys of a study file, got " +
        describe(study));
  }
  return st::load_study(path_argument(study, "sweep: study"));
}

py::dict sweep(py::handle study_arg, py::handle output_dir, py::handle jobs, py::handle resume) {
  st::StudyOptions options;
  options.jobs =
      static_cast<int>(integer_argument(jobs, "sweep: jobs", 0, std::numeric_limits<int>::max()));
  options.resume = bool_argument(resume, "sweep: resume");
  options.output_dir = path_argument(output_dir, "sweep: output_dir");
  const st::Study study = as_study(study_arg);
  std::atomic<bool> stop{false};
  options.stop = &stop;

  py::object interrupt;
  st::StudyResult result;
  {
    py::gil_scoped_release release;
    std::future<st::StudyResult> running =
        std::async(std::launch::async, [&] { return st::run_study(study, options); });
    while (running.wait_for(std::chrono::milliseconds(50)) != std::future_status::ready) {
      py::gil_scoped_acquire gil;
      if (!interrupt && PyErr_CheckSignals() != 0) {
        interrupt = fetch_error();
        stop.store(true);
      }
    }
    try {
      result = running.get();  // rethrows what run_study threw (with the GIL back, on unwinding)
    } catch (const st::PlanningStopped&) {
      // Stopped by the Ctrl-C caught above: Python sees the KeyboardInterrupt, not the stop.
      if (!interrupt) throw;
    }
  }
  if (interrupt) raise_exception(std::move(interrupt));

  py::dict out;
  out["output_dir"] = options.output_dir.string();
  out["name"] = study.name;
  out["runs"] = result.plan.runs.size();
  out["finished"] = result.records.size();
  out["failed"] = result.failed;
  out["resumed"] = result.resumed;
  out["interrupted"] = result.interrupted;
  out["parameter_keys"] = result.plan.parameter_keys;
  return out;
}

}  // namespace

void bind_study(py::module_& m) {
  m.attr("HAVE_STUDY") = true;
  m.def("_sweep", &sweep, py::arg("study"), py::arg("output_dir"), py::arg("jobs") = 0,
        py::arg("resume") = false,
        "Runs a study (file, built-in name or dict) into output_dir: study.yaml, results.csv, "
        "summary.csv, summary.json (no figures). Returns a dict: output_dir, name, runs, "
        "finished, failed, resumed, interrupted, parameter_keys. Use fleetform.sweep().");
  m.def(
      "builtin_studies",
      [] {
        py::dict out;
        for (const st::BuiltinStudy& b : st::builtin_studies()) out[py::str(b.name)] = b.description;
        return out;
      },
      "The built-in studies as a dict: name -> one-line description (fleetform.sweep(name) runs "
      "one).");
}

}  // namespace fleetform::python
