#pragma once
// The built-in dynamic controllers, each defined in its own source file and listed once in
// registry.cpp. A new built-in is one source file, one line here and one line there.
#include "fleetform/control/dynamic_controller.hpp"

namespace fleetform::control {

ControllerDefinition kinematic_definition();
ControllerDefinition pd_definition();
ControllerDefinition computed_torque_definition();
ControllerDefinition nn_velocity_definition();
ControllerDefinition nn_point_definition();
ControllerDefinition open_loop_definition();

/// validate() of the keys every network controller has under `network` (errors keyed
/// "network.<key>").
void validate_network_params(const ControllerParams& params, ConfigErrors& errors);
/// Appends {key, message} unless params[key] is a pair of finite positive gains.
void require_positive_gains(const ControllerParams& params, const char* key, const char* unit,
                            ConfigErrors& errors);
/// Appends {key, message} unless params[key] is a finite number > 0.
void require_positive(const ControllerParams& params, const char* key, const char* meaning,
                      ConfigErrors& errors);

}  // namespace fleetform::control
