#pragma once
// The global planner (docs/navigation.md): A* over the cells of an occupancy grid, 8-connected
// (steps of 1 and sqrt(2) cells, no corner cutting: a diagonal step needs both side cells free),
// guided by the octile distance -- the exact cost of the best path on an empty 8-connected grid,
// so admissible and consistent and the path returned is a cheapest one. Obstacles are inflated
// by a clearance radius with an exact Euclidean distance transform of the occupied cells; unknown
// cells are free (the map is optimistic: the leader replans when its lidar sees otherwise).
//
// Using it on a grid of one's own: either fill a world::OccupancyGrid (100 occupied, 0 free, -1
// unknown) and call plan(), which inflates and plans in world coordinates, or mark blocked cells
// in a std::vector<std::uint8_t> of width * height (row-major, row 0 at the bottom) and call
// astar() on cells directly:
//
//   nav::PlannerWorkspace ws;          // keep it: re-planning with it does not allocate
//   nav::Path path;
//   nav::astar(blocked, width, height, 0.05, {0, 0}, {40, 12}, ws, path);
//   if (path.status == nav::PlanStatus::found) { /* path.cells, path.points, path.cost_m */ }
//
// Neither allocates once the workspace and the path have held a grid and a path of that size.
#include <array>
#include <cstdint>
#include <span>
#include <string_view>
#include <utility>
#include <vector>

#include "fleetform/common/named_enum.hpp"
#include "fleetform/common/types.hpp"
#include "fleetform/nav/log_odds_grid.hpp"
#include "fleetform/world/distance_transform.hpp"
#include "fleetform/world/occupancy_grid.hpp"

namespace fleetform::nav {

enum class PlanStatus { found, no_path, start_blocked, goal_blocked };

struct Path {
  PlanStatus status = PlanStatus::no_path;
  std::vector<Cell> cells;   // start to goal, consecutive cells 8-neighbours
  std::vector<Vec2> points;  // the cells' centres in the world frame (plan() only; else empty)
  double cost_m = 0.0;       // length of the cell path (resolution x (straight + sqrt 2 diagonal))
};

/// Every buffer of the planner, sized to the last grid (grown, never shrunk).
struct PlannerWorkspace {
  std::vector<std::uint8_t> occupied;  // sites of the distance transform
  std::vector<std::uint8_t> blocked;   // occupied or within the clearance
  std::vector<double> squared_distance;
  std::vector<std::int32_t> nearest;
  world::DistanceTransformScratch transform;
  std::vector<double> g;  // cost from the start, m
  std::vector<std::int32_t> parent;
  std::vector<std::uint32_t> visited;  // == search: g and parent are set in this search
  std::vector<std::uint32_t> closed;   // == search: expanded
  std::vector<std::int32_t> heap;      // binary min-heap of cells by (f, h, index)
  std::vector<std::int32_t> heap_pos;  // position of a cell in `heap`, -1 when not in it
  std::vector<double> f, h;
  std::uint32_t search = 0;
  /// Sizes every buffer for a width x height grid.
  void reserve(int width, int height);
};

/// A* from `start` to `goal` on a width x height grid whose cells with blocked[i] != 0 cannot be
/// entered; one step costs cell_size_m (sqrt 2 cell_size_m diagonally). Fills path.cells and
/// cost_m, leaves path.points empty; status start_blocked / goal_blocked when those cells are
/// blocked, no_path when the goal cannot be reached (then cells is empty). Ties between equally
/// cheap paths are broken the same way on every run. O(n log n) for n cells, worst case.
/// @pre blocked.size() == width * height, width, height >= 1, start and goal inside the grid,
///      cell_size_m > 0 and finite. @throws std::invalid_argument otherwise.
void astar(std::span<const std::uint8_t> blocked, int width, int height, double cell_size_m,
           Cell start, Cell goal, PlannerWorkspace& ws, Path& path);

/// The blocked cells of `grid` for a robot of radius `clearance_m` into ws.blocked: cells with
/// value >= 65 (occupied) and every cell whose centre is nearer than clearance_m to an occupied
/// cell's square, judged conservatively by the centres' distance: blocked when
/// |centre - occupied centre| < clearance_m + resolution / sqrt 2, so the centre of a free cell is
/// at least clearance_m from every occupied square. Unknown cells are free. O(cells).
/// @pre grid.cells.size() == width * height, width, height >= 1, clearance_m >= 0 and finite.
/// @throws std::invalid_argument otherwise.
void inflate(const world::OccupancyGrid& grid, double clearance_m, PlannerWorkspace& ws);

/// inflate() + astar() between the cells holding the world points `start` and `goal`, and the
/// cells' centres into path.points. Only an axis-aligned grid (origin yaw 0).
/// @pre as inflate(); start and goal inside the grid, origin yaw 0.
/// @throws std::invalid_argument otherwise.
void plan(const world::OccupancyGrid& grid, const Vec2& start, const Vec2& goal, double clearance_m,
          PlannerWorkspace& ws, Path& path);

/// Whether the cells path.cells[from..] are still free for clearance_m in `grid` (the map may have
/// changed since the plan): the same rule as inflate(), checked around the path's cells only,
/// O(remaining cells x (clearance / resolution)^2), no allocation. A path not `found` is not free.
/// @pre as inflate(). @throws std::invalid_argument otherwise.
bool path_is_free(const world::OccupancyGrid& grid, double clearance_m, const Path& path,
                  std::size_t from = 0);

/// The clearance a plan was made with.
enum class ClearanceUsed { preferred, fallback, none };

/// plan() with `preferred_m` (e.g. the formation's radius), and when that finds no path (for any
/// reason: the start may lie within the wider inflation) plan() again with `fallback_m` (e.g. the
/// leader's body radius). Returns which clearance gave path (none: neither; path then holds the
/// fallback's status).
/// @pre as plan() for both clearances. @throws std::invalid_argument otherwise.
ClearanceUsed plan_with_fallback(const world::OccupancyGrid& grid, const Vec2& start,
                                 const Vec2& goal, double preferred_m, double fallback_m,
                                 PlannerWorkspace& ws, Path& path);

}  // namespace fleetform::nav

template <>
struct fleetform::EnumNames<fleetform::nav::PlanStatus> {
  static constexpr std::array<std::pair<fleetform::nav::PlanStatus, std::string_view>, 4> values{
      {{fleetform::nav::PlanStatus::found, "found"},
       {fleetform::nav::PlanStatus::no_path, "no_path"},
       {fleetform::nav::PlanStatus::start_blocked, "start_blocked"},
       {fleetform::nav::PlanStatus::goal_blocked, "goal_blocked"}}};
};

template <>
struct fleetform::EnumNames<fleetform::nav::ClearanceUsed> {
  static constexpr std::array<std::pair<fleetform::nav::ClearanceUsed, std::string_view>, 3> values{
      {{fleetform::nav::ClearanceUsed::preferred, "preferred"},
       {fleetform::nav::ClearanceUsed::fallback, "fallback"},
       {fleetform::nav::ClearanceUsed::none, "none"}}};
};
