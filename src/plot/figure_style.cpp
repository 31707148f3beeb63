// The style shared by the run figures: robot selection and colours, labels, ranges, and the
// 95 % quantiles the SLAM figures and the map use.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "plot/run_figures.hpp"

namespace fleetform::plot::detail {

double chi2_2dof_95() {
  static const double q = slam::chi2_quantile(0.95, 2);
  return q;
}

const slam::NeesBand& pose_nees_band_95() {
  static const slam::NeesBand band = slam::average_nees_band(3, 1, 0.95);
  return band;
}

Style make_style(const RunData& run, const PlotOptions& opt) {
  Style st;
  st.run = &run;
  st.opt = &opt;
  const std::size_t n = run.fleet.size();
  for (std::size_t i = 0; i < n; ++i)
    if (!run.fleet[i].is_virtual()) st.physical.push_back(i);
  st.many = static_cast<int>(n) > opt.many_robots;
  st.color.resize(n);
  int k = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const RobotInfo& r = run.fleet[i];
    if (st.many)
      st.color[i] = r.group < 0 ? palette(7) : palette(r.group * 3 + (r.is_leader() ? 1 : 0));
    else
      st.color[i] = r.is_virtual() ? kForeground : palette(k++);
  }
  // Time-series selection: every physical robot for small fleets; else the leaders and evenly
  // spaced others, at most 8 in all.
  constexpr std::size_t kMaxSelected = 8;
  if (!st.many && st.physical.size() <= 12) {
    st.selection = st.physical;
  } else {
    for (std::size_t i : st.physical)
      if (run.fleet[i].is_leader() && st.selection.size() < 3) st.selection.push_back(i);
    std::vector<std::size_t> others;
    for (std::size_t i : st.physical)
      if (!run.fleet[i].is_leader()) others.push_back(i);
    const std::size_t want = kMaxSelected - st.selection.size();
    for (std::size_t j = 0; j < want && !others.empty(); ++j) {
      const std::size_t pick = others[j * others.size() / want];
      if (std::find(st.selection.begin(), st.selection.end(), pick) == st.selection.end())
        st.selection.push_back(pick);
    }
  }
  return st;
}

std::string robot_label(const RunData& run, std::size_t i) {
  const RobotInfo& r = run.fleet[i];
  std::string name = r.name.empty() ? fmt::format("robot {}", i) : r.name;
  return escape(name);
}

double body_radius(const RunData& run, std::size_t i) {
  const double r = run.fleet[i].body_radius_m;
  if (finite(r) && r > 0) return r;
  if (finite(run.world.body_radius_m) && run.world.body_radius_m > 0)
    return run.world.body_radius_m;
  return 0.3;
}

std::pair<double, double> log_range(const Range& r) {
  // Log axes: one decade of room below the smallest positive value, a bit above the largest.
  if (!r.valid() || r.hi <= 0) return {-3.0, 0.0};
  const double lo = std::log10(std::max(r.lo, r.hi * 1e-6));
  const double hi = std::log10(r.hi);
  return {std::floor(lo - 0.05), std::ceil(hi + 0.05)};
}

}  // namespace fleetform::plot::detail

namespace fleetform::plot {

Ellipse confidence_ellipse_95(double cxx, double cxy, double cyy) {
  Ellipse e;
  if (!detail::finite(cxx) || !detail::finite(cxy) || !detail::finite(cyy))
    return {kNaN, kNaN, kNaN};
  // Eigenvalues of the symmetric 2x2 covariance; the major axis direction solves tan 2a =
  // 2cxy/(cxx-cyy).
  const double mean = 0.5 * (cxx + cyy);
  const double rad = std::sqrt(0.25 * (cxx - cyy) * (cxx - cyy) + cxy * cxy);
  const double l1 = std::max(mean + rad, 0.0), l2 = std::max(mean - rad, 0.0);
  e.a = std::sqrt(detail::chi2_2dof_95() * l1);
  e.b = std::sqrt(detail::chi2_2dof_95() * l2);
  e.angle_rad = 0.5 * std::atan2(2.0 * cxy, cxx - cyy);
  return e;
}

}  // namespace fleetform::plot
