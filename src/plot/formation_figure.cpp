// The formation_errors figure: radius and spacing errors on a log axis against the 5 % tolerances,
// with the time to formation.
#include <fmt/format.h>

#include <cmath>
#include <vector>

#include "plot/event_marks.hpp"
#include "plot/run_figures.hpp"

namespace fleetform::plot::detail {

void figure_formation_errors(Page& page, const Style& st) {
  const RunData& run = *st.run;
  const FormationSeries& f = *run.formation;
  plstream& s = page.s();
  const double rho = metric_or_nan(run, "/formation/target_radius_m");
  double spacing = metric_or_nan(run, "/formation/spacing_m");
  if (!finite(spacing)) spacing = run.world.spacing_m;
  const double t_form = metric_or_nan(run, "/formation/time_to_formation_s");
  Range yr, tr;
  for (std::size_t k = 0; k < f.t.size(); ++k) {
    tr.add(f.t[k]);
    for (double v : {f.radius_error_max_m[k], f.radius_error_rms_m[k], f.spacing_error_max_m[k]})
      if (v > 0) yr.add(v);
  }
  if (finite(rho)) yr.add(0.05 * rho);
  if (finite(spacing)) yr.add(0.05 * spacing);
  auto [y0, y1] = log_range(yr);
  auto [t0, t1] = tr.padded(0.0);
  const double floor_v = std::pow(10.0, y0);
  draw_axes(page, 0.12, 0.95, 0.13, 0.9, t0, t1, y0, y1, "time [s]", "error [m]",
            escape(run.name) + ": formation errors", true);
  draw_fault_lines(page, run);
  std::vector<LegendEntry> legend;
  auto series = [&](const std::vector<double>& v, int color, int style, const char* label) {
    std::vector<double> tt, yy, lt, ly;
    minmax_decimate(f.t, v, 2000, tt, yy);
    for (std::size_t k = 0; k < tt.size(); ++k) {
      lt.push_back(tt[k]);
      ly.push_back(finite(yy[k]) ? std::log10(std::max(yy[k], floor_v)) : yy[k]);
    }
    s.col0(color);
    s.lsty(style);
    s.width(page.lw(2.0));
    draw_line(s, lt, ly);
    legend.push_back({LegendEntry::kLine, color, style, 2.0, label});
  };
  series(f.radius_error_max_m, palette(0), 1, "radius error, max");
  series(f.radius_error_rms_m, palette(2), 1, "radius error, rms");
  series(f.spacing_error_max_m, palette(1), 1, "spacing error, max");
  s.lsty(2);
  s.width(page.lw(1.5));
  if (finite(rho) && rho > 0) {
    s.col0(palette(0));
    s.join(t0, std::log10(0.05 * rho), t1, std::log10(0.05 * rho));
    legend.push_back(
        {LegendEntry::kLine, palette(0), 2, 1.5, fmt::format("5 % of radius ρ = {:.3g} m", rho)});
  }
  if (finite(spacing) && spacing > 0) {
    s.col0(palette(1));
    s.join(t0, std::log10(0.05 * spacing), t1, std::log10(0.05 * spacing));
    legend.push_back({LegendEntry::kLine, palette(1), 2, 1.5,
                      fmt::format("5 % of spacing L = {:.3g} m", spacing)});
  }
  if (finite(t_form)) {
    s.col0(kForeground);
    s.lsty(3);
    s.join(t_form, y0, t_form, y1);
    s.lsty(1);
    // Right of the line, or left of it in the last third of the axis (where it would be cut).
    const bool left = t_form > t0 + 0.67 * (t1 - t0);
    const std::string text = fmt::format("in formation at {:.2f} s", t_form);
    s.ptex(t_form, y0 + 0.05 * (y1 - y0), 1.0, 0.0, left ? 1.0 : 0.0,
           (left ? text + " " : " " + text).c_str());
    legend.push_back({LegendEntry::kLine, kForeground, 3, 1.5, "time to formation"});
  }
  s.lsty(1);
  add_event_legend(run, false, legend);
  draw_legend(page, legend, PL_POSITION_INSIDE | PL_POSITION_RIGHT | PL_POSITION_TOP, 0.02, 0.08);
  draw_fault_labels(page, run);
}

}  // namespace fleetform::plot::detail
