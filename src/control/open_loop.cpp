#include "control/builtins.hpp"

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

ControllerDefinition open_loop_definition() {
  ControllerDefinition d;
  d.name = "open_loop";
  d.description = "constant wheel torques (system identification, model checks)";
  d.defaults["torques"] = vec2_value(0.0, 0.0);  // N m (tau_R, tau_L)
  d.validate = [](const ControllerParams& p, ConfigErrors& errors) {
    require(errors, vec2_param(p, "torques").allFinite(), "torques",
            "open-loop torques must be finite");
  };
  d.factory = [](const ControllerParams& p, const ControllerModel&, std::uint64_t) {
    return std::make_unique<OpenLoopController>(vec2_param(p, "torques"));
  };
  return d;
}

}  // namespace fleetform::control
