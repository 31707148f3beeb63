#pragma once
// Amanatides and Woo's exact traversal ("A Fast Voxel Traversal Algorithm for Ray Tracing",
// Eurographics 1987) of the cells a segment crosses, in continuous cell coordinates (cell (c, r)
// covers [c, c + 1) x [r, r + 1)), clipped to a width x height grid first (Liang and Barsky).
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "fleetform/common/types.hpp"

namespace fleetform::nav::detail {

/// Calls visit(col, row) for every cell of the grid that the segment a -> b crosses, in order
/// from a. Nothing when the segment misses the grid. At a corner crossed exactly, one of the two
/// side cells is visited (the segment touches both only in a point).
template <class Visit>
void traverse_cells(const Vec2& a, const Vec2& b, int width, int height, Visit&& visit) {
  const Vec2 d = b - a;
  double t0 = 0.0, t1 = 1.0;
  const double p[4] = {-d.x(), d.x(), -d.y(), d.y()};
  const double q[4] = {a.x(), width - a.x(), a.y(), height - a.y()};
  for (int k = 0; k < 4; ++k) {
    if (p[k] == 0.0) {
      if (q[k] < 0.0) return;  // parallel to this side and outside it
      continue;
    }
    const double t = q[k] / p[k];
    if (p[k] < 0.0) {
      t0 = std::max(t0, t);
    } else {
      t1 = std::min(t1, t);
    }
  }
  if (t0 > t1) return;
  const Vec2 p0 = a + t0 * d, p1 = a + t1 * d;
  auto cell = [](double v, int n) { return std::clamp(static_cast<int>(std::floor(v)), 0, n - 1); };
  int x = cell(p0.x(), width), y = cell(p0.y(), height);
  const int x_end = cell(p1.x(), width), y_end = cell(p1.y(), height);
  const int sx = d.x() > 0.0 ? 1 : (d.x() < 0.0 ? -1 : 0);
  const int sy = d.y() > 0.0 ? 1 : (d.y() < 0.0 ? -1 : 0);
  constexpr double kInf = std::numeric_limits<double>::infinity();
  // Parameters t (along a -> b) at which the segment crosses the next column / row boundary and
  // the parameter length of one cell along each axis.
  const double dt_x = sx != 0 ? 1.0 / std::abs(d.x()) : kInf;
  const double dt_y = sy != 0 ? 1.0 / std::abs(d.y()) : kInf;
  double t_x = sx > 0 ? (x + 1 - a.x()) / d.x() : (sx < 0 ? (x - a.x()) / d.x() : kInf);
  double t_y = sy > 0 ? (y + 1 - a.y()) / d.y() : (sy < 0 ? (y - a.y()) / d.y() : kInf);
  const int steps = std::abs(x_end - x) + std::abs(y_end - y);
  visit(x, y);
  for (int k = 0; k < steps; ++k) {
    if (t_x < t_y) {
      x += sx;
      t_x += dt_x;
    } else {
      y += sy;
      t_y += dt_y;
    }
    if (x < 0 || y < 0 || x >= width || y >= height) return;
    visit(x, y);
  }
}

}  // namespace fleetform::nav::detail
