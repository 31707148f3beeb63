#include "control/open_loop.hpp"

namespace fleetform::control {
namespace {

// `open_loop`: constant wheel torques from the scenario, for system identification and model
// checks (docs/design.md §3.2). Ignores the command entirely.
class OpenLoopController final : public DynamicController {
 public:
  explicit OpenLoopController(const Vec2& torques) : torques_(torques) {}
  ControlOutput compute(const ControlInput&) override {
    ControlOutput out;
    out.wheel_torques = torques_;
    return out;
  }

 private:
  Vec2 torques_;
};

}  // namespace

std::unique_ptr<DynamicController> make_open_loop_controller(const DynamicControllerConfig& config,
                                                             const ControllerModel&,
                                                             std::uint64_t) {
  return std::make_unique<OpenLoopController>(config.open_loop_torques);
}

}  // namespace fleetform::control
