#pragma once
// The configuration keys of one controller, as a tree of plain values (numbers, true/false, text,
// lists of numbers, nested maps) that each controller defines for itself. An ordered JSON object
// keeps the keys in the order the controller declared them, so the resolved scenario lists them
// in that order.
#include <nlohmann/json.hpp>
#include <string_view>

#include "fleetform/common/config_error.hpp"
#include "fleetform/common/types.hpp"
#include "fleetform/control/neural_net.hpp"

namespace fleetform::control {

using ControllerParams = nlohmann::ordered_json;

/// The number at `key`. @throws std::invalid_argument naming the key if it is missing or not a
/// number.
double number_param(const ControllerParams& params, std::string_view key);
/// The integer at `key`. @throws std::invalid_argument naming the key if it is missing, not a
/// number, or not a whole number.
int integer_param(const ControllerParams& params, std::string_view key);
/// The two-number list at `key`. @throws std::invalid_argument naming the key otherwise.
Vec2 vec2_param(const ControllerParams& params, std::string_view key);

/// A two-number list value, e.g. for defaults: `{{"k4", vec2_value(100, 50)}}`.
ControllerParams vec2_value(double a, double b);

/// The keys of a two-layer network (hidden, f_gain, ...) as a nested map, and back.
ControllerParams network_params(const NeuralNetConfig& config);
/// @throws std::invalid_argument naming the key if a key is missing or of the wrong kind.
NeuralNetConfig network_config(const ControllerParams& network);

/// Appends one error per key of `given` that `defaults` lacks (with a suggestion when the
/// spelling is close) and per value whose kind differs from its default's (a number where a
/// number is expected, a list of the same length, a map with the same keys, recursively).
/// Error keys are dotted paths, e.g. "network.hidden".
void check_param_kinds(const ControllerParams& defaults, const ControllerParams& given,
                       ConfigErrors& errors);

}  // namespace fleetform::control
