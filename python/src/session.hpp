#pragma once
// What a stepping call shares with the Python code it runs (user controllers) and with Ctrl-C:
// the first Python exception raised while the GIL was released, and how to stop the run.
//
// Stepping calls release the GIL; Python controllers and the signal check take it back. When one
// of them raises (a controller's error, KeyboardInterrupt), the exception is kept here, the run is
// asked to stop, and the stepping call raises it once the GIL is its own again.
#include <atomic>
#include <chrono>
#include <cstddef>
#include <memory>
#include <string>

#include "common.hpp"
#include "fleetform/control/dynamic_controller.hpp"
#include "fleetform/sim/simulation.hpp"

namespace fleetform::python {

struct Session {
  /// The simulation to stop (request_stop).
  sim::Simulation* simulation = nullptr;
  /// fleetform.run: a stop waits for the next log tick, so that every file of the run ends on the
  /// same time (as `fleetform run` does); Simulation stops at the next control tick.
  bool stop_at_log_tick = false;
  std::string pending_stop;  // the reason of a stop that waits for the next log tick
  /// The first exception raised during the current stepping call (touched with the GIL held).
  py::object error;

  /// Keeps the first exception and asks the run to stop with `reason`. GIL held.
  void fail(py::object exception, const std::string& reason);
  /// Raises the kept exception, if any (GIL held).
  void raise_if_failed();
};

/// Checks for Ctrl-C (PyErr_CheckSignals, with the GIL) at most every `period` of wall time,
/// after control ticks. A pending KeyboardInterrupt (or whatever a Python signal handler raised)
/// goes to the session, which stops the run.
class SignalWatch final : public sim::Observer {
 public:
  explicit SignalWatch(std::shared_ptr<Session> session,
                       std::chrono::milliseconds period = std::chrono::milliseconds(50))
      : session_(std::move(session)), period_(period) {}
  void on_tick(const sim::Simulation& simulation) override;
  void poll();

 private:
  std::shared_ptr<Session> session_;
  std::chrono::milliseconds period_;
  std::chrono::steady_clock::time_point next_{};
};

/// A dynamic controller written in Python: fn(t, state, command) -> (tau_r, tau_l), or with
/// `sets_velocity` -> (v, omega) for the ideal robot.
std::unique_ptr<control::DynamicController> make_python_controller(
    py::object fn, bool sets_velocity, std::shared_ptr<Session> session, std::size_t robot,
    std::string robot_name);

}  // namespace fleetform::python
