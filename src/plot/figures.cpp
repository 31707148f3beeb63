// The run figures (paper Figs. 4-6 style map, error and signal time series) drawn with PLplot's
// C++ API on the cairo devices (pngcairo, svgcairo).
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <functional>
#include <iterator>
#include <map>
#include <numeric>
#include <stdexcept>

#include "fleetform/common/types.hpp"
#include "fleetform/plot/plot.hpp"
#include "fleetform/slam/chi2.hpp"
#include "plot/event_marks.hpp"
#include "plot/figure_kit.hpp"
#include "plot/world_drawing.hpp"

namespace fleetform::plot {

namespace fs = std::filesystem;
using namespace detail;

namespace {

constexpr double kTwoPi = 2.0 * kPi;

/// The 95 % quantile of chi^2 with 2 dof: a position covariance scaled by it gives the 95 %
/// confidence ellipse.
double chi2_2dof_95() {
  static const double q = slam::chi2_quantile(0.95, 2);
  return q;
}

/// The two-sided 95 % band of a single run's pose NEES (3 dof).
const slam::NeesBand& pose_nees_band_95() {
  static const slam::NeesBand band = slam::average_nees_band(3, 1, 0.95);
  return band;
}

bool finite(double v) {
  return std::isfinite(v);
}

/// Per-figure context: which robots, how they are coloured.
struct Style {
  const RunData* run = nullptr;
  const PlotOptions* opt = nullptr;
  bool many = false;                   // colour by group, thin lines
  std::vector<int> color;              // colour index per robot
  std::vector<std::size_t> physical;   // robots with a body (not virtual leaders)
  std::vector<std::size_t> selection;  // robots drawn individually in time-series figures
};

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

std::pair<double, double> log_range(const Range& r) {
  // Log axes: one decade of room below the smallest positive value, a bit above the largest.
  if (!r.valid() || r.hi <= 0) return {-3.0, 0.0};
  const double lo = std::log10(std::max(r.lo, r.hi * 1e-6));
  const double hi = std::log10(r.hi);
  return {std::floor(lo - 0.05), std::ceil(hi + 0.05)};
}

// Circle / body helpers --------------------------------------------------------------------------

void circle_points(double cx, double cy, double r, int n, std::vector<double>& x,
                   std::vector<double>& y) {
  x.resize(n + 1);
  y.resize(n + 1);
  for (int k = 0; k <= n; ++k) {
    const double a = kTwoPi * k / n;
    x[k] = cx + r * std::cos(a);
    y[k] = cy + r * std::sin(a);
  }
}

/// An oriented body: circle of the body radius and a heading triangle at the nose.
void draw_body(Page& page, double x, double y, double theta, double r, int color, bool bold) {
  plstream& s = page.s();
  std::vector<double> cx, cy;
  circle_points(x, y, r, 48, cx, cy);
  s.col0(color);
  s.lsty(1);
  s.width(page.lw(bold ? 2.0 : 1.0));
  s.line(static_cast<PLINT>(cx.size()), cx.data(), cy.data());
  const double c = std::cos(theta), sn = std::sin(theta);
  double tx[4] = {x + r * c, x + 0.35 * r * c - 0.4 * r * sn, x + 0.35 * r * c + 0.4 * r * sn,
                  x + r * c};
  double ty[4] = {y + r * sn, y + 0.35 * r * sn + 0.4 * r * c, y + 0.35 * r * sn - 0.4 * r * c,
                  y + r * sn};
  if (bold) {
    s.fill(3, tx, ty);
  } else {
    s.line(4, tx, ty);
  }
  s.join(x, y, x + r * c, y + r * sn);
}

/// A virtual leader has no body: a diamond marker of size h.
void draw_diamond(Page& page, double x, double y, double h, bool bold) {
  plstream& s = page.s();
  double dx[5] = {x + h, x, x - h, x, x + h};
  double dy[5] = {y, y + h, y, y - h, y};
  s.col0(kForeground);
  s.width(page.lw(1.5));
  if (bold)
    s.fill(4, dx, dy);
  else
    s.line(5, dx, dy);
}

void draw_ellipse(plstream& s, double cx, double cy, const Ellipse& e) {
  if (!finite(e.a) || !finite(e.b)) return;
  std::vector<double> x(65), y(65);
  const double c = std::cos(e.angle_rad), sn = std::sin(e.angle_rad);
  for (int k = 0; k <= 64; ++k) {
    const double a = kTwoPi * k / 64;
    const double u = e.a * std::cos(a), v = e.b * std::sin(a);
    x[k] = cx + c * u - sn * v;
    y[k] = cy + sn * u + c * v;
  }
  s.line(65, x.data(), y.data());
}

// Figures
// ------------------------------------------------------------------------------------------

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

/// Page and viewport of the map. Margins are fixed fractions of the page width (the character
/// height follows the page width), so the axis labels, title and legend fit at any size.
struct MapLayout {
  double page_aspect = 1.0;  // height / width
  double vx0 = 0, vx1 = 1, vy0 = 0, vy1 = 1;
  bool legend_below = false;  // wide worlds: legend in columns under the map
  double legend_offset_y = 0.0;
};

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

// The map figure, drawn in layers from the bottom up; each layer appends its legend entries, so
// the legend lists them in drawing order.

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

/// Obstacles as filled circles.
void draw_obstacles(Page& page, const RunData& run, std::vector<LegendEntry>& legend) {
  plstream& s = page.s();
  std::vector<double> cx, cy;
  for (const Obstacle& o : run.world.obstacles) {
    if (!finite(o.radius_m) || o.radius_m <= 0) continue;
    circle_points(o.center.x(), o.center.y(), o.radius_m, 64, cx, cy);
    s.col0(kObstacleFill);
    s.fill(static_cast<PLINT>(cx.size()), cx.data(), cy.data());
    s.col0(kObstacleEdge);
    s.width(page.lw(1.0));
    s.line(static_cast<PLINT>(cx.size()), cx.data(), cy.data());
  }
  if (!run.world.obstacles.empty())
    legend.push_back({LegendEntry::kBox, kObstacleFill, 1, 1.0, "obstacle"});
  draw_world_shapes(page, run, legend);  // polygons, walls, bounds
}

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

/// SLAM: the leader's estimated path.
void draw_slam_path(Page& page, const RunData& run, std::vector<LegendEntry>& legend) {
  if (!run.slam) return;
  plstream& s = page.s();
  std::vector<double> ex, ey;
  const auto si = stride_indices(run.slam->t.size(), 5000);
  for (std::size_t j : si) {
    ex.push_back(run.slam->x_est[j]);
    ey.push_back(run.slam->y_est[j]);
  }
  s.col0(kSlam);
  s.lsty(2);
  s.width(page.lw(1.4));
  draw_line(s, ex, ey);
  s.lsty(1);
  legend.push_back({LegendEntry::kLine, kSlam, 2, 1.4, "leader, EKF estimate"});
}

/// True landmarks (the world's list, else the true positions in landmarks.csv) as '+' marks of
/// a fixed fraction of the map extent.
void draw_true_landmarks(Page& page, const RunData& run, double extent,
                         std::vector<LegendEntry>& legend) {
  std::vector<double> lx, ly;
  for (const auto& [px, py] : run.world.landmarks) {
    lx.push_back(px);
    ly.push_back(py);
  }
  if (lx.empty() && run.landmarks)
    for (const LandmarkRow& l : *run.landmarks)
      if (finite(l.x_true) && finite(l.y_true)) {
        lx.push_back(l.x_true);
        ly.push_back(l.y_true);
      }
  if (lx.empty()) return;
  plstream& s = page.s();
  s.col0(kLandmark);
  s.width(page.lw(1.5));
  const double h = 0.008 * extent;
  for (std::size_t j = 0; j < lx.size(); ++j) {  // a '+' of fixed world size, crisp in SVG
    s.join(lx[j] - h, ly[j], lx[j] + h, ly[j]);
    s.join(lx[j], ly[j] - h, lx[j], ly[j] + h);
  }
  legend.push_back({LegendEntry::kSymbol, kLandmark, 1, 1.0, "landmark (true)", "+", 1.2});
}

/// The SLAM map: each landmark estimate as a '×' with its 95 % confidence ellipse.
void draw_landmark_estimates(Page& page, const RunData& run, double extent,
                             std::vector<LegendEntry>& legend) {
  if (!run.landmarks) return;
  plstream& s = page.s();
  bool any = false;
  s.col0(kSlam);
  s.width(page.lw(1.2));
  const double h = 0.006 * extent;
  for (const LandmarkRow& l : *run.landmarks) {
    if (!finite(l.x_est) || !finite(l.y_est)) continue;
    any = true;
    s.join(l.x_est - h, l.y_est - h, l.x_est + h, l.y_est + h);
    s.join(l.x_est - h, l.y_est + h, l.x_est + h, l.y_est - h);
    draw_ellipse(s, l.x_est, l.y_est, confidence_ellipse_95(l.cov_xx, l.cov_xy, l.cov_yy));
  }
  if (any)
    legend.push_back(
        {LegendEntry::kSymbol, kSlam, 1, 1.0, "landmark estimate, 95 % ellipse", "×", 1.2});
}

/// Start poses: a small open square at the axle centre, turned with the heading (a diamond for a
/// virtual leader).
void draw_start_poses(Page& page, const Style& st, double extent) {
  const RunData& run = *st.run;
  const RobotSeries& rs = run.robots;
  plstream& s = page.s();
  for (std::size_t i = 0; i < run.fleet.size(); ++i) {
    const double bx = rs.x[rs.at(0, i)], by = rs.y[rs.at(0, i)], th = rs.theta[rs.at(0, i)];
    if (!finite(bx) || !finite(by)) continue;
    if (run.fleet[i].is_virtual()) {
      draw_diamond(page, bx, by, 0.012 * extent, false);
      continue;
    }
    const double h = 0.45 * body_radius(run, i), a = finite(th) ? th : 0.0;
    const double c = std::cos(a), sn = std::sin(a);
    double qx[5], qy[5];
    const double u[5] = {1, -1, -1, 1, 1}, v[5] = {1, 1, -1, -1, 1};
    for (int q = 0; q < 5; ++q) {
      qx[q] = bx + h * (c * u[q] - sn * v[q]);
      qy[q] = by + h * (sn * u[q] + c * v[q]);
    }
    s.col0(st.color[i]);
    s.lsty(1);
    s.width(page.lw(st.many ? 0.8 : 1.4));
    s.line(5, qx, qy);
  }
}

/// End poses: translucent filled bodies (small fleets) with a bold outline and heading (a filled
/// diamond for a virtual leader).
void draw_end_poses(Page& page, const Style& st, double extent) {
  const RunData& run = *st.run;
  const RobotSeries& rs = run.robots;
  plstream& s = page.s();
  const std::size_t k_end = rs.ticks() - 1;
  std::vector<double> cx, cy;
  for (std::size_t i = 0; i < run.fleet.size(); ++i) {
    const double bx = rs.x[rs.at(k_end, i)], by = rs.y[rs.at(k_end, i)];
    const double th = rs.theta[rs.at(k_end, i)];
    if (!finite(bx) || !finite(by)) continue;
    if (removed_by_fault(run, i)) continue;  // it left the world: its fault marker shows where
    if (run.fleet[i].is_virtual()) {
      draw_diamond(page, bx, by, 0.012 * extent, true);
      continue;
    }
    const double r = body_radius(run, i);
    if (!st.many) {  // large fleets: bodies are a few pixels wide, the outline suffices
      circle_points(bx, by, r, 48, cx, cy);
      s.col0(translucent(st.color[i]));
      s.fill(static_cast<PLINT>(cx.size()), cx.data(), cy.data());
    }
    draw_body(page, bx, by, finite(th) ? th : 0.0, r, st.color[i], !st.many);
  }
}

/// Start and end poses. The two stay distinguishable when a looping path ends where it started:
/// the start square shows through the translucent end disc.
void draw_poses(Page& page, const Style& st, double extent, std::vector<LegendEntry>& legend) {
  if (st.run->robots.ticks() == 0) return;
  draw_start_poses(page, st, extent);
  draw_end_poses(page, st, extent);
  legend.push_back({LegendEntry::kSymbol, kForeground, 1, 1.0, "start pose", "□", 1.3});
  legend.push_back({LegendEntry::kSymbol, kForeground, 1, 1.0, "end pose (heading ▲)", "●", 1.3});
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

/// The legend: in rows under the map for wide worlds, else in a column right of it.
void draw_map_legend(Page& page, const MapLayout& layout, const std::vector<LegendEntry>& legend) {
  if (layout.legend_below) {
    draw_legend(page, legend, PL_POSITION_OUTSIDE | PL_POSITION_BOTTOM, 0.0, layout.legend_offset_y,
                0.55, std::min<int>(3, static_cast<int>(legend.size())));
    return;
  }
  // Right of the (aspect-fitted) viewport, top-aligned with it, in subpage coordinates.
  PLFLT x0, x1, y0, y1;
  page.s().gvpd(x0, x1, y0, y1);
  draw_legend(page, legend,
              PL_POSITION_SUBPAGE | PL_POSITION_INSIDE | PL_POSITION_LEFT | PL_POSITION_TOP,
              x1 + 0.02, 1.0 - y1, 0.62);
}

void figure_map(Page& page, const Style& st) {
  const RunData& run = *st.run;
  const MapWindow w = compute_map_window(run);
  const MapLayout layout = map_layout(w);
  draw_map_grid(page, w, layout);
  const double extent = std::max(w.x_max - w.x_min, w.y_max - w.y_min);
  std::vector<LegendEntry> legend;
  draw_obstacles(page, run, legend);
  draw_formation_snapshots(page, st, legend);
  draw_desired_paths(page, st, legend);
  draw_robot_paths(page, st);
  add_path_legend(st, legend);
  draw_slam_path(page, run, legend);
  draw_true_landmarks(page, run, extent, legend);
  draw_landmark_estimates(page, run, extent, legend);
  draw_poses(page, st, extent, legend);
  draw_fault_markers(page, run, 0.012 * extent, legend);
  draw_map_frame(page, run);
  draw_map_legend(page, layout, legend);
}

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

}  // namespace

Ellipse confidence_ellipse_95(double cxx, double cxy, double cyy) {
  Ellipse e;
  if (!finite(cxx) || !finite(cxy) || !finite(cyy)) return {kNaN, kNaN, kNaN};
  // Eigenvalues of the symmetric 2x2 covariance; the major axis direction solves tan 2a =
  // 2cxy/(cxx-cyy).
  const double mean = 0.5 * (cxx + cyy);
  const double rad = std::sqrt(0.25 * (cxx - cyy) * (cxx - cyy) + cxy * cxy);
  const double l1 = std::max(mean + rad, 0.0), l2 = std::max(mean - rad, 0.0);
  e.a = std::sqrt(chi2_2dof_95() * l1);
  e.b = std::sqrt(chi2_2dof_95() * l2);
  e.angle_rad = 0.5 * std::atan2(2.0 * cxy, cxx - cyy);
  return e;
}

MapWindow compute_map_window(const RunData& run) {
  Range xr, yr;
  const RobotSeries& rs = run.robots;
  for (std::size_t i = 0; i < run.fleet.size(); ++i) {
    const double r = run.fleet[i].is_virtual() ? 0.0 : body_radius(run, i);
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

std::vector<std::string> render_figures(const fs::path& run_dir, const PlotOptions& options) {
  return render_figures(load_run(run_dir), options);
}

std::vector<std::string> render_figures(const RunData& run, const PlotOptions& options) {
  const fs::path& run_dir = run.dir;
  const Style st = make_style(run, options);
  const fs::path out = run_dir / "plots";
  fs::create_directories(out);
  const int w = std::max(options.width_px, 200);

  struct Fig {
    const char* name;
    double aspect;  // height / width
    bool enabled;
    void (*draw)(Page&, const Style&);
  };
  bool has_nn = run.nn && !run.nn->t.empty();
  bool has_slam = run.slam && !run.slam->t.empty();
  bool has_formation = run.formation && !run.formation->t.empty();
  bool has_robots = run.robots.ticks() > 0;
  // The map's page follows the world's shape (plus the legend column or rows).
  const double map_aspect = map_layout(compute_map_window(run)).page_aspect;
  const std::vector<Fig> figs = {
      {"map", map_aspect, true, figure_map},
      {"formation_errors", 0.6, has_formation, figure_formation_errors},
      {"tracking_error", 0.6, has_robots, figure_tracking_error},
      {"torques", 0.8, has_robots && !st.selection.empty(), figure_torques},
      {"nn_weights", 0.8, has_nn, figure_nn_weights},
      {"slam_error", 1.0, has_slam, figure_slam_error},
      {"slam_nees", 0.6, has_slam, figure_slam_nees},
  };
  std::vector<std::string> written;
  for (const Fig& f : figs) {
    if (!f.enabled) continue;
    const int h = static_cast<int>(std::lround(w * f.aspect));
    if (options.png) {
      Page page(out / (std::string(f.name) + ".png"), "pngcairo", w, h, options.font_scale);
      f.draw(page, st);
    }
    if (options.svg) {
      const fs::path file = out / (std::string(f.name) + ".svg");
      {
        Page page(file, "svgcairo", w, h, options.font_scale);
        f.draw(page, st);
      }
      renumber_svg_surfaces(file);
    }
    written.emplace_back(f.name);
  }
  return written;
}

}  // namespace fleetform::plot
