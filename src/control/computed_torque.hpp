#pragma once
// Factory of the `computed_torque` dynamic controller (registered in registry.cpp).
#include <cstdint>
#include <memory>

#include "fleetform/control/dynamic_controller.hpp"

namespace fleetform::control {

std::unique_ptr<DynamicController> make_computed_torque_controller(
    const DynamicControllerConfig& config, const ControllerModel& model, std::uint64_t seed);

}  // namespace fleetform::control
