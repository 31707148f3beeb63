#pragma once
// Figures of a study folder (written by `fleetform sweep`): each summarised metric against each
// parameter, from summary.csv (means with Student-t 95 % intervals) and results.csv (the runs).
#include <filesystem>
#include <vector>

namespace fleetform::plot {

/// Draws plots/<metric>__<parameter>.png and .svg in `study_dir` for every metric of summary.csv
/// with at least one finite value: against a numeric parameter, the mean and its 95 % interval
/// per value (one line per combination of the other parameters); against a categorical one
/// (e.g. the controller type), grouped box plots of the `ok` runs of results.csv. Returns the
/// files written. @throws std::runtime_error naming the file and line of a malformed CSV.
std::vector<std::filesystem::path> render_study_plots(const std::filesystem::path& study_dir);

}  // namespace fleetform::plot
