// Map layers of marks: obstacles, the SLAM estimate and landmarks with their 95 % ellipses, and
// the robots' start and end poses.
#include <cmath>
#include <vector>

#include "plot/event_marks.hpp"
#include "plot/map_layers.hpp"
#include "plot/world_drawing.hpp"

namespace fleetform::plot::detail {

namespace {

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

}  // namespace

/// Obstacles as filled circles, then every other geometry of the world.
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
  draw_world_shapes(page, run, legend);  // polygons, walls, bounds, the map's occupied cells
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

/// Start and end poses. The two stay distinguishable when a looping path ends where it started:
/// the start square shows through the translucent end disc.
void draw_poses(Page& page, const Style& st, double extent, std::vector<LegendEntry>& legend) {
  if (st.run->robots.ticks() == 0) return;
  draw_start_poses(page, st, extent);
  draw_end_poses(page, st, extent);
  legend.push_back({LegendEntry::kSymbol, kForeground, 1, 1.0, "start pose", "□", 1.3});
  legend.push_back({LegendEntry::kSymbol, kForeground, 1, 1.0, "end pose (heading ▲)", "●", 1.3});
}

}  // namespace fleetform::plot::detail
