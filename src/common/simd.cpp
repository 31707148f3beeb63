// The process's instruction-set level (common/simd.hpp): FLEETFORM_SIMD, read once.
#include "fleetform/common/simd.hpp"

#include <cstdlib>
#include <stdexcept>

namespace fleetform {

bool simd_supported(SimdLevel level) {
  __builtin_cpu_init();
  switch (level) {
    case SimdLevel::avx512:
      return __builtin_cpu_supports("avx512f");
    case SimdLevel::avx2:
      return __builtin_cpu_supports("avx2");
    case SimdLevel::scalar:
    case SimdLevel::sse2:
      return true;  // part of x86-64
  }
  return false;
}

std::vector<SimdLevel> supported_simd_levels() {
  std::vector<SimdLevel> levels;
  for (const auto& [level, name] : EnumNames<SimdLevel>::values) {
    if (simd_supported(level)) levels.push_back(level);
  }
  return levels;
}

SimdLevel widest_simd_level() {
  return supported_simd_levels().back();
}

SimdLevel parse_simd_level(const char* text) {
  if (!text) return widest_simd_level();
  std::string available;
  for (SimdLevel level : supported_simd_levels()) {
    if (!available.empty()) available += ", ";
    available += to_string(level);
  }
  SimdLevel level{};
  if (!parse_enum(std::string_view(text), level)) {
    throw std::invalid_argument("FLEETFORM_SIMD: '" + std::string(text) + "' is not one of " +
                                enum_choices<SimdLevel>() + " (this CPU has " + available + ")");
  }
  if (!simd_supported(level)) {
    throw std::invalid_argument("FLEETFORM_SIMD: this CPU lacks " + std::string(text) +
                                " (it has " + available + ")");
  }
  return level;
}

SimdLevel simd_level() {
  struct Choice {
    SimdLevel level = SimdLevel::scalar;
    std::string error;
  };
  static const Choice choice = [] {
    Choice c;
    try {
      c.level = parse_simd_level(std::getenv("FLEETFORM_SIMD"));
    } catch (const std::invalid_argument& e) {
      c.error = e.what();
    }
    return c;
  }();
  if (!choice.error.empty()) throw std::invalid_argument(choice.error);
  return choice.level;
}

}  // namespace fleetform
