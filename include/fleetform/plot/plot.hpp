#pragma once
// Figures (PLplot, cairo drivers) and the offline HTML replay of a run folder.
//
// Both read only the run folder (docs/outputs.md + metrics.json, docs/design.md §6) and never
// the simulator's memory, so `fleetform plot DIR` can redraw any saved run.
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "fleetform/plot/run_data.hpp"

namespace fleetform::plot {

struct PlotOptions {
  bool png = true;
  bool svg = true;
  int width_px = 1200;      // page width; heights follow each figure's aspect
  double font_scale = 1.0;  // multiplies the default (paper-column-readable) character height
  /// Fleets with more robots than this are coloured by group and drawn with thin lines.
  int many_robots = 20;
  /// Upper bound on the points drawn per figure (paths and time series are decimated to fit).
  int max_points = 200000;
};

/// Writes run_dir/plots/<figure>.png and .svg for map, formation_errors, tracking_error, torques,
/// nn_weights, slam_error and slam_nees (a figure whose input file is missing is skipped).
/// Returns the names of the figures written. Throws std::runtime_error on malformed input.
std::vector<std::string> render_figures(const std::filesystem::path& run_dir,
                                        const PlotOptions& options = {});
/// Same, from an already loaded run folder (load_run(dir) once, then render_figures(run) and
/// write_replay(run): a 1,000-robot run's robots.csv is ~100 MB). Writes run.dir/plots/.
std::vector<std::string> render_figures(const RunData& run, const PlotOptions& options = {});

/// Writes run_dir/replay.html: a self-contained (offline, file://) canvas replay of the run.
/// @throws io::WriteError (with the system's reason) when the file cannot be written.
void write_replay(const std::filesystem::path& run_dir);
/// Same, from an already loaded run folder; writes run.dir/replay.html.
void write_replay(const RunData& run);

/// What draw_run_folder draws.
struct DrawOptions {
  bool figures = true;  // plots/<figure>.png and .svg
  bool replay = true;   // replay.html
  PlotOptions plot;     // how the figures are drawn
};

/// A drawn file that is not whole (a PNG without its end chunk, an SVG or HTML page without its
/// closing tag): the disk was full or a write failed unreported.
struct IncompleteFile : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Draws the figures and replay.html of the run folder `run` (loaded from wherever it is) into
/// `out_dir` (plots/ and replay.html there), then checks that each file drawn is whole and flushes
/// it to the disk (fsync). This is what `fleetform run` and `fleetform plot DIR` do; `out_dir` may
/// be a staging folder (io::StagedFolder) that is moved into place afterwards.
/// Returns the files written. @throws std::runtime_error on malformed input, IncompleteFile for a
/// file that is not whole, io::WriteError when flushing fails, std::filesystem::filesystem_error
/// when plots/ cannot be created.
std::vector<std::filesystem::path> draw_run_folder(RunData run,
                                                   const std::filesystem::path& out_dir,
                                                   const DrawOptions& options = {});
/// Same, loading the run folder `run_dir` first (load_run).
std::vector<std::filesystem::path> draw_run_folder(const std::filesystem::path& run_dir,
                                                   const std::filesystem::path& out_dir,
                                                   const DrawOptions& options = {});

/// True when `path` ends as a complete file of its kind does: a PNG with its IEND chunk, an SVG
/// or HTML page with its closing tag, any other file non-empty.
bool looks_complete(const std::filesystem::path& path);
/// Checks that each file is whole (looks_complete) and flushes it to the disk (fsync): the
/// plotting libraries do not report every failed write (e.g. on a full disk).
/// @throws IncompleteFile naming the first incomplete file, io::WriteError when flushing fails.
void check_figures(const std::vector<std::filesystem::path>& files);

/// The world window [x_min, x_max] x [y_min, y_max] (metres) of the map figure: it covers every
/// robot path with its bodies, obstacles, landmarks (true and estimated, with 95 % ellipses) and
/// the SLAM estimate, with a margin; exposed so tests can check the figure shows all the data.
struct MapWindow {
  double x_min = 0.0, x_max = 1.0, y_min = 0.0, y_max = 1.0;
};
MapWindow compute_map_window(const RunData& run);

/// Semi-axes (a >= b) and the angle (rad, of the a axis) of the 95 % confidence ellipse of a 2-D
/// Gaussian with covariance [[cxx, cxy], [cxy, cyy]]: axes sqrt(q lambda_i), q the 95 % quantile of
/// chi^2 with 2 dof (slam::chi2_quantile(0.95, 2)).
struct Ellipse {
  double a = 0.0, b = 0.0, angle_rad = 0.0;
};
Ellipse confidence_ellipse_95(double cxx, double cxy, double cyy);

}  // namespace fleetform::plot
