#pragma once
// The constructors of the nav area refuse an invalid config with every problem in one message.
#include <stdexcept>
#include <string>

#include "fleetform/common/config_error.hpp"

namespace fleetform::nav::detail {

/// @throws std::invalid_argument "<what>: key: message; key: message" when `errors` is not empty.
inline void throw_if_invalid(const ConfigErrors& errors, const std::string& what) {
  if (errors.empty()) return;
  std::string message = what + ":";
  for (const ConfigError& e : errors) message += " " + e.key + ": " + e.message + ";";
  message.pop_back();
  throw std::invalid_argument(message);
}

}  // namespace fleetform::nav::detail
