// The world's polygons, walls and bounds on the map figure.
#include "plot/world_drawing.hpp"

#include <cmath>

#include "fleetform/common/types.hpp"
#include "fleetform/world/occupancy_grid.hpp"
#include "plot/map_runs.hpp"

namespace fleetform::plot::detail {
namespace {

void fill_outline(Page& page, std::vector<double>& x, std::vector<double>& y) {
  plstream& s = page.s();
  s.col0(kObstacleFill);
  s.fill(static_cast<PLINT>(x.size()), x.data(), y.data());
  x.push_back(x.front());
  y.push_back(y.front());
  s.col0(kObstacleEdge);
  s.width(page.lw(1.0));
  s.line(static_cast<PLINT>(x.size()), x.data(), y.data());
}

void fill_only(Page& page, std::vector<double>& x, std::vector<double>& y) {
  page.s().col0(kObstacleFill);
  page.s().fill(static_cast<PLINT>(x.size()), x.data(), y.data());
}

/// The occupied cells of the map as filled rectangles, one per run of occupied cells in a row
/// (placed by the map's origin: translation, then yaw). A map that cannot be read is not drawn
/// (the run itself read it).
void draw_map(Page& page, const std::string& path) {
  world::OccupancyGrid grid;
  try {
    grid = world::load_map(path);
  } catch (const std::exception&) {
    return;
  }
  page.s().col0(kObstacleEdge);
  fill_cell_runs(page, grid, occupied_runs(grid));
}

}  // namespace

void fill_cell_runs(Page& page, const world::OccupancyGrid& grid,
                    std::span<const OccupiedRun> runs) {
  const double c = std::cos(grid.origin.z()), s = std::sin(grid.origin.z());
  const double res = grid.resolution_m;
  auto to_world = [&](double u, double v) {  // map-frame metres -> world
    return Vec2(grid.origin.x() + c * u - s * v, grid.origin.y() + s * u + c * v);
  };
  double x[4], y[4];
  for (const OccupiedRun& r : runs) {
    const Vec2 corners[4] = {to_world(r.first_col * res, r.row * res),
                             to_world(r.end_col * res, r.row * res),
                             to_world(r.end_col * res, (r.row + 1) * res),
                             to_world(r.first_col * res, (r.row + 1) * res)};
    for (int k = 0; k < 4; ++k) {
      x[k] = corners[k].x();
      y[k] = corners[k].y();
    }
    page.s().fill(4, x, y);
  }
}

void draw_world_shapes(Page& page, const RunData& run, std::vector<LegendEntry>& legend) {
  const WorldGeometry& w = run.world;
  std::vector<double> x, y;
  for (const std::vector<Vec2>& polygon : w.polygons) {
    if (polygon.size() < 3) continue;
    x.clear();
    y.clear();
    for (const Vec2& p : polygon) {
      x.push_back(p.x());
      y.push_back(p.y());
    }
    fill_outline(page, x, y);
  }
  for (const WorldGeometry::Wall& wall : w.walls) {
    const double r = 0.5 * wall.thickness_m;
    if (!(r > 0.0)) continue;
    for (std::size_t k = 0; k + 1 < wall.points.size(); ++k) {
      const Vec2 a = wall.points[k], b = wall.points[k + 1];
      const Vec2 d = b - a;
      if (!(d.norm() > 0.0)) continue;
      const Vec2 n = Vec2(-d.y(), d.x()) / d.norm() * r;
      x = {a.x() + n.x(), b.x() + n.x(), b.x() - n.x(), a.x() - n.x()};
      y = {a.y() + n.y(), b.y() + n.y(), b.y() - n.y(), a.y() - n.y()};
      fill_only(page, x, y);
    }
    for (const Vec2& p : wall.points) {  // rounded ends and joints
      x.clear();
      y.clear();
      for (int i = 0; i < 24; ++i) {
        const double t = 2.0 * kPi * i / 24;
        x.push_back(p.x() + r * std::cos(t));
        y.push_back(p.y() + r * std::sin(t));
      }
      fill_only(page, x, y);
    }
  }
  if (!w.map.empty()) draw_map(page, w.map);
  if (w.bounds) {
    const Vec2 lo = w.bounds->first, hi = w.bounds->second;
    x = {lo.x(), hi.x(), hi.x(), lo.x(), lo.x()};
    y = {lo.y(), lo.y(), hi.y(), hi.y(), lo.y()};
    page.s().col0(kObstacleEdge);
    page.s().width(page.lw(2.0));
    page.s().line(5, x.data(), y.data());
  }
  if (w.obstacles.empty() && (!w.polygons.empty() || !w.walls.empty() || !w.map.empty())) {
    legend.push_back({LegendEntry::kBox, kObstacleFill, 1, 1.0, "obstacle"});
  }
}

}  // namespace fleetform::plot::detail
