// The SLAM figures: the leader's pose error with its ±2σ band, and the pose NEES against its χ²
// 95 % band, with sensor outages shaded.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "plot/event_marks.hpp"
#include "plot/run_figures.hpp"

namespace fleetform::plot::detail {

void figure_slam_error(Page& page, const Style& st) {
  const SlamSeries& sl = *st.run->slam;
  plstream& s = page.s();
  const std::size_t n = sl.t.size();
  std::vector<double> e[3], sig[3];
  for (auto& v : e) v.resize(n);
  for (auto& v : sig) v.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    // Plotted in mm and mrad: pose errors are centimetre-scale, and PLplot's "(x10^-2)" axis
    // exponent label would collide with the stacked panels.
    e[0][k] = 1e3 * (sl.x_est[k] - sl.x[k]);
    e[1][k] = 1e3 * (sl.y_est[k] - sl.y[k]);
    double d =
        std::fmod(sl.theta_est[k] - sl.theta[k] + 0.5 * kTwoPi, kTwoPi);  // wrap to [-pi, pi)
    if (d < 0) d += kTwoPi;
    e[2][k] = 1e3 * (d - 0.5 * kTwoPi);
    sig[0][k] = 2e3 * std::sqrt(std::max(sl.cov_xx[k], 0.0));
    sig[1][k] = 2e3 * std::sqrt(std::max(sl.cov_yy[k], 0.0));
    sig[2][k] = 2e3 * std::sqrt(std::max(sl.cov_thetatheta[k], 0.0));
  }
  Range tr;
  for (double v : sl.t) tr.add(v);
  auto [t0, t1] = tr.padded(0.0);
  const char* labels[3] = {"x error [mm]", "y error [mm]", "θ error [mrad]"};
  const double top = 0.92, bottom = 0.1, gap = 0.03;
  const double h = (top - bottom - 2 * gap) / 3;
  for (int p = 0; p < 3; ++p) {
    Range yr;
    for (std::size_t k = 0; k < n; ++k) {
      yr.add(e[p][k]);
      yr.add(sig[p][k]);
      yr.add(-sig[p][k]);
    }
    auto [y0, y1] = yr.padded(0.08);
    const double vy1 = top - p * (h + gap), vy0 = vy1 - h;
    draw_axes(page, 0.13, 0.95, vy0, vy1, t0, t1, y0, y1, "time [s]", labels[p],
              p == 0 ? escape(st.run->name) + ": EKF-SLAM pose error (estimate − truth)" : "",
              false, p == 2);
    shade_outages(page, *st.run);
    draw_fault_lines(page, *st.run);
    std::vector<double> tt, yy, neg(n);
    for (std::size_t k = 0; k < n; ++k) neg[k] = -sig[p][k];
    s.col0(kBand);
    s.lsty(2);
    s.width(page.lw(1.4));
    minmax_decimate(sl.t, sig[p], 2000, tt, yy);
    draw_line(s, tt, yy);
    minmax_decimate(sl.t, neg, 2000, tt, yy);
    draw_line(s, tt, yy);
    s.lsty(1);
    s.col0(palette(0));
    s.width(page.lw(1.6));
    minmax_decimate(sl.t, e[p], 2000, tt, yy);
    draw_line(s, tt, yy);
    if (p == 0) {
      std::vector<LegendEntry> legend = {
          {LegendEntry::kLine, palette(0), 1, 1.6, "error"},
          {LegendEntry::kLine, kBand, 2, 1.4, "±2σ (EKF covariance)"}};
      add_event_legend(*st.run, true, legend);
      draw_legend(page, legend, PL_POSITION_INSIDE | PL_POSITION_RIGHT | PL_POSITION_TOP, 0.01,
                  0.03, 0.7, 2);
      draw_fault_labels(page, *st.run);
    }
  }
}

void figure_slam_nees(Page& page, const Style& st) {
  const RunData& run = *st.run;
  const SlamSeries& sl = *run.slam;
  plstream& s = page.s();
  Range yr, tr;
  double sum = 0;
  std::size_t cnt = 0;
  for (std::size_t k = 0; k < sl.t.size(); ++k) {
    tr.add(sl.t[k]);
    if (sl.nees[k] > 0) yr.add(sl.nees[k]);
    if (finite(sl.nees[k])) {
      sum += sl.nees[k];
      ++cnt;
    }
  }
  const slam::NeesBand& band = pose_nees_band_95();
  yr.add(band.lower);
  yr.add(band.upper);
  auto [y0, y1] = log_range(yr);
  auto [t0, t1] = tr.padded(0.0);
  const double floor_v = std::pow(10.0, y0);
  draw_axes(page, 0.12, 0.95, 0.13, 0.9, t0, t1, y0, y1, "time [s]", "pose NEES",
            escape(run.name) + ": EKF-SLAM consistency", true);
  shade_outages(page, run);
  draw_fault_lines(page, run);
  std::vector<double> tt, yy;
  minmax_decimate(sl.t, sl.nees, 2000, tt, yy);
  for (double& v : yy)
    if (finite(v)) v = std::log10(std::max(v, floor_v));
  s.col0(palette(0));
  s.width(page.lw(1.4));
  draw_line(s, tt, yy);
  s.col0(kBand);
  s.lsty(2);
  s.width(page.lw(1.6));
  s.join(t0, std::log10(band.lower), t1, std::log10(band.lower));
  s.join(t0, std::log10(band.upper), t1, std::log10(band.upper));
  std::vector<LegendEntry> legend = {
      {LegendEntry::kLine, palette(0), 1, 1.4, "NEES ε(t)"},
      {LegendEntry::kLine, kBand, 2, 1.6,
       fmt::format("χ²#d3#u 95 % band [{:.3f}, {:.3f}]", band.lower, band.upper)}};
  const double mean = cnt ? sum / static_cast<double>(cnt) : kNaN;
  if (finite(mean) && mean > 0) {
    s.col0(kForeground);
    s.lsty(3);
    s.join(t0, std::log10(mean), t1, std::log10(mean));
    legend.push_back({LegendEntry::kLine, kForeground, 3, 1.6, fmt::format("mean {:.2f}", mean)});
  }
  s.lsty(1);
  add_event_legend(run, true, legend);
  draw_legend(page, legend, PL_POSITION_INSIDE | PL_POSITION_RIGHT | PL_POSITION_BOTTOM, 0.02,
              0.04);
  draw_fault_labels(page, run);
}

}  // namespace fleetform::plot::detail
