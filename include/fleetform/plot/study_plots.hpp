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
/// files written, in the same order and with the same bytes for any `jobs`.
/// The figures are drawn by `jobs` processes at once (0 = one per core, 1 = this process only;
/// PLplot is not thread-safe, so the others are forked children, each drawing its share).
/// @pre jobs >= 0.
/// @throws std::invalid_argument for jobs < 0; std::runtime_error naming the file and line of a
///   malformed CSV, or with the message of the first figure (in file order) that failed.
std::vector<std::filesystem::path> render_study_plots(const std::filesystem::path& study_dir,
                                                      int jobs = 1);

}  // namespace fleetform::plot
