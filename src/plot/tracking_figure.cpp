// The tracking_error figure: ‖P − p_d‖ of the selected robots (and the max and rms over all of a
// large fleet).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "plot/event_marks.hpp"
#include "plot/run_figures.hpp"

namespace fleetform::plot::detail {

void figure_tracking_error(Page& page, const Style& st) {
  const RunData& run = *st.run;
  const RobotSeries& rs = run.robots;
  plstream& s = page.s();
  const std::size_t ticks = rs.ticks();
  auto err = [&](std::size_t k, std::size_t i) {
    return std::hypot(rs.px[rs.at(k, i)] - rs.pdx[rs.at(k, i)],
                      rs.py[rs.at(k, i)] - rs.pdy[rs.at(k, i)]);
  };
  Range yr, tr;
  std::vector<double> emax(ticks, kNaN), erms(ticks, kNaN);
  for (std::size_t k = 0; k < ticks; ++k) {
    tr.add(rs.t[k]);
    double m = -1, sum = 0;
    std::size_t cnt = 0;
    for (std::size_t i : st.physical) {
      const double e = err(k, i);
      if (!finite(e)) continue;
      m = std::max(m, e);
      sum += e * e;
      ++cnt;
    }
    if (cnt) {
      emax[k] = m;
      erms[k] = std::sqrt(sum / static_cast<double>(cnt));
      yr.add(m);
      yr.add(0.0);
    }
  }
  auto [t0, t1] = tr.padded(0.0);
  auto [y0, y1] = yr.padded(0.05);
  y0 = 0.0;
  draw_axes(page, 0.12, 0.95, 0.13, 0.9, t0, t1, y0, y1, "time [s]", "‖P − p#dd#u‖ [m]",
            escape(run.name) + ": tracking error of the control point");
  draw_fault_lines(page, run);
  std::vector<LegendEntry> legend;
  std::vector<double> tt, yy;
  auto plot = [&](const std::vector<double>& v, int color, int style, double width,
                  const std::string& label) {
    minmax_decimate(rs.t, v, 2000, tt, yy);
    s.col0(color);
    s.lsty(style);
    s.width(page.lw(width));
    draw_line(s, tt, yy);
    legend.push_back({LegendEntry::kLine, color, style, width, label});
  };
  if (st.selection.size() < st.physical.size()) {
    plot(emax, kForeground, 1, 2.0, fmt::format("max over {} robots", st.physical.size()));
    plot(erms, kForeground, 2, 2.0, "rms over robots");
  }
  std::vector<double> e(ticks);
  for (std::size_t i : st.selection) {
    for (std::size_t k = 0; k < ticks; ++k) e[k] = err(k, i);
    plot(e, st.many ? palette(static_cast<int>(legend.size())) : st.color[i], 1, 1.5,
         robot_label(run, i));
  }
  s.lsty(1);
  add_event_legend(run, false, legend);
  draw_legend(page, legend, PL_POSITION_INSIDE | PL_POSITION_RIGHT | PL_POSITION_TOP, 0.02, 0.03,
              0.75, legend.size() > 6 ? 2 : 1);
  draw_fault_labels(page, run);
}

}  // namespace fleetform::plot::detail
