#pragma once
// Shared helpers for the simulation tests: run a scenario from YAML text into a fresh folder.
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "fleetform/scenario/scenario.hpp"
#include "fleetform/sim/run.hpp"
#include "fleetform/sim/simulation.hpp"
#include "test_files.hpp"

namespace fleetform::testing {

/// A finished run as the tests read it: the typed result, and metrics.json as written to disk.
struct TestRun {
  sim::RunResult result;
  bool diverged = false;
  std::string message;
  double stopped_at_s = 0.0;
  nlohmann::ordered_json metrics;  // parsed from the metrics.json file the run wrote
};

inline TestRun run_quiet(const scenario::Scenario& sc, const std::filesystem::path& dir,
                         const sim::SimulationOptions& simulation = {}) {
  sim::RunOptions options;
  options.output_dir = dir;
  options.simulation = simulation;
  TestRun run;
  run.result = sim::run_scenario(sc, options);
  run.diverged = run.result.diverged();
  run.message = run.result.message;
  run.stopped_at_s = run.result.stopped_at_s;
  std::ifstream in(dir / "metrics.json", std::ios::binary);
  run.metrics = nlohmann::ordered_json::parse(in);
  return run;
}

/// Everything observable of a run, as bytes: at every log tick every robot view and the
/// formation and SLAM quality; at the end the metrics (wall time aside) and the stop reason.
class ByteCapture final : public sim::Observer {
 public:
  void on_log(const sim::Simulation& sim) override {
    put(sim.time_s());
    for (const sim::RobotView& v : sim.robots()) {
      bytes += v.name + v.controller;
      put(v.state.x, v.state.y, v.state.theta, v.state.v, v.state.omega);
      put(v.control_point.x(), v.control_point.y(), v.desired_point.x(), v.desired_point.y());
      put(v.desired_velocity.x(), v.desired_velocity.y(), v.torques.x(), v.torques.y());
      if (v.weight_norms) put(v.weight_norms->w, v.weight_norms->v);
      if (v.has_estimate) {
        put(v.estimate.x(), v.estimate.y(), v.estimate.z());
        for (int k = 0; k < 9; ++k) put(v.estimate_covariance(k));
      }
    }
    if (const auto f = sim.formation_tick()) {
      put(f->radius_error_rms_m, f->radius_error_max_m, f->spacing_error_max_m,
          f->min_robot_distance_m);
    }
    put(sim.slam_nees());
  }
  std::string bytes;

 private:
  template <class... D>
  void put(D... values) {
    for (double d : {static_cast<double>(values)...}) {
      char raw[sizeof d];
      std::memcpy(raw, &d, sizeof d);
      bytes.append(raw, sizeof raw);
    }
  }
};

/// What a run ends with, as bytes: the metrics (wall time aside) and the stop reason.
inline std::string final_bytes(const sim::Simulation& sim) {
  sim::Metrics m = sim.metrics();
  m.wall_time_s = 0.0;
  return sim::to_json(m) + sim.stop_reason();
}

/// What ByteCapture records of a whole run of `sc` on `threads` threads; `after` (if given)
/// sees the finished simulation. Tests compare the bytes of 1 and 2 threads.
inline std::string run_bytes(const scenario::Scenario& sc, int threads,
                             const std::function<void(const sim::Simulation&)>& after = {}) {
  sim::SimulationOptions options;
  options.threads = threads;
  sim::Simulation sim(sc, options);
  ByteCapture capture;
  sim.add_observer(capture);
  sim.run();
  if (after) after(sim);
  return capture.bytes;
}

inline bool sanitizer_build() {
  return std::getenv("FLEETFORM_SANITIZER_BUILD") != nullptr;
}

}  // namespace fleetform::testing
