#include "control/pd.hpp"

namespace fleetform::control {
namespace {

// `pd` (docs/design.md §3.2): tau = B_bar^-1 K4 e_c, e_c = v_c - v. The "D" of the outer
// position loop; on the velocity it is a pure proportional law, with no model at all.
class PdController final : public DynamicController {
 public:
  PdController(const DynamicControllerConfig& config, const ControllerModel& model)
      : k4_(config.k4), b_inv_(model::input_matrix_inverse(model.wheel_radius, model.half_track)) {}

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

std::unique_ptr<DynamicController> make_pd_controller(const DynamicControllerConfig& config,
                                                      const ControllerModel& model, std::uint64_t) {
  return std::make_unique<PdController>(config, model);
}

}  // namespace fleetform::control
