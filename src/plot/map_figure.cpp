// The map figure (paper Figs. 4-6 style): its window and layout, the grid, frame and legend, and
// the layers of map_paths.cpp and map_marks.cpp drawn from the bottom up.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "plot/event_marks.hpp"
#include "plot/map_layers.hpp"

namespace fleetform::plot::detail {

namespace {

/// Fits the aspect-true viewport of the window into the layout and draws the grid.
void draw_map_grid(Page& page, const MapWindow& w, const MapLayout& layout) {
  plstream& s = page.s();
  const double aspect = (w.y_max - w.y_min) / (w.x_max - w.x_min);
  s.vpas(layout.vx0, layout.vx1, layout.vy0, layout.vy1, aspect);
  s.wind(w.x_min, w.x_max, w.y_min, w.y_max);
  s.col0(kGrid);
  s.width(page.lw(1.0));
  s.box("g", 0.0, 0, "g", 0.0, 0);
}

/// Axes frame, axis labels and the title with the run's time span.
void draw_map_frame(Page& page, const RunData& run) {
  const RobotSeries& rs = run.robots;
  plstream& s = page.s();
  s.col0(kForeground);
  s.width(page.lw(1.5));
  s.box("bcnst", 0.0, 0, "bcnstv", 0.0, 0);
  s.width(page.lw(1.0));
  s.mtex("b", 3.2, 0.5, 0.5, "x [m]");
  s.mtex("l", 4.6, 0.5, 0.5, "y [m]");
  s.mtex("t", 1.0, 0.5, 0.5,
         fmt::format("{}: paths (t = {:.1f} to {:.1f} s)", escape(run.name),
                     rs.ticks() ? rs.t.front() : 0.0, rs.ticks() ? rs.t.back() : 0.0)
             .c_str());
}

/// The legend: in rows under the map for wide worlds (three columns, four beyond nine entries so
/// that it keeps to the three rows the layout leaves), else in a column right of it.
void draw_map_legend(Page& page, const MapLayout& layout, const std::vector<LegendEntry>& legend) {
  if (layout.legend_below) {
    draw_legend(page, legend, PL_POSITION_OUTSIDE | PL_POSITION_BOTTOM, 0.0, layout.legend_offset_y,
                0.55, legend.size() > 9 ? 4 : std::min<int>(3, static_cast<int>(legend.size())));
    return;
  }
  // Right of the (aspect-fitted) viewport, top-aligned with it, in subpage coordinates.
  PLFLT x0, x1, y0, y1;
  page.s().gvpd(x0, x1, y0, y1);
  draw_legend(page, legend,
              PL_POSITION_SUBPAGE | PL_POSITION_INSIDE | PL_POSITION_LEFT | PL_POSITION_TOP,
              x1 + 0.02, 1.0 - y1, 0.62);
}

}  // namespace

MapLayout map_layout(const MapWindow& w) {
  const double a = (w.y_max - w.y_min) / (w.x_max - w.x_min);
  // In units of the page width: room for the title above, for the tick numbers and the x label
  // below, and for the y label left (4.6 character heights, see the mtex call).
  constexpr double kTop = 0.065, kBottom = 0.10, kLeft = 0.12;
  MapLayout L;
  L.vx0 = kLeft;
  if (a < 0.45) {
    L.legend_below = true;
    L.vx1 = 0.97;
    constexpr double kLegend = 0.13;  // up to 3 legend rows under the x label
    const double vw = L.vx1 - L.vx0;
    L.page_aspect = vw * a + kTop + kBottom + kLegend;
    L.vy1 = 1.0 - kTop / L.page_aspect;
    L.vy0 = (kBottom + kLegend) / L.page_aspect;
    L.legend_offset_y = (kBottom - 0.01) / (vw * a);  // in viewport heights, below the x label
  } else {
    L.vx1 = 0.62;  // the legend column takes the rest
    const double vw = L.vx1 - L.vx0;
    L.page_aspect = std::clamp(vw * a + kTop + kBottom, 0.5, 1.3);
    L.vy1 = 1.0 - kTop / L.page_aspect;
    L.vy0 = kBottom / L.page_aspect;
  }
  return L;
}

void figure_map(Page& page, const Style& st) {
  const RunData& run = *st.run;
  const MapWindow w = compute_map_window(run);
  const MapLayout layout = map_layout(w);
  draw_map_grid(page, w, layout);
  const double extent = std::max(w.x_max - w.x_min, w.y_max - w.y_min);
  std::vector<LegendEntry> legend;
  if (run.learned_map) draw_learned_unknown(page, *run.learned_map, legend);
  draw_obstacles(page, run, legend);
  if (run.learned_map) draw_learned_occupied(page, *run.learned_map, legend);
  draw_formation_snapshots(page, st, legend);
  draw_desired_paths(page, st, legend);
  draw_robot_paths(page, st);
  add_path_legend(st, legend);
  draw_slam_path(page, run, legend);
  draw_planned_path(page, run, legend);
  draw_true_landmarks(page, run, extent, legend);
  draw_landmark_estimates(page, run, extent, legend);
  draw_poses(page, st, extent, legend);
  draw_fault_markers(page, run, 0.012 * extent, legend);
  draw_map_frame(page, run);
  draw_map_legend(page, layout, legend);
}

}  // namespace fleetform::plot::detail

namespace fleetform::plot {

using detail::chi2_2dof_95;
using detail::finite;

MapWindow compute_map_window(const RunData& run) {
  detail::Range xr, yr;
  const RobotSeries& rs = run.robots;
  for (std::size_t i = 0; i < run.fleet.size(); ++i) {
    const double r = run.fleet[i].is_virtual() ? 0.0 : detail::body_radius(run, i);
    for (std::size_t k = 0; k < rs.ticks(); ++k) {
      const std::size_t c = rs.at(k, i);
      if (!finite(rs.x[c]) || !finite(rs.y[c])) continue;
      xr.add(rs.x[c] - r);
      xr.add(rs.x[c] + r);
      yr.add(rs.y[c] - r);
      yr.add(rs.y[c] + r);
    }
  }
  for (const Obstacle& o : run.world.obstacles) {
    xr.add(o.center.x() - o.radius_m);
    xr.add(o.center.x() + o.radius_m);
    yr.add(o.center.y() - o.radius_m);
    yr.add(o.center.y() + o.radius_m);
  }
  for (const auto& [x, y] : run.world.landmarks) {
    xr.add(x);
    yr.add(y);
  }
  if (run.landmarks)
    for (const LandmarkRow& l : *run.landmarks) {
      xr.add(l.x_true);
      yr.add(l.y_true);
      if (!finite(l.x_est) || !finite(l.y_est)) continue;
      const double hx = std::sqrt(chi2_2dof_95() * std::max(l.cov_xx, 0.0));
      const double hy = std::sqrt(chi2_2dof_95() * std::max(l.cov_yy, 0.0));
      xr.add(l.x_est - (finite(hx) ? hx : 0.0));
      xr.add(l.x_est + (finite(hx) ? hx : 0.0));
      yr.add(l.y_est - (finite(hy) ? hy : 0.0));
      yr.add(l.y_est + (finite(hy) ? hy : 0.0));
    }
  if (run.slam)
    for (std::size_t k = 0; k < run.slam->t.size(); ++k) {
      xr.add(run.slam->x_est[k]);
      yr.add(run.slam->y_est[k]);
    }
  if (!xr.valid() || !yr.valid()) return MapWindow{-1.0, 1.0, -1.0, 1.0};
  // Margin: 4 % of the larger extent, at least 0.3 m; never a degenerate window.
  const double extent = std::max({xr.hi - xr.lo, yr.hi - yr.lo, 1.0});
  const double m = std::max(0.04 * extent, 0.3);
  MapWindow w{xr.lo - m, xr.hi + m, yr.lo - m, yr.hi + m};
  // Keep the map between 1:3 and 3:1 so a straight-line run is still readable.
  const double wx = w.x_max - w.x_min, wy = w.y_max - w.y_min;
  if (wy < wx / 3) {
    const double grow = (wx / 3 - wy) / 2;
    w.y_min -= grow;
    w.y_max += grow;
  } else if (wx < wy / 3) {
    const double grow = (wy / 3 - wx) / 2;
    w.x_min -= grow;
    w.x_max += grow;
  }
  return w;
}

}  // namespace fleetform::plot
