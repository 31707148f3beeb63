#include "control/kinematic.hpp"

namespace fleetform::control {
namespace {

// `kinematic` (docs/design.md §3.2): no dynamics at all, the robot's body velocity is set to the
// command instantly (v = v_c) -- the idealised robot of kinematic simulators. The simulation loop
// honours ControlOutput::sets_velocity; no torque is produced.
class KinematicController final : public DynamicController {
 public:
  ControlOutput compute(const ControlInput& input) override {
    ControlOutput out;
    out.sets_velocity = true;
    out.velocity = input.command.velocity;
    return out;
  }
};

}  // namespace

std::unique_ptr<DynamicController> make_kinematic_controller(const DynamicControllerConfig&,
                                                             const ControllerModel&,
                                                             std::uint64_t) {
  return std::make_unique<KinematicController>();
}

}  // namespace fleetform::control
