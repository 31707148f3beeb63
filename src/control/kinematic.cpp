#include "control/builtins.hpp"

namespace fleetform::control {
namespace {

// `kinematic` (docs/design.md §3.2): no dynamics at all, the robot's body velocity is set to the
// command instantly (v = v_c) -- the idealised robot of kinematic simulators. The simulation loop
// honours sets_velocity(); no torque is produced.
class KinematicController final : public DynamicController {
 public:
  ControlOutput compute(const ControlInput& input) override {
    ControlOutput out;
    out.velocity = input.command.velocity;
    return out;
  }
  bool sets_velocity() const override { return true; }
};

}  // namespace

ControllerDefinition kinematic_definition() {
  ControllerDefinition d;
  d.name = "kinematic";
  d.description = "no dynamics: the body velocity follows the command instantly (v = v_c)";
  d.factory = [](const ControllerParams&, const ControllerModel&, std::uint64_t) {
    return std::make_unique<KinematicController>();
  };
  return d;
}

}  // namespace fleetform::control
