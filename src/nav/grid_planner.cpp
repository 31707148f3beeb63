#include "fleetform/nav/grid_planner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "fleetform/nav/ros_map_writer.hpp"

namespace fleetform::nav {

namespace {

constexpr double kSqrt2 = 1.41421356237309504880;

// Octile distance in cells: the cost of the cheapest 8-connected path on an empty grid.
double octile(int dx, int dy) {
  dx = std::abs(dx);
  dy = std::abs(dy);
  return std::max(dx, dy) + (kSqrt2 - 1.0) * std::min(dx, dy);
}

// The inflation radius in cells, squared: blocked when the squared centre distance (an integer)
// to an occupied cell is below it (inflate()'s rule, shared with path_is_free()).
double blocked_below_squared(double clearance_m, double resolution_m) {
  const double r = clearance_m / resolution_m + 1.0 / kSqrt2;
  return r * r;
}

void check_grid(const world::OccupancyGrid& grid, double clearance_m, const char* who) {
  if (grid.width < 1 || grid.height < 1 ||
      grid.cells.size() != static_cast<std::size_t>(grid.width) * grid.height) {
    throw std::invalid_argument(std::string(who) + ": the grid needs width * height >= 1 cells");
  }
  if (!std::isfinite(grid.resolution_m) || !(grid.resolution_m > 0.0) || !grid.origin.allFinite()) {
    throw std::invalid_argument(std::string(who) + ": resolution must be > 0, the origin finite");
  }
  if (!std::isfinite(clearance_m) || clearance_m < 0.0)
    throw std::invalid_argument(std::string(who) + ": clearance_m must be >= 0 and finite");
}

// The min-heap of A*'s open cells with decrease-key (each cell at most once in it, so its size is
// bounded by the cell count and it never grows past the reserved buffer).
class OpenHeap {
 public:
  explicit OpenHeap(PlannerWorkspace& ws) : ws_(ws) { ws_.heap.clear(); }
  bool empty() const { return ws_.heap.empty(); }
  void push_or_decrease(std::int32_t cell) {
    std::int32_t pos = ws_.heap_pos[cell];
    if (pos < 0) {
      pos = static_cast<std::int32_t>(ws_.heap.size());
      ws_.heap.push_back(cell);
      ws_.heap_pos[cell] = pos;
    }
    sift_up(pos);
  }
  std::int32_t pop() {
    const std::int32_t top = ws_.heap.front();
    ws_.heap_pos[top] = -1;
    const std::int32_t last = ws_.heap.back();
    ws_.heap.pop_back();
    if (!ws_.heap.empty()) {
      ws_.heap[0] = last;
      ws_.heap_pos[last] = 0;
      sift_down(0);
    }
    return top;
  }
  // Leaves no cell marked as in the heap (for the next search).
  void clear() {
    for (const std::int32_t c : ws_.heap) ws_.heap_pos[c] = -1;
    ws_.heap.clear();
  }

 private:
  // Ordered by f, then h (deeper towards the goal first), then the cell index: a total order, so
  // the search and its path are the same on every run.
  bool before(std::int32_t a, std::int32_t b) const {
    if (ws_.f[a] != ws_.f[b]) return ws_.f[a] < ws_.f[b];
    if (ws_.h[a] != ws_.h[b]) return ws_.h[a] < ws_.h[b];
    return a < b;
  }
  void place(std::int32_t pos, std::int32_t cell) {
    ws_.heap[pos] = cell;
    ws_.heap_pos[cell] = pos;
  }
  void sift_up(std::int32_t pos) {
    const std::int32_t cell = ws_.heap[pos];
    while (pos > 0) {
      const std::int32_t up = (pos - 1) / 2;
      if (!before(cell, ws_.heap[up])) break;
      place(pos, ws_.heap[up]);
      pos = up;
    }
    place(pos, cell);
  }
  void sift_down(std::int32_t pos) {
    const std::int32_t n = static_cast<std::int32_t>(ws_.heap.size());
    const std::int32_t cell = ws_.heap[pos];
    while (true) {
      std::int32_t child = 2 * pos + 1;
      if (child >= n) break;
      if (child + 1 < n && before(ws_.heap[child + 1], ws_.heap[child])) ++child;
      if (!before(ws_.heap[child], cell)) break;
      place(pos, ws_.heap[child]);
      pos = child;
    }
    place(pos, cell);
  }

  PlannerWorkspace& ws_;
};

}  // namespace

void PlannerWorkspace::reserve(int width, int height) {
  const std::size_t n = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  if (occupied.size() < n) {
    occupied.resize(n);
    blocked.resize(n);
    squared_distance.resize(n);
    nearest.resize(n);
    g.resize(n);
    parent.resize(n);
    visited.resize(n, 0);
    closed.resize(n, 0);
    heap_pos.resize(n, -1);
    f.resize(n);
    h.resize(n);
    heap.reserve(n);
  }
  transform.reserve(width, height);
}

void astar(std::span<const std::uint8_t> blocked, int width, int height, double cell_size_m,
           Cell start, Cell goal, PlannerWorkspace& ws, Path& path) {
  if (width < 1 || height < 1 ||
      blocked.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height)) {
    throw std::invalid_argument("astar: blocked must hold width * height >= 1 cells");
  }
  if (!std::isfinite(cell_size_m) || !(cell_size_m > 0.0))
    throw std::invalid_argument("astar: cell_size_m must be > 0 and finite");
  auto inside = [&](const Cell& c) {
    return c.col >= 0 && c.row >= 0 && c.col < width && c.row < height;
  };
  if (!inside(start) || !inside(goal))
    throw std::invalid_argument("astar: the start and the goal must be cells of the grid");
  path.cells.clear();
  path.points.clear();
  path.cost_m = 0.0;
  auto index = [&](const Cell& c) {
    return static_cast<std::int32_t>(static_cast<std::size_t>(c.row) * width + c.col);
  };
  if (blocked[index(start)]) {
    path.status = PlanStatus::start_blocked;
    return;
  }
  if (blocked[index(goal)]) {
    path.status = PlanStatus::goal_blocked;
    return;
  }
  ws.reserve(width, height);
  if (++ws.search == 0) {  // the stamps wrapped: start them afresh
    std::fill(ws.visited.begin(), ws.visited.end(), 0u);
    std::fill(ws.closed.begin(), ws.closed.end(), 0u);
    ws.search = 1;
  }
  const std::uint32_t search = ws.search;
  OpenHeap open(ws);
  const std::int32_t s = index(start), t = index(goal);
  ws.g[s] = 0.0;
  ws.parent[s] = -1;
  ws.h[s] = octile(goal.col - start.col, goal.row - start.row);
  ws.f[s] = ws.h[s];
  ws.visited[s] = search;
  open.push_or_decrease(s);
  static constexpr int kDx[8] = {1, -1, 0, 0, 1, 1, -1, -1};
  static constexpr int kDy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  bool reached = false;
  while (!open.empty()) {
    const std::int32_t cur = open.pop();
    if (cur == t) {
      reached = true;
      break;
    }
    ws.closed[cur] = search;
    const int cx = cur % width, cy = cur / width;
    for (int k = 0; k < 8; ++k) {
      const int nx = cx + kDx[k], ny = cy + kDy[k];
      if (nx < 0 || ny < 0 || nx >= width || ny >= height) continue;
      const std::int32_t nb = ny * width + nx;
      if (blocked[nb] || ws.closed[nb] == search) continue;
      const bool diagonal = k >= 4;
      // No corner cutting: a diagonal step passes between its two side cells.
      if (diagonal && (blocked[cy * width + nx] || blocked[ny * width + cx])) continue;
      const double g = ws.g[cur] + (diagonal ? kSqrt2 : 1.0);
      if (ws.visited[nb] == search && !(g < ws.g[nb])) continue;
      if (ws.visited[nb] != search) {
        ws.visited[nb] = search;
        ws.h[nb] = octile(goal.col - nx, goal.row - ny);
      }
      ws.g[nb] = g;
      ws.f[nb] = g + ws.h[nb];
      ws.parent[nb] = cur;
      open.push_or_decrease(nb);
    }
  }
  open.clear();
  if (!reached) {
    path.status = PlanStatus::no_path;
    return;
  }
  path.status = PlanStatus::found;
  path.cost_m = ws.g[t] * cell_size_m;
  for (std::int32_t c = t; c >= 0; c = ws.parent[c]) path.cells.push_back({c % width, c / width});
  std::reverse(path.cells.begin(), path.cells.end());
}

void inflate(const world::OccupancyGrid& grid, double clearance_m, PlannerWorkspace& ws) {
  check_grid(grid, clearance_m, "inflate");
  ws.reserve(grid.width, grid.height);
  const std::size_t n = grid.cells.size();
  for (std::size_t i = 0; i < n; ++i) ws.occupied[i] = grid.cells[i] >= kRosMapOccupiedFrom ? 1 : 0;
  const std::span<const std::uint8_t> sites(ws.occupied.data(), n);
  world::distance_transform(sites, grid.width, grid.height,
                            std::span<double>(ws.squared_distance.data(), n),
                            std::span<std::int32_t>(ws.nearest.data(), n), ws.transform);
  const double below = blocked_below_squared(clearance_m, grid.resolution_m);
  for (std::size_t i = 0; i < n; ++i) ws.blocked[i] = ws.squared_distance[i] < below ? 1 : 0;
}

void plan(const world::OccupancyGrid& grid, const Vec2& start, const Vec2& goal, double clearance_m,
          PlannerWorkspace& ws, Path& path) {
  check_grid(grid, clearance_m, "plan");
  if (grid.origin.z() != 0.0)
    throw std::invalid_argument("plan: only grids without yaw (origin yaw 0)");
  if (!start.allFinite() || !goal.allFinite())
    throw std::invalid_argument("plan: start and goal must be finite");
  auto cell_of = [&](const Vec2& p) {
    const Vec2 q = (p - grid.origin.head<2>()) / grid.resolution_m;
    // Clamped before the conversion so that a far point cannot overflow int; still outside.
    return Cell{static_cast<int>(std::clamp(std::floor(q.x()), -1.0, 1.0 * grid.width)),
                static_cast<int>(std::clamp(std::floor(q.y()), -1.0, 1.0 * grid.height))};
  };
  inflate(grid, clearance_m, ws);
  const std::size_t n = grid.cells.size();
  astar(std::span<const std::uint8_t>(ws.blocked.data(), n), grid.width, grid.height,
        grid.resolution_m, cell_of(start), cell_of(goal), ws, path);
  for (const Cell& c : path.cells) {
    path.points.push_back(grid.origin.head<2>() +
                          grid.resolution_m * Vec2(c.col + 0.5, c.row + 0.5));
  }
}

bool path_is_free(const world::OccupancyGrid& grid, double clearance_m, const Path& path,
                  std::size_t from) {
  check_grid(grid, clearance_m, "path_is_free");
  if (path.status != PlanStatus::found) return false;
  const double below = blocked_below_squared(clearance_m, grid.resolution_m);
  // Cells with an integer offset (dx, dy) of dx^2 + dy^2 < below lie within |dx|, |dy| < reach.
  const int reach = static_cast<int>(std::ceil(std::sqrt(below)));
  for (std::size_t k = from; k < path.cells.size(); ++k) {
    const Cell& c = path.cells[k];
    if (c.col < 0 || c.row < 0 || c.col >= grid.width || c.row >= grid.height) return false;
    for (int dy = -reach; dy <= reach; ++dy) {
      const int y = c.row + dy;
      if (y < 0 || y >= grid.height) continue;
      for (int dx = -reach; dx <= reach; ++dx) {
        const int x = c.col + dx;
        if (x < 0 || x >= grid.width) continue;
        if (static_cast<double>(dx * dx + dy * dy) < below && grid.at(x, y) >= kRosMapOccupiedFrom)
          return false;
      }
    }
  }
  return true;
}

ClearanceUsed plan_with_fallback(const world::OccupancyGrid& grid, const Vec2& start,
                                 const Vec2& goal, double preferred_m, double fallback_m,
                                 PlannerWorkspace& ws, Path& path) {
  plan(grid, start, goal, preferred_m, ws, path);
  if (path.status == PlanStatus::found) return ClearanceUsed::preferred;
  plan(grid, start, goal, fallback_m, ws, path);
  return path.status == PlanStatus::found ? ClearanceUsed::fallback : ClearanceUsed::none;
}

}  // namespace fleetform::nav
