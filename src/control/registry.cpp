#include <cmath>
#include <stdexcept>

#include "control/computed_torque.hpp"
#include "control/kinematic.hpp"
#include "control/nn_point.hpp"
#include "control/nn_velocity.hpp"
#include "control/open_loop.hpp"
#include "control/pd.hpp"
#include "fleetform/control/dynamic_controller.hpp"

namespace fleetform::control {
namespace {
bool positive(const Vec2& gains) {
  return gains.allFinite() && gains.minCoeff() > 0.0;
}
std::string joined_names() {
  std::string names;
  for (const auto& [name, factory] : controller_registry()) {
    if (!names.empty()) names += ", ";
    names += name;
  }
  return names;
}
}  // namespace

const std::vector<std::pair<std::string, ControllerFactory>>& controller_registry() {
  // The one registry: a new controller is a file pair in src/control/ plus one line here.
  static const std::vector<std::pair<std::string, ControllerFactory>> registry = {
      {"kinematic", make_kinematic_controller},
      {"pd", make_pd_controller},
      {"computed_torque", make_computed_torque_controller},
      {"nn_velocity", make_nn_velocity_controller},
      {"nn_point", make_nn_point_controller},
      {"open_loop", make_open_loop_controller},
  };
  return registry;
}

std::vector<std::string> controller_names() {
  std::vector<std::string> names;
  for (const auto& [name, factory] : controller_registry()) names.push_back(name);
  return names;
}

void DynamicControllerConfig::validate(ConfigErrors& errors) const {
  bool known = false;
  for (const auto& [name, factory] : controller_registry()) known = known || name == type;
  require(errors, known, "type",
          "unknown dynamic controller '" + type + "'; valid: " + joined_names());
  require(errors, positive(k4), "k4", "both gains must be > 0 (N s/m, N m s/rad)");
  require(errors, positive(k4_computed_torque), "k4_computed_torque", "both gains must be > 0 1/s");
  require(errors, std::isfinite(lambda) && lambda > 0.0, "lambda",
          "must be > 0 1/s (nn_point filtered error r_f = e' + lambda e)");
  require(errors, std::isfinite(kv) && kv > 0.0, "kv", "must be > 0 N s/m (nn_point gain on r_f)");
  require(errors, open_loop_torques.allFinite(), "torques", "open-loop torques must be finite");
  const std::size_t first = errors.size();
  network.validate(errors);
  prefix_errors(errors, first, "network");
}

std::unique_ptr<DynamicController> make_controller(const DynamicControllerConfig& config,
                                                   const ControllerModel& model,
                                                   std::uint64_t seed) {
  for (const auto& [name, factory] : controller_registry()) {
    if (name != config.type) continue;
    ConfigErrors errors;
    config.validate(errors);
    if (!errors.empty()) {
      throw std::invalid_argument("invalid dynamic controller configuration: " +
                                  errors.front().key + ": " + errors.front().message);
    }
    return factory(config, model, seed);
  }
  throw std::invalid_argument("unknown dynamic controller '" + config.type +
                              "'; valid: " + joined_names());
}

}  // namespace fleetform::control
