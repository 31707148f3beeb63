#include "control/builtins.hpp"

namespace fleetform::control {
namespace {

// `pd` (docs/design.md §3.2): tau = B_bar^-1 K4 e_c, e_c = v_c - v. The "D" of the outer
// position loop; on the velocity it is a pure proportional law, with no model at all.
class PdController final : public DynamicController {
 public:
  PdController(const ControllerParams& params, const ControllerModel& model)
      : k4_(vec2_param(params, "k4")),
        b_inv_(model::input_matrix_inverse(model.wheel_radius, model.half_track)) {}

  ControlOutput compute(const ControlInput& input) override {
    const Vec2 e_c = input.command.velocity - Vec2(input.state.v, input.state.omega);
    ControlOutput out;
    out.wheel_torques = b_inv_ * k4_.cwiseProduct(e_c);
    return out;
  }

 private:
  Vec2 k4_;
  Mat2 b_inv_;
};

}  // namespace

ControllerDefinition pd_definition() {
  ControllerDefinition d;
  d.name = "pd";
  d.description = "proportional on the velocity error, no model: tau = B^-1 K4 (v_c - v)";
  d.defaults["k4"] = vec2_value(100.0, 50.0);  // N s/m, N m s/rad
  d.validate = [](const ControllerParams& p, ConfigErrors& errors) {
    require_positive_gains(p, "k4", "(N s/m, N m s/rad)", errors);
  };
  d.factory = [](const ControllerParams& p, const ControllerModel& model, std::uint64_t) {
    return std::make_unique<PdController>(p, model);
  };
  return d;
}

}  // namespace fleetform::control
