#include "fleetform/control/controller_params.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace fleetform::control {
namespace {

const ControllerParams& at(const ControllerParams& params, std::string_view key) {
  const auto it = params.find(std::string(key));
  if (!params.is_object() || it == params.end()) {
    throw std::invalid_argument("controller parameter '" + std::string(key) + "' is missing");
  }
  return *it;
}

[[noreturn]] void wrong_kind(std::string_view key, const char* expected) {
  throw std::invalid_argument("controller parameter '" + std::string(key) + "' must be " +
                              expected);
}

std::string describe(const ControllerParams& value) {
  if (value.is_number()) return "a number";
  if (value.is_boolean()) return "true or false";
  if (value.is_string()) return "a text";
  if (value.is_array()) return "a list of " + std::to_string(value.size()) + " numbers";
  if (value.is_object()) return "a map";
  return "a value";
}

bool same_kind(const ControllerParams& expected, const ControllerParams& given) {
  if (expected.is_number()) return given.is_number();
  if (expected.is_boolean()) return given.is_boolean();
  if (expected.is_string()) return given.is_string();
  if (expected.is_array()) {
    if (!given.is_array() || given.size() != expected.size()) return false;
    for (const auto& item : given) {
      if (!item.is_number()) return false;
    }
    return true;
  }
  return given.type() == expected.type();
}

void check_kinds(const ControllerParams& defaults, const ControllerParams& given,
                 const std::string& prefix, ConfigErrors& errors) {
  if (!given.is_object()) {
    errors.push_back({prefix, "expected a map of controller keys"});
    return;
  }
  std::vector<std::string> known;
  for (const auto& [key, value] : defaults.items()) known.push_back(key);
  for (const auto& [key, value] : given.items()) {
    const std::string path = prefix.empty() ? key : prefix + "." + key;
    const auto expected = defaults.find(key);
    if (expected == defaults.end()) {
      std::string message = "unknown key '" + key + "' for this controller";
      const std::string hint = closest_spelling(key, known);
      if (!hint.empty()) message += " (did you mean '" + hint + "'?)";
      errors.push_back({path, message});
      continue;
    }
    if (expected->is_object()) {
      check_kinds(*expected, value, path, errors);
    } else if (!same_kind(*expected, value)) {
      errors.push_back({path, "expected " + describe(*expected)});
    }
  }
}

}  // namespace

double number_param(const ControllerParams& params, std::string_view key) {
  const ControllerParams& value = at(params, key);
  if (!value.is_number()) wrong_kind(key, "a number");
  return value.get<double>();
}

int integer_param(const ControllerParams& params, std::string_view key) {
  const double value = number_param(params, key);
  if (!(std::isfinite(value) && value == std::floor(value) && std::abs(value) < 2e9)) {
    wrong_kind(key, "a whole number");
  }
  return static_cast<int>(value);
}

Vec2 vec2_param(const ControllerParams& params, std::string_view key) {
  const ControllerParams& value = at(params, key);
  if (!value.is_array() || value.size() != 2 || !value[0].is_number() || !value[1].is_number()) {
    wrong_kind(key, "a list of 2 numbers");
  }
  return Vec2(value[0].get<double>(), value[1].get<double>());
}

ControllerParams vec2_value(double a, double b) {
  return ControllerParams::array({a, b});
}

ControllerParams network_params(const NeuralNetConfig& c) {
  ControllerParams p = ControllerParams::object();
  p["hidden"] = c.hidden;
  p["f_gain"] = c.f_gain;
  p["g_gain"] = c.g_gain;
  p["kappa"] = c.kappa;
  p["kz"] = c.kz;
  p["zb"] = c.zb;
  p["initial_v_range"] = c.initial_v_range;
  return p;
}

NeuralNetConfig network_config(const ControllerParams& p) {
  NeuralNetConfig c;
  c.hidden = integer_param(p, "hidden");
  c.f_gain = number_param(p, "f_gain");
  c.g_gain = number_param(p, "g_gain");
  c.kappa = number_param(p, "kappa");
  c.kz = number_param(p, "kz");
  c.zb = number_param(p, "zb");
  c.initial_v_range = number_param(p, "initial_v_range");
  return c;
}

void check_param_kinds(const ControllerParams& defaults, const ControllerParams& given,
                       ConfigErrors& errors) {
  check_kinds(defaults, given, "", errors);
}

}  // namespace fleetform::control
