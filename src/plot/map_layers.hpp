#pragma once
// The layers of the map figure (map_figure.cpp draws them from the bottom up): the paths and
// formation snapshots (map_paths.cpp) and the world, SLAM and pose marks (map_marks.cpp). Each
// appends its legend entries, so the legend lists them in drawing order.
#include <vector>

#include "fleetform/world/occupancy_grid.hpp"
#include "plot/run_figures.hpp"

namespace fleetform::plot::detail {

/// The navigating leader's learned map (RunData::learned_map): its unknown cells (light grey),
/// drawn first, under the world and the paths.
void draw_learned_unknown(Page& page, const world::OccupancyGrid& grid,
                          std::vector<LegendEntry>& legend);
/// Its occupied cells (dark grey), drawn over the true obstacles and under the paths.
void draw_learned_occupied(Page& page, const world::OccupancyGrid& grid,
                           std::vector<LegendEntry>& legend);
/// The navigating leader's global path at the end (RunData::planned_path), dotted.
void draw_planned_path(Page& page, const RunData& run, std::vector<LegendEntry>& legend);
/// Obstacles as filled circles.
void draw_obstacles(Page& page, const RunData& run, std::vector<LegendEntry>& legend);
/// The formation polygons at the snapshot ticks; the legend entry lists their times.
void draw_formation_snapshots(Page& page, const Style& st, std::vector<LegendEntry>& legend);
/// Single-robot tracking runs: the desired path of the control point, thin, under the path.
void draw_desired_paths(Page& page, const Style& st, std::vector<LegendEntry>& legend);
/// The robots' (axle-centre) paths, decimated so the whole map stays within the point budget.
void draw_robot_paths(Page& page, const Style& st);
/// Legend of the paths: one entry per robot for small fleets; per follower group (at most four)
/// and one for all leaders for large ones.
void add_path_legend(const Style& st, std::vector<LegendEntry>& legend);
/// SLAM: the leader's estimated path.
void draw_slam_path(Page& page, const RunData& run, std::vector<LegendEntry>& legend);
/// True landmarks as '+' marks of a fixed fraction of the map extent.
void draw_true_landmarks(Page& page, const RunData& run, double extent,
                         std::vector<LegendEntry>& legend);
/// The SLAM map: each landmark estimate as a '×' with its 95 % confidence ellipse.
void draw_landmark_estimates(Page& page, const RunData& run, double extent,
                             std::vector<LegendEntry>& legend);
/// Start and end poses.
void draw_poses(Page& page, const Style& st, double extent, std::vector<LegendEntry>& legend);

}  // namespace fleetform::plot::detail
