#include "fleetform/plot/slam_log_figures.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include "figure_kit.hpp"

namespace fleetform::plot {
namespace fs = std::filesystem;
using namespace detail;
namespace {

struct Box {
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  void add(double x, double y) {
    if (!std::isfinite(x) || !std::isfinite(y)) return;
    x0 = std::min(x0, x);
    x1 = std::max(x1, x);
    y0 = std::min(y0, y);
    y1 = std::max(y1, y);
  }
  bool empty() const { return !(x1 >= x0); }
};

/// The estimate in the truth frame (identity without landmark truth).
struct Aligned {
  std::vector<Vec2> map;
  std::vector<Mat2> map_cov;
  std::vector<double> tx, ty;
};

Aligned align(const slam::LogRunResult& r) {
  Aligned a;
  const slam::RigidTransform2& T = r.metrics.alignment;
  const double c = std::cos(T.angle_rad), s = std::sin(T.angle_rad);
  Mat2 R;
  R << c, -s, s, c;
  for (const slam::MapEntryEstimate& e : r.map) {
    a.map.push_back(T.apply(e.xy));
    a.map_cov.push_back(R * e.covariance * R.transpose());
  }
  for (const slam::TrajectoryRecord& t : r.trajectory) {
    const Vec2 p = T.apply(t.pose.head<2>());
    a.tx.push_back(p.x());
    a.ty.push_back(p.y());
  }
  return a;
}

void ellipse(plstream& s, const Vec2& c, const Mat2& P) {
  const Ellipse e = confidence_ellipse_95(P(0, 0), P(0, 1), P(1, 1));
  if (!std::isfinite(e.a) || !std::isfinite(e.b)) return;
  std::vector<double> x(49), y(49);
  const double ca = std::cos(e.angle_rad), sa = std::sin(e.angle_rad);
  for (int k = 0; k <= 48; ++k) {
    const double t = 2.0 * kPi * k / 48;
    const double u = e.a * std::cos(t), v = e.b * std::sin(t);
    x[k] = c.x() + ca * u - sa * v;
    y[k] = c.y() + sa * u + ca * v;
  }
  s.line(49, x.data(), y.data());
}

Box map_box(const slam::SlamLog& log, const Aligned& a) {
  Box b;
  for (const Vec2& p : a.map) b.add(p.x(), p.y());
  for (std::size_t k = 0; k < a.tx.size(); ++k) b.add(a.tx[k], a.ty[k]);
  for (const Vec2& p : log.landmark_truth) b.add(p.x(), p.y());
  for (const slam::PoseRecord& p : log.trajectory_truth) b.add(p.pose.x(), p.pose.y());
  if (b.empty()) b = {-1, 1, -1, 1};
  const double m = 0.06 * std::max({b.x1 - b.x0, b.y1 - b.y0, 1.0});
  return {b.x0 - m, b.x1 + m, b.y0 - m, b.y1 + m};
}

void figure_map(Page& page, const slam::SlamLog& log, const slam::LogRunResult& r, const Aligned& a,
                const Box& b, const PlotOptions& options) {
  plstream& s = page.s();
  const bool truth = !log.landmark_truth.empty();
  draw_axes(
      page, 0.1, 0.95, 0.1, 0.9, b.x0, b.x1, b.y0, b.y1, "x [m]", "y [m]",
      fmt::format("EKF-SLAM map ({}): {} entries for {} landmarks{}",
                  fleetform::to_string(r.config.association), r.metrics.map_entries,
                  r.metrics.true_landmarks,
                  r.metrics.map_rmse_m >= 0 ? fmt::format(", RMSE {:.3f} m", r.metrics.map_rmse_m)
                                            : std::string()));
  std::vector<LegendEntry> legend;
  const std::size_t max_points = static_cast<std::size_t>(options.max_points);
  if (!log.trajectory_truth.empty()) {
    std::vector<double> x, y;
    for (std::size_t k : stride_indices(log.trajectory_truth.size(), max_points)) {
      x.push_back(log.trajectory_truth[k].pose.x());
      y.push_back(log.trajectory_truth[k].pose.y());
    }
    s.col0(kForeground);
    s.width(page.lw(1.0));
    s.lsty(2);
    draw_line(s, x, y);
    s.lsty(1);
    legend.push_back({LegendEntry::kLine, kForeground, 2, 1.0, "trajectory (true)"});
  }
  {
    std::vector<double> x, y;
    for (std::size_t k : stride_indices(a.tx.size(), max_points)) {
      x.push_back(a.tx[k]);
      y.push_back(a.ty[k]);
    }
    s.col0(palette(0));
    s.width(page.lw(1.2));
    draw_line(s, x, y);
    legend.push_back({LegendEntry::kLine, palette(0), 1, 1.2, "trajectory (estimate)"});
  }
  const double h = 0.01 * std::max(b.x1 - b.x0, b.y1 - b.y0);
  if (truth) {
    s.col0(kLandmark);
    s.width(page.lw(1.5));
    for (const Vec2& p : log.landmark_truth) {
      s.join(p.x() - h, p.y(), p.x() + h, p.y());
      s.join(p.x(), p.y() - h, p.x(), p.y() + h);
    }
    legend.push_back({LegendEntry::kSymbol, kLandmark, 1, 1.0, "landmark (true)", "+", 1.2});
  }
  s.col0(kSlam);
  s.width(page.lw(1.2));
  for (std::size_t k = 0; k < a.map.size(); ++k) {
    const Vec2& p = a.map[k];
    s.join(p.x() - h, p.y() - h, p.x() + h, p.y() + h);
    s.join(p.x() - h, p.y() + h, p.x() + h, p.y() - h);
    ellipse(s, p, a.map_cov[k]);
  }
  legend.push_back({LegendEntry::kSymbol, kSlam, 1, 1.0, "map entry, 95 % ellipse", "×", 1.2});
  draw_legend(page, legend, PL_POSITION_INSIDE | PL_POSITION_RIGHT | PL_POSITION_TOP, 0.02, 0.02);
}

void figure_trajectory(Page& page, const slam::LogRunResult& r, const PlotOptions& options) {
  plstream& s = page.s();
  const auto& tr = r.trajectory;
  if (tr.empty()) return;
  const double t0 = tr.front().t_s, t1 = std::max(tr.back().t_s, t0 + 1e-9);
  const char* labels[3] = {"x [m]", "y [m]", "θ [rad]"};
  // Time series of a long log: a few thousand points per line keep the SVG small.
  const auto idx = stride_indices(tr.size(), std::min<std::size_t>(options.max_points, 4000));
  for (int c = 0; c < 3; ++c) {
    std::vector<double> t, est, lo, hi, truth;
    double y0 = std::numeric_limits<double>::infinity(), y1 = -y0;
    for (std::size_t k : idx) {
      const double sd = std::sqrt(std::max(tr[k].covariance(c, c), 0.0));
      t.push_back(tr[k].t_s);
      est.push_back(tr[k].pose(c));
      lo.push_back(tr[k].pose(c) - 2 * sd);
      hi.push_back(tr[k].pose(c) + 2 * sd);
      truth.push_back(tr[k].has_truth ? tr[k].truth(c) : std::numeric_limits<double>::quiet_NaN());
      for (double v : {lo.back(), hi.back(), truth.back()}) {
        if (std::isfinite(v)) {
          y0 = std::min(y0, v);
          y1 = std::max(y1, v);
        }
      }
    }
    if (!(y1 > y0)) {
      y0 -= 1;
      y1 += 1;
    }
    const double vy1 = 0.93 - c * 0.29, vy0 = vy1 - 0.24;
    draw_axes(page, 0.12, 0.95, vy0, vy1, t0, t1, y0, y1, "time [s]", labels[c],
              c == 0 ? "estimated pose, ±2σ (dashed), truth (black)" : "", false, c == 2);
    s.col0(palette(0));
    s.width(page.lw(1.2));
    draw_line(s, t, est);
    s.lsty(2);
    s.width(page.lw(0.8));
    draw_line(s, t, lo);
    draw_line(s, t, hi);
    s.lsty(1);
    s.col0(kForeground);
    s.width(page.lw(1.0));
    draw_line(s, t, truth);
  }
}

void figure_innovations(Page& page, const slam::LogRunResult& r, const PlotOptions& options) {
  plstream& s = page.s();
  const auto& in = r.innovations;
  double t0 = r.trajectory.empty() ? 0.0 : r.trajectory.front().t_s;
  double t1 = r.trajectory.empty() ? 1.0 : std::max(r.trajectory.back().t_s, t0 + 1e-9);
  const char* labels[2] = {"range innovation [m]", "bearing innovation [rad]"};
  const auto idx = stride_indices(in.size(), std::min<std::size_t>(options.max_points, 4000));
  for (int c = 0; c < 2; ++c) {
    double y = 1e-9;
    for (std::size_t k : idx) {
      y = std::max({y, std::abs(in[k].innovation.nu(c)),
                    2.0 * std::sqrt(std::max(in[k].innovation.S(c, c), 0.0))});
    }
    const double vy1 = 0.9 - c * 0.42, vy0 = vy1 - 0.34;
    draw_axes(page, 0.12, 0.95, vy0, vy1, t0, t1, -1.05 * y, 1.05 * y, "time [s]", labels[c],
              c == 0 ? fmt::format("innovations of the fused detections (dots), ±2√S (grey); mean "
                                   "NIS {:.2f} (2 if consistent)",
                                   r.metrics.mean_nis)
                     : "",
              false, c == 1);
    s.col0(kBand);
    for (std::size_t k : idx) {
      const double b = 2.0 * std::sqrt(std::max(in[k].innovation.S(c, c), 0.0));
      s.join(in[k].t_s, -b, in[k].t_s, b);
    }
    s.col0(palette(0));
    for (std::size_t k : idx) {
      const double x = in[k].t_s, v = in[k].innovation.nu(c);
      s.poin(1, &x, &v, 1);
    }
  }
}

}  // namespace

std::vector<std::string> render_slam_log_figures(const fs::path& dir, const slam::SlamLog& log,
                                                 const slam::LogRunResult& result,
                                                 const PlotOptions& options) {
  const fs::path out = dir / "plots";
  fs::create_directories(out);
  const Aligned a = align(result);
  const Box b = map_box(log, a);
  const double map_aspect = std::clamp((b.y1 - b.y0) / (b.x1 - b.x0), 0.4, 1.6);
  struct Fig {
    const char* name;
    double aspect;
    std::function<void(Page&)> draw;
  };
  const std::vector<Fig> figs = {
      {"slam_map", map_aspect, [&](Page& p) { figure_map(p, log, result, a, b, options); }},
      {"slam_trajectory", 0.9, [&](Page& p) { figure_trajectory(p, result, options); }},
      {"slam_innovations", 0.7, [&](Page& p) { figure_innovations(p, result, options); }},
  };
  std::vector<std::string> written;
  const int w = options.width_px;
  for (const Fig& f : figs) {
    const int h = static_cast<int>(std::lround(w * f.aspect));
    if (options.png) {
      require_device("pngcairo");
      Page page(out / (std::string(f.name) + ".png"), "pngcairo", w, h, options.font_scale);
      f.draw(page);
    }
    if (options.svg) {
      require_device("svgcairo");
      const fs::path file = out / (std::string(f.name) + ".svg");
      {
        Page page(file, "svgcairo", w, h, options.font_scale);
        f.draw(page);
      }
      renumber_svg_surfaces(file);
    }
    written.emplace_back(f.name);
  }
  return written;
}

}  // namespace fleetform::plot
