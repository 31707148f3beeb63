// The per-robot signal figures in stacked panels: wheel torques and neural-network weight norms.
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "plot/event_marks.hpp"
#include "plot/run_figures.hpp"

namespace fleetform::plot::detail {

namespace {

/// Stacked panels sharing the time axis; `values(panel, robot)` gives one robot's series.
void stacked_panels(Page& page, const Style& st, const std::vector<double>& t,
                    const std::vector<std::size_t>& robots,
                    const std::function<std::vector<double>(int, std::size_t)>& values,
                    const std::vector<std::string>& ylabels, const std::string& title) {
  plstream& s = page.s();
  const int panels = static_cast<int>(ylabels.size());
  Range tr;
  for (double v : t) tr.add(v);
  auto [t0, t1] = tr.padded(0.0);
  const double top = 0.92, bottom = 0.115, gap = 0.035;
  const double h = (top - bottom - gap * (panels - 1)) / panels;
  std::vector<LegendEntry> legend;
  for (int p = 0; p < panels; ++p) {
    std::vector<std::vector<double>> series;
    Range yr;
    for (std::size_t i : robots) {
      series.push_back(values(p, i));
      for (double v : series.back()) yr.add(v);
    }
    auto [y0, y1] = yr.padded(0.08);
    const double vy1 = top - p * (h + gap), vy0 = vy1 - h;
    draw_axes(page, 0.12, 0.95, vy0, vy1, t0, t1, y0, y1, "time [s]", ylabels[p],
              p == 0 ? title : std::string(), false, p == panels - 1);
    draw_fault_lines(page, *st.run);
    std::vector<double> tt, yy;
    for (std::size_t j = 0; j < robots.size(); ++j) {
      const std::size_t i = robots[j];
      const int color = st.many ? palette(static_cast<int>(j)) : st.color[i];
      minmax_decimate(t, series[j], 2000, tt, yy);
      s.col0(color);
      s.width(page.lw(1.4));
      draw_line(s, tt, yy);
      if (p == 0) legend.push_back({LegendEntry::kLine, color, 1, 1.6, robot_label(*st.run, i)});
    }
    if (p == 0) {
      add_event_legend(*st.run, false, legend);
      draw_legend(page, legend, PL_POSITION_INSIDE | PL_POSITION_RIGHT | PL_POSITION_TOP, 0.01,
                  0.03, 0.7, legend.size() > 4 ? 2 : 1);
      draw_fault_labels(page, *st.run);
    }
  }
}

}  // namespace

void figure_torques(Page& page, const Style& st) {
  const RobotSeries& rs = st.run->robots;
  const std::size_t ticks = rs.ticks();
  stacked_panels(
      page, st, rs.t, st.selection,
      [&](int p, std::size_t i) {
        std::vector<double> v(ticks);
        for (std::size_t k = 0; k < ticks; ++k) v[k] = (p == 0 ? rs.tau_r : rs.tau_l)[rs.at(k, i)];
        return v;
      },
      {"τ#dR#u [N m]", "τ#dL#u [N m]"}, escape(st.run->name) + ": wheel torques");
}

void figure_nn_weights(Page& page, const Style& st) {
  const NnSeries& nn = *st.run->nn;
  // Ticks of nn.csv and the per-robot series on them (NaN where a robot has no row).
  std::vector<double> t;
  std::vector<std::size_t> tick(nn.t.size());
  for (std::size_t r = 0; r < nn.t.size(); ++r) {
    if (t.empty() || nn.t[r] != t.back()) t.push_back(nn.t[r]);
    tick[r] = t.size() - 1;
  }
  std::vector<std::size_t> robots;
  std::vector<char> has(st.run->fleet.size(), 0);
  for (int i : nn.robot) has[static_cast<std::size_t>(i)] = 1;
  for (std::size_t i : st.selection)
    if (has[i]) robots.push_back(i);
  if (robots.empty())  // the selection has no NN robot: take the first few that have one
    for (std::size_t i = 0; i < has.size() && robots.size() < 8; ++i)
      if (has[i]) robots.push_back(i);
  std::map<std::size_t, std::size_t> slot;
  for (std::size_t j = 0; j < robots.size(); ++j) slot[robots[j]] = j;
  std::vector<std::vector<double>> w(robots.size(), std::vector<double>(t.size(), kNaN)), v = w;
  for (std::size_t r = 0; r < nn.t.size(); ++r) {
    auto it = slot.find(static_cast<std::size_t>(nn.robot[r]));
    if (it == slot.end()) continue;
    w[it->second][tick[r]] = nn.w_norm[r];
    v[it->second][tick[r]] = nn.v_norm[r];
  }
  stacked_panels(
      page, st, t, robots, [&](int p, std::size_t i) { return p == 0 ? w[slot[i]] : v[slot[i]]; },
      {"‖Ŵ‖#dF#u", "‖V̂‖#dF#u"}, escape(st.run->name) + ": neural-network weight norms");
}

}  // namespace fleetform::plot::detail
