#pragma once
// Figures of `fleetform slam` (docs/slam.md): the map with 95 % ellipses against the truth, the
// trajectory, and the innovations with their 2-sigma bounds.
#include <filesystem>
#include <string>
#include <vector>

#include "fleetform/plot/plot.hpp"
#include "fleetform/slam/log_run.hpp"

namespace fleetform::plot {

/// Writes dir/plots/slam_map, slam_trajectory and slam_innovations (.png and/or .svg per
/// `options`); the estimate is drawn in the truth frame (through metrics.alignment) when the log
/// has landmark truth. Returns the names written. Throws std::runtime_error if PLplot lacks the
/// cairo devices.
std::vector<std::string> render_slam_log_figures(const std::filesystem::path& dir,
                                                 const slam::SlamLog& log,
                                                 const slam::LogRunResult& result,
                                                 const PlotOptions& options = {});

}  // namespace fleetform::plot
