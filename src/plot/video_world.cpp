// Polygons, walls, map cells and lidar beams in the video, drawn as the replay draws them.
#include "plot/video_world.hpp"

#include <algorithm>
#include <cmath>

#include "fleetform/world/occupancy_grid.hpp"
#include "plot/map_runs.hpp"

namespace fleetform::plot::detail {

VideoWorld::VideoWorld(const RunData& run) : run_(run) {
  if (!run.world.map.empty()) {
    try {
      const world::OccupancyGrid grid = world::load_map(run.world.map);
      const double c = std::cos(grid.origin.z()), s = std::sin(grid.origin.z());
      const double res = grid.resolution_m;
      auto to_world = [&](double u, double v) {  // map-frame metres -> world (translate, yaw)
        return Vec2(grid.origin.x() + c * u - s * v, grid.origin.y() + s * u + c * v);
      };
      for (const OccupiedRun& r : occupied_runs(grid)) {
        map_quads_.push_back(to_world(r.first_col * res, r.row * res));
        map_quads_.push_back(to_world(r.end_col * res, r.row * res));
        map_quads_.push_back(to_world(r.end_col * res, (r.row + 1) * res));
        map_quads_.push_back(to_world(r.first_col * res, (r.row + 1) * res));
      }
    } catch (const std::exception&) {
      map_quads_.clear();  // the run read the map; one moved away since is not drawn
    }
  }
  if (run.scans) {
    const ScanSeries& s = *run.scans;
    for (std::size_t r = 0; r < s.size(); ++r) {
      if (scans_.empty() || s.t[r] != scans_.back().t_s || s.robot[r] != scans_.back().robot ||
          s.beam[r] == 0) {
        scans_.push_back({s.t[r], s.robot[r], r, 0});
      }
      ++scans_.back().beams;
    }
  }
}

void VideoWorld::draw_geometry(cairo_t* cr, const VideoView& view, double ui) const {
  const double scale = view.scale_px_per_m;
  cairo_set_source_rgb(cr, 190 / 255.0, 190 / 255.0, 190 / 255.0);
  for (const std::vector<Vec2>& polygon : run_.world.polygons) {
    if (polygon.size() < 3) continue;
    cairo_move_to(cr, view.u(polygon[0].x()), view.v(polygon[0].y()));
    for (std::size_t k = 1; k < polygon.size(); ++k)
      cairo_line_to(cr, view.u(polygon[k].x()), view.v(polygon[k].y()));
    cairo_close_path(cr);
  }
  cairo_fill_preserve(cr);
  cairo_set_source_rgb(cr, 110 / 255.0, 110 / 255.0, 110 / 255.0);
  cairo_set_line_width(cr, ui);
  cairo_stroke(cr);
  cairo_set_source_rgb(cr, 190 / 255.0, 190 / 255.0, 190 / 255.0);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  for (const WorldGeometry::Wall& wall : run_.world.walls) {
    if (wall.points.empty() || !(wall.thickness_m > 0.0)) continue;
    cairo_move_to(cr, view.u(wall.points[0].x()), view.v(wall.points[0].y()));
    for (std::size_t k = 1; k < wall.points.size(); ++k)
      cairo_line_to(cr, view.u(wall.points[k].x()), view.v(wall.points[k].y()));
    cairo_set_line_width(cr, wall.thickness_m * scale);
    cairo_stroke(cr);
  }
  cairo_set_source_rgb(cr, 110 / 255.0, 110 / 255.0, 110 / 255.0);
  for (std::size_t q = 0; q + 3 < map_quads_.size(); q += 4) {
    cairo_move_to(cr, view.u(map_quads_[q].x()), view.v(map_quads_[q].y()));
    for (std::size_t k = 1; k < 4; ++k)
      cairo_line_to(cr, view.u(map_quads_[q + k].x()), view.v(map_quads_[q + k].y()));
    cairo_close_path(cr);
  }
  cairo_fill(cr);
  if (run_.world.bounds) {
    const Vec2 lo = run_.world.bounds->first, hi = run_.world.bounds->second;
    cairo_rectangle(cr, view.u(lo.x()), view.v(hi.y()), (hi.x() - lo.x()) * scale,
                    (hi.y() - lo.y()) * scale);
    cairo_set_line_width(cr, 2 * ui);
    cairo_stroke(cr);
  }
}

void VideoWorld::draw_beams(cairo_t* cr, const VideoView& view, double ui, double t_s,
                            const std::vector<Vec3>& poses) const {
  if (scans_.empty()) return;
  // The scans at or before t: the last of each robot (scans are in time order).
  const auto end = std::upper_bound(scans_.begin(), scans_.end(), t_s + 1e-9,
                                    [](double t, const Scan& s) { return t < s.t_s; });
  if (end == scans_.begin()) return;
  const ScanSeries& s = *run_.scans;
  const double latest_t = std::prev(end)->t_s;
  cairo_set_source_rgba(cr, 220 / 255.0, 60 / 255.0, 0, 0.35);
  cairo_set_line_width(cr, std::max(0.5, 0.7 * ui));
  // Each robot's latest scan: walk back from the newest, marking robots seen (robots scan at
  // their own rates; scans more than a second older than the newest are not drawn).
  seen_.assign(poses.size(), 0);
  for (auto it = std::prev(end);; --it) {
    if (it->t_s < latest_t - 1.0) break;
    const auto robot = static_cast<std::size_t>(it->robot);
    if (it->robot >= 0 && robot < poses.size() && !seen_[robot]) {
      seen_[robot] = 1;
      const Vec3& p = poses[robot];
      if (std::isfinite(p.x())) {
        const double u0 = view.u(p.x()), v0 = view.v(p.y());
        for (std::size_t b = 0; b < it->beams; ++b) {
          const std::size_t r = it->first + b;
          const double a = p.z() + s.angle[r];
          cairo_move_to(cr, u0, v0);
          cairo_line_to(cr, view.u(p.x() + s.range[r] * std::cos(a)),
                        view.v(p.y() + s.range[r] * std::sin(a)));
        }
      }
    }
    if (it == scans_.begin()) break;
  }
  cairo_stroke(cr);
}

}  // namespace fleetform::plot::detail
