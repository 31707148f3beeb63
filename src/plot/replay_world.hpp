#pragma once
// The replay's world layers beyond the discs (replay_world.cpp): polygons and walls, the occupied
// cells of an occupancy map, and the lidar scans of scans.csv.
#include <nlohmann/json.hpp>

#include "fleetform/plot/run_data.hpp"

namespace fleetform::plot::detail {

/// Adds "shapes" (polygons and walls), "map" (occupied runs of an occupancy map), "learned" (the
/// navigating leader's grid at the end, with its snapshots during the run) and "scans"
/// (per robot with a lidar: beam angles, scan times, ranges) to the page's data, each only when
/// the run has it. Large maps and long scan records are thinned to keep the page small.
void add_world_layers(nlohmann::json& data, const RunData& run);

}  // namespace fleetform::plot::detail
