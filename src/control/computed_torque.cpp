#include "control/builtins.hpp"

namespace fleetform::control {
namespace {

// `computed_torque` (oracle, docs/design.md §3.2): exact feedback linearisation with the nominal
// model, tau = B_bar^-1 (M_bar (v_c' + K4' e_c) + V_bar(v) v + F_bar(v)). With a correct model
// the velocity error obeys e_c' = -K4' e_c (up to the disturbance, which it does not know).
class ComputedTorqueController final : public DynamicController {
 public:
  ComputedTorqueController(const ControllerParams& params, const ControllerModel& model)
      : k4_(vec2_param(params, "k4")),
        nominal_(model.nominal),
        b_inv_(model::input_matrix_inverse(model.wheel_radius, model.half_track)) {}

  ControlOutput compute(const ControlInput& input) override {
    const double v = input.state.v, w = input.state.omega;
    const Vec2 e_c = input.command.velocity - Vec2(v, w);
    const Mat2 m_bar = model::reduced_inertia(nominal_, input.t_s);
    const Vec2 coriolis = model::coriolis_force(nominal_, input.t_s, v, w);
    const Vec2 friction(model::friction(nominal_.friction, v),
                        model::friction(nominal_.friction, w));
    ControlOutput out;
    out.wheel_torques = b_inv_ * (m_bar * (input.command.acceleration + k4_.cwiseProduct(e_c)) +
                                  coriolis + friction);
    return out;
  }

 private:
  Vec2 k4_;
  model::RobotParams nominal_;
  Mat2 b_inv_;
};

}  // namespace

ControllerDefinition computed_torque_definition() {
  ControllerDefinition d;
  d.name = "computed_torque";
  d.description = "oracle: feedback linearisation with the nominal model (control.nominal)";
  d.defaults["k4"] = vec2_value(10.0, 10.0);  // 1/s, K4' of e_c' = -K4' e_c
  d.validate = [](const ControllerParams& p, ConfigErrors& errors) {
    require_positive_gains(p, "k4", "1/s", errors);
  };
  d.factory = [](const ControllerParams& p, const ControllerModel& model, std::uint64_t) {
    return std::make_unique<ComputedTorqueController>(p, model);
  };
  return d;
}

}  // namespace fleetform::control
