// The one registry of dynamic controllers: the built-ins, then whatever users register.
#include <algorithm>
#include <cmath>
#include <mutex>
#include <stdexcept>

#include "control/builtins.hpp"
#include "fleetform/control/dynamic_controller.hpp"

namespace fleetform::control {
namespace {

struct Registry {
  std::mutex mutex;
  // Entries are never removed or moved (a deque-like list of unique_ptr), so the pointers that
  // find_controller() hands out stay valid while others register.
  std::vector<std::unique_ptr<ControllerDefinition>> definitions;
};

Registry& registry() {
  static Registry* instance = [] {
    auto* r = new Registry;  // intentionally immortal: usable from static destructors
    for (ControllerDefinition (*make)() :
         {kinematic_definition, pd_definition, computed_torque_definition, nn_velocity_definition,
          nn_point_definition, open_loop_definition}) {
      r->definitions.push_back(std::make_unique<ControllerDefinition>(make()));
    }
    return r;
  }();
  return *instance;
}

bool valid_name(const std::string& name) {
  return !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
  });
}

std::string joined_names() {
  std::string names;
  for (const std::string& name : controller_names()) {
    if (!names.empty()) names += ", ";
    names += name;
  }
  return names;
}

}  // namespace

void register_controller(ControllerDefinition definition) {
  if (!valid_name(definition.name)) {
    throw std::invalid_argument("register_controller: name '" + definition.name +
                                "' must be non-empty and made of a-z, 0-9 and _");
  }
  if (!definition.factory) {
    throw std::invalid_argument("register_controller: '" + definition.name + "' has no factory");
  }
  if (!definition.defaults.is_object()) {
    throw std::invalid_argument("register_controller: the defaults of '" + definition.name +
                                "' must be a map of keys");
  }
  if (definition.defaults.contains("type")) {
    throw std::invalid_argument("register_controller: '" + definition.name +
                                "' may not define a key named 'type' (it names the controller)");
  }
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  for (const auto& existing : r.definitions) {
    if (existing->name == definition.name) {
      throw std::invalid_argument("register_controller: a controller named '" + definition.name +
                                  "' is already registered");
    }
  }
  r.definitions.push_back(std::make_unique<ControllerDefinition>(std::move(definition)));
}

void register_controller(std::string name, ControllerFactory factory, ControllerParams defaults,
                         ControllerValidator validate) {
  ControllerDefinition definition;
  definition.name = std::move(name);
  definition.factory = std::move(factory);
  definition.defaults = std::move(defaults);
  definition.validate = std::move(validate);
  register_controller(std::move(definition));
}

const ControllerDefinition* find_controller(std::string_view name) {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  for (const auto& d : r.definitions) {
    if (d->name == name) return d.get();
  }
  return nullptr;
}

std::vector<std::string> controller_names() {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  std::vector<std::string> names;
  for (const auto& d : r.definitions) names.push_back(d->name);
  return names;
}

ControllerParams controller_defaults(std::string_view type) {
  const ControllerDefinition* definition = find_controller(type);
  return definition ? definition->defaults : ControllerParams::object();
}

DynamicControllerConfig dynamic_controller_config(const std::string& type) {
  const ControllerDefinition* definition = find_controller(type);
  if (!definition) {
    throw std::invalid_argument("unknown dynamic controller '" + type +
                                "'; valid: " + joined_names());
  }
  DynamicControllerConfig config;
  config.type = type;
  config.params = definition->defaults;
  return config;
}

void DynamicControllerConfig::validate(ConfigErrors& errors) const {
  const ControllerDefinition* definition = find_controller(type);
  if (!definition) {
    errors.push_back(
        {"type", "unknown dynamic controller '" + type + "'; valid: " + joined_names()});
    return;
  }
  const std::size_t first = errors.size();
  check_param_kinds(definition->defaults, params, errors);
  // Missing keys: a configuration built in code must carry every key (start from
  // dynamic_controller_config(type)); the scenario reader fills them from the defaults.
  if (params.is_object()) {
    for (const auto& [key, value] : definition->defaults.items()) {
      if (!params.contains(key)) errors.push_back({key, "is missing"});
    }
  }
  if (errors.size() == first && definition->validate) definition->validate(params, errors);
}

std::unique_ptr<DynamicController> make_controller(const DynamicControllerConfig& config,
                                                   const ControllerModel& model,
                                                   std::uint64_t seed) {
  ConfigErrors errors;
  config.validate(errors);
  if (!errors.empty()) {
    throw std::invalid_argument("invalid dynamic controller configuration (" + config.type +
                                "): " + errors.front().key + ": " + errors.front().message);
  }
  return find_controller(config.type)->factory(config.params, model, seed);
}

void validate_network_params(const ControllerParams& params, ConfigErrors& errors) {
  NeuralNetConfig network;
  try {
    network = network_config(params.at("network"));
  } catch (const std::exception& e) {
    errors.push_back({"network", e.what()});
    return;
  }
  const std::size_t first = errors.size();
  network.validate(errors);
  prefix_errors(errors, first, "network");
}

void require_positive_gains(const ControllerParams& params, const char* key, const char* unit,
                            ConfigErrors& errors) {
  const Vec2 gains = vec2_param(params, key);
  require(errors, gains.allFinite() && gains.minCoeff() > 0.0, key,
          std::string("both gains must be > 0 ") + unit);
}

void require_positive(const ControllerParams& params, const char* key, const char* meaning,
                      ConfigErrors& errors) {
  const double value = number_param(params, key);
  require(errors, std::isfinite(value) && value > 0.0, key, std::string("must be > 0 ") + meaning);
}

}  // namespace fleetform::control
