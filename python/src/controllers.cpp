// Python code inside a run: user controllers (a Python callable as a control::DynamicController)
// and the Ctrl-C check of long stepping calls. Both take the GIL for their Python part only.
#include <cmath>
#include <limits>
#include <string>

#include "arguments.hpp"
#include "common.hpp"
#include "session.hpp"

namespace fleetform::python {
namespace {

PyTypeObject* g_state_type = nullptr;    // fleetform.ControllerState
PyTypeObject* g_command_type = nullptr;  // fleetform.Command

PyStructSequence_Field g_state_fields[] = {
    {"x", "x of the axle centre (m)"},
    {"y", "y of the axle centre (m)"},
    {"theta", "heading (rad)"},
    {"v", "forward speed (m/s)"},
    {"omega", "turn rate (rad/s)"},
    {nullptr, nullptr}};
PyStructSequence_Desc g_state_desc = {
    "fleetform.ControllerState",
    "What a Python controller knows of its robot at one control tick: its pose estimate "
    "(x, y, theta) and its encoder velocities (v, omega). A tuple with named fields.",
    g_state_fields, 5};

PyStructSequence_Field g_command_fields[] = {
    {"v_c", "commanded forward speed (m/s)"},
    {"w_c", "commanded turn rate (rad/s)"},
    {"v_c_dot", "its time derivative (m/s^2)"},
    {"w_c_dot", "its time derivative (rad/s^2)"},
    {nullptr, nullptr}};
PyStructSequence_Desc g_command_desc = {
    "fleetform.Command",
    "The kinematic law's command at one control tick: the body velocity (v_c, w_c) the robot "
    "should have and its time derivative (v_c_dot, w_c_dot). A tuple with named fields.",
    g_command_fields, 4};

PyObject* new_sequence(PyTypeObject* type, std::initializer_list<double> values) {
  PyObject* out = PyStructSequence_New(type);
  if (!out) return nullptr;
  Py_ssize_t i = 0;
  for (double v : values) {
    PyObject* item = PyFloat_FromDouble(v);
    if (!item) {
      Py_DECREF(out);
      return nullptr;
    }
    PyStructSequence_SetItem(out, i++, item);  // steals item
  }
  return out;
}

/// numpy.ndarray, looked up when the module is imported (bind_controllers).
PyObject* g_ndarray_type = nullptr;

/// Item `i` of a sequence as a double, when it is a real number (see is_real_number).
bool real_item(PyObject* sequence, Py_ssize_t i, double& out) {
  py::object item = py::reinterpret_steal<py::object>(PySequence_GetItem(sequence, i));
  if (!item || !is_real_number(item)) return false;
  out = PyFloat_AsDouble(item.ptr());
  return !(out == -1.0 && PyErr_Occurred());
}

/// The two numbers a controller returned: a sequence (list, tuple, ...; not str or bytes) of
/// exactly two real numbers, or a NumPy array of shape (2,) with a real dtype. Anything else is
/// refused: a set or a dict has no order of its own (a set of two torques can come back swapped),
/// a generator is used up by reading it, and a bool is not a torque. False when `result` is not
/// of that form (any Python error raised while looking is cleared).
bool two_numbers(PyObject* result, double& a, double& b) {
  bool ok = false;
  const bool plain = PyTuple_Check(result) || PyList_Check(result);  // the usual case, first
  if (!plain && g_ndarray_type && PyObject_IsInstance(result, g_ndarray_type) == 1) {
    const py::array array = py::reinterpret_borrow<py::array>(result);
    const char kind = array.dtype().kind();
    ok = array.ndim() == 1 && array.shape(0) == 2 && (kind == 'f' || kind == 'i' || kind == 'u') &&
         real_item(result, 0, a) && real_item(result, 1, b);
  } else if (plain || (!PyUnicode_Check(result) && !PyBytes_Check(result) &&
                       !PyByteArray_Check(result) && PySequence_Check(result))) {
    ok = PySequence_Size(result) == 2 && real_item(result, 0, a) && real_item(result, 1, b);
  }
  if (PyErr_Occurred()) PyErr_Clear();
  return ok;
}

class PythonController final : public control::DynamicController {
 public:
  PythonController(py::object fn, bool sets_velocity, std::shared_ptr<Session> session,
                   std::size_t robot, std::string robot_name)
      : fn_(std::move(fn)),
        sets_velocity_(sets_velocity),
        session_(std::move(session)),
        robot_(robot),
        robot_name_(std::move(robot_name)) {}

  ~PythonController() override {
    if (!Py_IsInitialized()) {  // the interpreter is gone: nothing left to release
      fn_.release();
      return;
    }
    py::gil_scoped_acquire gil;
    fn_ = py::object();
    session_.reset();
  }

  bool sets_velocity() const override { return sets_velocity_; }
  // The calls hold the GIL, so the simulation's workers could not run them side by side anyway,
  // and a worker would need a Python thread state of its own (one left behind per worker and
  // simulation, as it was): the simulation calls this on its stepping thread, in robot order.
  bool thread_safe() const override { return false; }

  control::ControlOutput compute(const control::ControlInput& in) override {
    // On the thread that steps the simulation (thread_safe() is false), a Python thread: the
    // GIL is taken with its own thread state, none is made for the call.
    py::gil_scoped_acquire gil;
    if (session_->error) return {};  // the run is stopping: hold still until it does
    try {
      return call(in);
    } catch (py::error_already_set& e) {
      e.restore();
    } catch (const std::exception& e) {
      PyErr_SetString(PyExc_RuntimeError, e.what());
    }
    fail(in.t_s);
    return {};
  }

 private:
  /// One call of fn with the GIL held; on a Python error, fail() and zero output.
  control::ControlOutput call(const control::ControlInput& in) {
    control::ControlOutput out;
    PyObject* args[3] = {
        PyFloat_FromDouble(in.t_s),
        new_sequence(g_state_type,
                     {in.state.x, in.state.y, in.state.theta, in.state.v, in.state.omega}),
        new_sequence(g_command_type, {in.command.velocity.x(), in.command.velocity.y(),
                                      in.command.acceleration.x(), in.command.acceleration.y()})};
    PyObject* result = nullptr;
    if (args[0] && args[1] && args[2]) result = PyObject_Vectorcall(fn_.ptr(), args, 3, nullptr);
    for (PyObject* a : args) Py_XDECREF(a);
    if (!result) {
      fail(in.t_s);
      return out;
    }
    double a = 0.0, b = 0.0;
    const bool ok = two_numbers(result, a, b);
    if (!ok) {
      PyErr_Format(PyExc_TypeError,
                   "the Python controller of robot %zu ('%s') returned %s: expected two numbers "
                   "%s, as a list or tuple of two real numbers or a NumPy array of shape (2,)",
                   robot_, robot_name_.c_str(), describe(py::handle(result)).c_str(),
                   sets_velocity_ ? "(v, omega)" : "(tau_r, tau_l)");
    }
    Py_DECREF(result);
    if (!ok) {
      fail(in.t_s);
      return out;
    }
    if (!std::isfinite(a) || !std::isfinite(b)) {
      // The engine saturates torques, which would turn +-inf into the torque limit and hide it:
      // hand it NaN instead, which passes through the saturation, so that the run diverges
      // ("robot '...' produced a non-finite command") as for any controller.
      a = b = std::numeric_limits<double>::quiet_NaN();
    }
    if (sets_velocity_) {
      out.velocity = Vec2(a, b);
    } else {
      out.wheel_torques = Vec2(a, b);
    }
    return out;
  }

  /// The Python error indicator is set: keep the exception and stop the run.
  void fail(double t_s) {
    py::object error = fetch_error();
    std::string reason;
    if (PyErr_GivenExceptionMatches(error.ptr(), PyExc_KeyboardInterrupt)) {
      reason = "interrupted";
    } else {
      char when[64];
      std::snprintf(when, sizeof when, "%g", t_s);
      reason = "the Python controller of robot " + std::to_string(robot_) + " ('" + robot_name_ +
               "') raised at t = " + when + " s:\n" + format_exception(error);
      while (!reason.empty() && reason.back() == '\n') reason.pop_back();
      if (py::hasattr(error, "add_note")) {  // Python >= 3.11: say where it happened
        error.attr("add_note")("fleetform: raised by the Python controller of robot " +
                               std::to_string(robot_) + " ('" + robot_name_ + "') at t = " +
                               when + " s; the simulation is stopped");
      }
    }
    session_->fail(std::move(error), reason);
  }

  py::object fn_;
  bool sets_velocity_;
  std::shared_ptr<Session> session_;
  std::size_t robot_;
  std::string robot_name_;
};

}  // namespace

void Session::fail(py::object exception, const std::string& reason) {
  if (error) return;  // the first one is the cause
  error = std::move(exception);
  if (stop_at_log_tick) {
    pending_stop = reason;
  } else if (simulation) {
    simulation->request_stop(reason);
  }
}

void Session::raise_if_failed() {
  if (!error) return;
  py::object e = std::move(error);
  error = py::object();
  raise_exception(std::move(e));
}

void SignalWatch::on_tick(const sim::Simulation& simulation) {
  poll();
  Session& s = *session_;
  if (!s.pending_stop.empty() && simulation.is_log_tick() && s.simulation) {
    s.simulation->request_stop(s.pending_stop);
    s.pending_stop.clear();
  }
}

void SignalWatch::poll() {
  const auto now = std::chrono::steady_clock::now();
  if (now < next_) return;
  next_ = now + period_;
  py::gil_scoped_acquire gil;
  if (PyErr_CheckSignals() != 0) {
    py::object error = fetch_error();
    const bool interrupt = PyErr_GivenExceptionMatches(error.ptr(), PyExc_KeyboardInterrupt);
    session_->fail(error, interrupt ? "interrupted"
                                    : "a signal handler raised " +
                                          py::repr(error).cast<std::string>());
  }
}

std::unique_ptr<control::DynamicController> make_python_controller(
    py::object fn, bool sets_velocity, std::shared_ptr<Session> session, std::size_t robot,
    std::string robot_name) {
  return std::make_unique<PythonController>(std::move(fn), sets_velocity, std::move(session),
                                            robot, std::move(robot_name));
}

void bind_controllers(py::module_& m) {
  g_state_type = PyStructSequence_NewType(&g_state_desc);
  g_command_type = PyStructSequence_NewType(&g_command_desc);
  if (!g_state_type || !g_command_type) throw py::error_already_set();
  g_ndarray_type = py::object(py::module_::import("numpy").attr("ndarray")).release().ptr();
  // The types live as long as the process (the module keeps a reference, and so does this file).
  m.attr("ControllerState") = py::reinterpret_borrow<py::object>(reinterpret_cast<PyObject*>(g_state_type));
  m.attr("Command") = py::reinterpret_borrow<py::object>(reinterpret_cast<PyObject*>(g_command_type));
}

}  // namespace fleetform::python
