#pragma once
// JSON has no NaN or infinity: fleetform writes a non-finite number (a metric that does not
// exist for a run, an undefined ratio) as null, the same way in every file it writes.
#include <cmath>
#include <nlohmann/json.hpp>
#include <optional>

namespace fleetform::io {

/// `value` as a JSON number, or null when it is not finite.
inline nlohmann::ordered_json number_or_null(double value) {
  return std::isfinite(value) ? nlohmann::ordered_json(value) : nlohmann::ordered_json(nullptr);
}
/// The same for an optional value: null when absent.
inline nlohmann::ordered_json number_or_null(const std::optional<double>& value) {
  return value ? number_or_null(*value) : nlohmann::ordered_json(nullptr);
}

}  // namespace fleetform::io
