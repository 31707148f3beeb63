#pragma once
// Where the files a built-in scenario refers to (its relative `world.map`, e.g. office-map's
// maps/office.yaml) are looked for: the built-in scenarios are compiled in, their maps are not.
#include <filesystem>
#include <vector>

namespace fleetform::scenario {

/// The folders standing for a built-in scenario's own folder, in the order they are tried:
/// $FLEETFORM_SCENARIO_DIR when set and not empty; the installed data beside the running program
/// (<program's folder>/../share/fleetform/scenarios for a program installed in <prefix>/bin,
/// cmake/install.cmake installs scenarios/maps/ there); the source tree's scenarios/ this library
/// was built from.
std::vector<std::filesystem::path> builtin_data_dirs();

}  // namespace fleetform::scenario
