// step_fleet: fleetform used as a library. Registers a controller of its own, gives it to the first
// follower of the built-in scenario paper-fig5a, steps the fleet in memory and prints a few robot
// states and the metrics. It writes no file.
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <utility>

#include "fleetform/fleetform.hpp"

namespace fc = fleetform::control;
namespace fsim = fleetform::sim;

// Proportional on the body-velocity error (the "D" of the position loop), torques saturated:
// tau = clamp(B^-1 gain (v_c - v), -limit, limit).
class SaturatedPd final : public fc::DynamicController {
 public:
  SaturatedPd(const fc::ControllerParams& p, const fc::ControllerModel& model)
      : gain_(fc::number_param(p, "gain")),
        limit_(fc::number_param(p, "limit")),
        b_inv_(fleetform::model::input_matrix_inverse(model.wheel_radius, model.half_track)) {}
  fc::ControlOutput compute(const fc::ControlInput& in) override {
    const fleetform::Vec2 error = in.command.velocity - fleetform::Vec2(in.state.v, in.state.omega);
    fc::ControlOutput out;
    out.wheel_torques = (b_inv_ * (gain_ * error)).cwiseMax(-limit_).cwiseMin(limit_);
    return out;
  }

 private:
  double gain_, limit_;
  fleetform::Mat2 b_inv_;
};

int main() {
  fc::register_controller(
      "saturated_pd",
      [](const fc::ControllerParams& p, const fc::ControllerModel& model, std::uint64_t) {
        return std::make_unique<SaturatedPd>(p, model);
      },
      {{"gain", 80.0}, {"limit", 5.0}},  // N s/m, N m
      [](const fc::ControllerParams& p, fleetform::ConfigErrors& errors) {
        fleetform::require(errors, fc::number_param(p, "gain") > 0.0, "gain", "must be > 0");
        fleetform::require(errors, fc::number_param(p, "limit") > 0.0, "limit", "must be > 0");
      });

  fleetform::scenario::Scenario sc = fleetform::scenario::load_scenario("paper-fig5a");
  sc.duration = 40.0;
  sc.followers[0].control.dynamic = fc::dynamic_controller_config("saturated_pd");
  sc.followers[0].control.dynamic.params["gain"] = 120.0;

  fsim::Simulation sim(std::move(sc));  // validates the scenario: throws ScenarioError if bad
  for (double t : {10.0, 20.0, 40.0}) {
    const fsim::Status status = sim.advance_to(t);
    std::printf("t = %.1f s (%s)\n", sim.time_s(),
                std::string(fleetform::to_string(status)).c_str());
    for (const fsim::RobotView& r : sim.robots()) {
      std::printf("  %-12s %-14s x = %7.3f  y = %7.3f  theta = %6.3f\n", r.name.c_str(),
                  r.controller.c_str(), r.state.x, r.state.y, r.state.theta);
    }
  }

  const fsim::Metrics m = sim.metrics();
  if (m.formation) {
    if (m.formation->time_to_formation_s) {
      std::printf("time to formation: %.2f s\n", *m.formation->time_to_formation_s);
    } else {
      std::printf("time to formation: not reached\n");
    }
    std::printf("radius error (rms): %.4f m\n", m.formation->radius_error_rms_m);
    std::printf("collisions: %d\n", m.formation->collisions);
  }
  std::printf("tracking error (rms): %.4f m\n", m.tracking.rms_m);
  return m.diverged ? 3 : 0;
}
