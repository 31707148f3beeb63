#pragma once
// What the run figures share (internal to fleetform::plot): the per-figure style (which robots,
// which colours), value ranges, and the figure functions, one family per source file:
// map_figure.cpp + map_paths.cpp + map_marks.cpp (the map), formation_figure.cpp,
// tracking_figure.cpp, signal_figures.cpp (torques, NN weights), slam_figures.cpp and
// render_figures.cpp (which draws them all into plots/).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "fleetform/plot/plot.hpp"
#include "fleetform/slam/chi2.hpp"
#include "plot/figure_kit.hpp"

namespace fleetform::plot::detail {

inline constexpr double kTwoPi = 2.0 * kPi;

inline bool finite(double v) {
  return std::isfinite(v);
}

/// The 95 % quantile of chi^2 with 2 dof: a position covariance scaled by it gives the 95 %
/// confidence ellipse.
double chi2_2dof_95();
/// The two-sided 95 % band of a single run's pose NEES (3 dof).
const slam::NeesBand& pose_nees_band_95();

/// Per-figure context: which robots, how they are coloured.
struct Style {
  const RunData* run = nullptr;
  const PlotOptions* opt = nullptr;
  bool many = false;                   // colour by group, thin lines
  std::vector<int> color;              // colour index per robot
  std::vector<std::size_t> physical;   // robots with a body (not virtual leaders)
  std::vector<std::size_t> selection;  // robots drawn individually in time-series figures
};

Style make_style(const RunData& run, const PlotOptions& opt);
/// The robot's name for legends (escaped for PLplot), "robot i" when it has none.
std::string robot_label(const RunData& run, std::size_t i);
/// The robot's body radius: fleet.csv's, else scenario.yaml's robot.body_radius, else 0.3 m.
double body_radius(const RunData& run, std::size_t i);

/// The range of the finite values added.
struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    if (!finite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool valid() const { return lo <= hi; }
  /// A padded plotting range (never empty).
  std::pair<double, double> padded(double frac = 0.05) const {
    if (!valid()) return {0.0, 1.0};
    double span = hi - lo;
    if (span <= 0) span = std::max(std::fabs(hi), 1.0) * 0.1;
    return {lo - frac * span, hi + frac * span};
  }
};

/// Log axes: decades [floor, ceil] around the positive values of `r`.
std::pair<double, double> log_range(const Range& r);

/// Page and viewport of the map. Margins are fixed fractions of the page width (the character
/// height follows the page width), so the axis labels, title and legend fit at any size.
struct MapLayout {
  double page_aspect = 1.0;  // height / width
  double vx0 = 0, vx1 = 1, vy0 = 0, vy1 = 1;
  bool legend_below = false;  // wide worlds: legend in columns under the map
  double legend_offset_y = 0.0;
};
MapLayout map_layout(const MapWindow& w);

// The figures: each draws one figure of the run onto the page.
void figure_map(Page& page, const Style& st);
void figure_formation_errors(Page& page, const Style& st);
void figure_tracking_error(Page& page, const Style& st);
void figure_torques(Page& page, const Style& st);
void figure_nn_weights(Page& page, const Style& st);
void figure_slam_error(Page& page, const Style& st);
void figure_slam_nees(Page& page, const Style& st);

}  // namespace fleetform::plot::detail
