#pragma once
// Shared helpers for the simulation tests: run a scenario from YAML text into a fresh folder.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "fleetform/scenario/scenario.hpp"
#include "fleetform/sim/simulation.hpp"

namespace fleetform::testing {

inline std::filesystem::path fresh_dir(const std::string& name) {
  const std::filesystem::path dir =
      std::filesystem::path(FLEETFORM_BINARY_DIR) / "test-output" / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline sim::RunResult run_quiet(const scenario::Scenario& sc, const std::filesystem::path& dir) {
  sim::RunOptions options;
  options.output_dir = dir;
  options.quiet = true;
  options.figures = false;
  return sim::run_scenario(sc, options);
}

inline std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

inline bool sanitizer_build() {
  return std::getenv("FLEETFORM_SANITIZER_BUILD") != nullptr;
}

}  // namespace fleetform::testing
