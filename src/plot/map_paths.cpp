// Map layers of paths: the formation polygons at snapshot times, the desired paths of tracking
// runs, the robots' paths and their legend.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "fleetform/plot/plot.hpp"
#include "plot/map_layers.hpp"

namespace fleetform::plot::detail {

namespace {

/// Ticks of the formation-polygon snapshots on the map (paper Figs. 4-6): the start, just after
/// the formation is reached (metric time_to_formation_s, when known), the middle of the remaining
/// run and the end. Large fleets get the start, the formation time and the end only.
std::vector<std::size_t> snapshot_ticks(const RobotSeries& rs, double t_form, bool many) {
  std::vector<std::size_t> out;
  const std::size_t ticks = rs.ticks();
  if (ticks == 0) return out;
  auto tick_at = [&](double t) {  // first tick at or after t
    const auto it = std::lower_bound(rs.t.begin(), rs.t.end(), t);
    return std::min<std::size_t>(static_cast<std::size_t>(it - rs.t.begin()), ticks - 1);
  };
  std::vector<std::size_t> want = {0};
  const bool formed = finite(t_form) && t_form > rs.t.front() && t_form < rs.t.back();
  const std::size_t k_form = formed ? tick_at(t_form) : 0;
  if (formed) want.push_back(k_form);
  if (!many) {
    if (formed)
      want.push_back(tick_at(0.5 * (rs.t[k_form] + rs.t.back())));
    else
      for (double f : {1.0 / 3.0, 2.0 / 3.0})
        want.push_back(static_cast<std::size_t>(std::lround(f * static_cast<double>(ticks - 1))));
  }
  want.push_back(ticks - 1);
  std::sort(want.begin(), want.end());
  for (std::size_t k : want)
    if (out.empty() || out.back() != k) out.push_back(k);
  return out;
}

/// Followers of each group joined in angular order around their leader's control point.
void draw_formation_polygons(Page& page, const Style& st) {
  const RunData& run = *st.run;
  const RobotSeries& rs = run.robots;
  std::map<int, std::vector<std::size_t>> followers;
  std::map<int, std::size_t> leader;
  for (const RobotInfo& r : run.fleet) {
    if (r.group < 0) continue;
    if (r.is_leader())
      leader[r.group] = static_cast<std::size_t>(r.index);
    else
      followers[r.group].push_back(static_cast<std::size_t>(r.index));
  }
  plstream& s = page.s();
  const auto ticks =
      snapshot_ticks(rs, metric_or_nan(run, "/formation/time_to_formation_s"), st.many);
  for (std::size_t si = 0; si < ticks.size(); ++si) {
    const std::size_t k = ticks[si];
    const bool last = si + 1 == ticks.size();
    s.col0(last ? kPolygon : kPolygonLight);
    s.lsty(2);
    s.width(page.lw(last ? 1.6 : 1.0));
    for (const auto& [g, members] : followers) {
      if (members.size() < 2) continue;
      double cx = 0, cy = 0;
      if (auto it = leader.find(g); it != leader.end()) {
        cx = rs.px[rs.at(k, it->second)];
        cy = rs.py[rs.at(k, it->second)];
      } else {  // no leader: the followers' centroid
        for (std::size_t i : members) {
          cx += rs.px[rs.at(k, i)] / static_cast<double>(members.size());
          cy += rs.py[rs.at(k, i)] / static_cast<double>(members.size());
        }
      }
      if (!finite(cx) || !finite(cy)) continue;
      std::vector<std::pair<double, std::size_t>> order;
      for (std::size_t i : members) {
        const double x = rs.px[rs.at(k, i)], y = rs.py[rs.at(k, i)];
        if (finite(x) && finite(y)) order.emplace_back(std::atan2(y - cy, x - cx), i);
      }
      if (order.size() < 2) continue;
      std::sort(order.begin(), order.end());
      std::vector<double> x, y;
      for (const auto& [a, i] : order) {
        x.push_back(rs.px[rs.at(k, i)]);
        y.push_back(rs.py[rs.at(k, i)]);
      }
      if (order.size() > 2) {
        x.push_back(x.front());
        y.push_back(y.front());
      }
      s.line(static_cast<PLINT>(x.size()), x.data(), y.data());
    }
  }
  s.lsty(1);
}

/// One tracking robot's desired path p_d (dashed) and its control point's path P (thin).
void draw_desired_path(Page& page, const Style& st, std::size_t i) {
  const RobotSeries& rs = st.run->robots;
  plstream& s = page.s();
  const auto di = stride_indices(rs.ticks(), 5000);
  std::vector<double> dx(di.size()), dy(di.size());
  for (std::size_t j = 0; j < di.size(); ++j) {
    dx[j] = rs.pdx[rs.at(di[j], i)];
    dy[j] = rs.pdy[rs.at(di[j], i)];
  }
  s.col0(kForeground);
  s.lsty(2);
  s.width(page.lw(0.9));
  draw_line(s, dx, dy);
  // The robot's own path (drawn later) is the axle centre's; the tracked point is the look-ahead
  // point P, drawn thinly in the robot's colour so the tracking error is visible against p_d.
  for (std::size_t j = 0; j < di.size(); ++j) {
    dx[j] = rs.px[rs.at(di[j], i)];
    dy[j] = rs.py[rs.at(di[j], i)];
  }
  s.col0(st.color[i]);
  s.lsty(1);
  s.width(page.lw(0.7));
  draw_line(s, dx, dy);
}

}  // namespace

/// The formation polygons at the snapshot ticks; the legend entry lists their times.
void draw_formation_snapshots(Page& page, const Style& st, std::vector<LegendEntry>& legend) {
  const RunData& run = *st.run;
  const RobotSeries& rs = run.robots;
  draw_formation_polygons(page, st);
  bool any_group = false;
  for (const RobotInfo& r : run.fleet) any_group = any_group || (r.group >= 0 && !r.is_leader());
  if (any_group) {
    std::string when;
    for (std::size_t k :
         snapshot_ticks(rs, metric_or_nan(run, "/formation/time_to_formation_s"), st.many))
      when += fmt::format("{}{:.3g}", when.empty() ? "" : ", ", rs.t[k]);
    legend.push_back({LegendEntry::kLine, kPolygon, 2, 1.6, "formation at t = " + when + " s"});
  }
}

/// Single-robot tracking runs: the desired path of the control point, thin, under the path.
void draw_desired_paths(Page& page, const Style& st, std::vector<LegendEntry>& legend) {
  const RunData& run = *st.run;
  bool any_desired = false;
  int p_color = kForeground;
  if (!st.many)
    for (std::size_t i = 0; i < run.fleet.size(); ++i) {
      if (run.fleet[i].role != "robot") continue;
      draw_desired_path(page, st, i);
      any_desired = true;
      p_color = st.color[i];
    }
  page.s().lsty(1);
  if (any_desired)
    legend.push_back({LegendEntry::kLine, kForeground, 2, 0.9, "desired path p#dd#u"});
  if (any_desired)
    legend.push_back({LegendEntry::kLine, p_color, 1, 0.7, "control point P (thin)"});
}

/// The robots' (axle-centre) paths, decimated so the whole map stays within the point budget.
void draw_robot_paths(Page& page, const Style& st) {
  const RunData& run = *st.run;
  const RobotSeries& rs = run.robots;
  plstream& s = page.s();
  const std::size_t n = run.fleet.size();
  const std::size_t per_robot = std::clamp<std::size_t>(
      static_cast<std::size_t>(st.opt->max_points) / std::max<std::size_t>(n, 1), 50, 5000);
  const auto idx = stride_indices(rs.ticks(), per_robot);
  std::vector<double> x(idx.size()), y(idx.size());
  auto draw_path = [&](std::size_t i) {
    const RobotInfo& r = run.fleet[i];
    for (std::size_t j = 0; j < idx.size(); ++j) {
      x[j] = rs.x[rs.at(idx[j], i)];
      y[j] = rs.y[rs.at(idx[j], i)];
    }
    s.col0(st.color[i]);
    s.lsty(r.is_virtual() ? 3 : 1);
    const double base = st.many ? 0.6 : 1.6;
    s.width(page.lw(r.is_leader() ? 2.0 * base + 0.8 : base));
    draw_line(s, x, y);
  };
  // Followers first so the leaders' emphasised paths stay on top.
  for (std::size_t i = 0; i < n; ++i)
    if (!run.fleet[i].is_leader()) draw_path(i);
  for (std::size_t i = 0; i < n; ++i)
    if (run.fleet[i].is_leader()) draw_path(i);
  s.lsty(1);
}

/// Legend of the paths: one entry per robot for small fleets; per follower group (at most four)
/// and one for all leaders for large ones.
void add_path_legend(const Style& st, std::vector<LegendEntry>& legend) {
  const RunData& run = *st.run;
  const std::size_t n = run.fleet.size();
  if (!st.many) {
    for (std::size_t i = 0; i < n; ++i) {
      const RobotInfo& r = run.fleet[i];
      std::string label = robot_label(run, i);
      if (r.role != "robot" && r.name.rfind(r.role, 0) != 0)  // "leader (leader)" says it twice
        label += fmt::format(" ({})", r.is_virtual() ? "virtual leader" : r.role);
      legend.push_back({LegendEntry::kLine, st.color[i], r.is_virtual() ? 3 : 1,
                        r.is_leader() ? 4.0 : 1.6, label});
    }
    return;
  }
  std::map<int, int> seen;
  for (std::size_t i = 0; i < n && seen.size() < 4; ++i) {
    const RobotInfo& r = run.fleet[i];
    if (r.is_leader() || seen.count(r.group)) continue;
    seen[r.group] = st.color[i];
    legend.push_back(
        {LegendEntry::kLine, st.color[i], 1, 1.6,
         r.group < 0 ? std::string("robots") : fmt::format("group {} followers", r.group)});
  }
  for (std::size_t i = 0; i < n; ++i)
    if (run.fleet[i].is_leader()) {
      legend.push_back({LegendEntry::kLine, st.color[i], run.fleet[i].is_virtual() ? 3 : 1, 4.0,
                        "leader paths"});
      break;
    }
}

}  // namespace fleetform::plot::detail
