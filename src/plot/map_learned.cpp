// The learned map of a navigating leader (map.yaml + map.pgm of the run folder, the grid at the
// end of the run) on the map figure: unknown cells light grey under everything, occupied cells
// dark grey over the true obstacles, free cells white, so that what the lidar mapped can be
// compared with the world and with the paths drawn on top; and the global path planned last.
#include <cmath>

#include "fleetform/common/types.hpp"
#include "plot/map_layers.hpp"
#include "plot/map_runs.hpp"
#include "plot/world_drawing.hpp"

namespace fleetform::plot::detail {

namespace {

/// The runs of cells satisfying `keep` as filled rectangles of colour `color`.
template <class Keep>
void fill_cells(Page& page, const world::OccupancyGrid& grid, int color, Keep keep) {
  page.s().col0(color);
  fill_cell_runs(page, grid, cell_runs(grid, keep));
}

}  // namespace

void draw_learned_unknown(Page& page, const world::OccupancyGrid& grid,
                          std::vector<LegendEntry>& legend) {
  fill_cells(page, grid, kMapUnknown, [](std::int8_t v) { return v < 0; });
  legend.push_back({LegendEntry::kBox, kMapUnknown, 1, 1.0, "learned map: unknown"});
}

void draw_learned_occupied(Page& page, const world::OccupancyGrid& grid,
                           std::vector<LegendEntry>& legend) {
  fill_cells(page, grid, kMapOccupied, [](std::int8_t v) { return v >= world::kCellOccupied; });
  legend.push_back({LegendEntry::kBox, kMapOccupied, 1, 1.0, "learned map: occupied"});
}

void draw_planned_path(Page& page, const RunData& run, std::vector<LegendEntry>& legend) {
  if (run.planned_path.size() < 2) return;
  std::vector<double> x, y;
  for (const Vec2& p : run.planned_path) {
    x.push_back(p.x());
    y.push_back(p.y());
  }
  plstream& s = page.s();
  s.col0(kForeground);
  s.lsty(3);
  s.width(page.lw(1.2));
  s.line(static_cast<PLINT>(x.size()), x.data(), y.data());
  s.lsty(1);
  legend.push_back({LegendEntry::kLine, kForeground, 3, 1.2, "planned path at the end"});
}

}  // namespace fleetform::plot::detail
