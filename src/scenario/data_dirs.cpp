#include "data_dirs.hpp"

#include <cstdlib>
#include <system_error>

#ifndef FLEETFORM_SCENARIO_DIR_FROM_BIN
#define FLEETFORM_SCENARIO_DIR_FROM_BIN "../share/fleetform/scenarios"
#endif

namespace fleetform::scenario {

std::vector<std::filesystem::path> builtin_data_dirs() {
  namespace fs = std::filesystem;
  std::vector<fs::path> dirs;
  if (const char* env = std::getenv("FLEETFORM_SCENARIO_DIR"); env != nullptr && *env != '\0') {
    dirs.emplace_back(env);
  }
  // The running program (Linux: /proc/self/exe); nothing when it cannot be read.
  std::error_code error;
  const fs::path program = fs::read_symlink("/proc/self/exe", error);
  if (!error && !program.empty()) {
    dirs.push_back((program.parent_path() / FLEETFORM_SCENARIO_DIR_FROM_BIN).lexically_normal());
  }
  dirs.emplace_back(FLEETFORM_SCENARIO_DIR);
  return dirs;
}

}  // namespace fleetform::scenario
