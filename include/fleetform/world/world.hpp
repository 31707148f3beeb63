#pragma once
// The static geometry of a world as one queryable object (docs/world.md): discs, polygons and
// walls of a WorldConfig, its optional outer wall (bounds) and an optional occupancy-grid map.
// Built once; every query is a const function that neither allocates nor throws, so one World
// serves every robot and thread at once.
//
// A uniform grid over the obstacles' bounding boxes (the index) makes the cost of a query depend
// on the obstacles near it, not on their count: distance queries search rings of index cells
// outwards until the ring's lower bound exceeds the best distance so far, ray casts walk the
// index cells along the ray (DDA) until the best hit lies before the current cell's exit.
//
// Signed distance of the union of obstacles: min over obstacles of each one's signed distance
// (exact outside every obstacle; inside, the depth in the deepest obstacle containing the point).
#include <optional>
#include <vector>

#include "fleetform/world/grid_map.hpp"
#include "fleetform/world/primitives.hpp"
#include "fleetform/world/ray_fan.hpp"
#include "fleetform/world/world_config.hpp"

namespace fleetform::world {

class World {
 public:
  /// An empty world: nothing to hit, every distance +infinity.
  World() = default;
  /// @param index_cell_m side of the index cells; 0 picks one from the obstacles' extent and
  ///        count (about one primitive per cell).
  /// @pre validate(config) is empty, index_cell_m >= 0 and finite
  /// @throws std::invalid_argument listing the problems (`obstacles[3].polygon[2]: ...`).
  explicit World(const WorldConfig& config, std::optional<GridMap> map = std::nullopt,
                 double index_cell_m = 0.0);

  /// Whether p is inside an obstacle (boundary included), outside the bounds or in a solid cell.
  bool contains(const Vec2& p) const;
  /// Signed distance from p to the nearest obstacle surface (< 0 inside) and that point.
  NearestPoint nearest(const Vec2& p) const;
  double signed_distance(const Vec2& p) const { return nearest(p).signed_distance_m; }
  /// First hit distance along o + t d, t in [0, max_range_m]: 0 when o is inside an obstacle,
  /// kNoHit when nothing is hit within the range. Touching a surface counts as a hit.
  /// @pre |d| = 1 (not checked: a query must be cheap).
  double raycast(const Vec2& o, const Vec2& d, double max_range_m) const;

  /// raycast() along every beam of `fan` at once: out[k] = raycast(fan.origin, directions[k],
  /// fan.max_range_m), bit for bit, gathering the primitives within range once (ray_fan.hpp).
  /// No allocation once `scratch` is reserved for primitive_count().
  /// @pre directions.size() == out.size() == fan.beams (directions from prepare_directions),
  ///      fan.increment_rad > 0. @throws std::invalid_argument otherwise.
  void raycast_fan(const RayFan& fan, std::span<const Vec2> directions, FanScratch& scratch,
                   std::span<double> out) const;
  /// The same at a given SIMD level (the other overload uses the process's, simd_level()): the
  /// arcs of the gathered primitives are computed for all of them at once with that level's
  /// vectors, `scalar` one by one; the ranges are the same bits at every level.
  /// @throws std::invalid_argument also when this CPU lacks `level`.
  void raycast_fan(const RayFan& fan, std::span<const Vec2> directions, FanScratch& scratch,
                   std::span<double> out, SimdLevel level) const;

  const WorldConfig& config() const { return config_; }
  const std::optional<GridMap>& map() const { return map_; }
  /// Number of primitives (discs, polygon edges, wall segments) in the index.
  std::size_t primitive_count() const { return discs_.size() + segments_.size(); }

 private:
  struct Disc {
    Vec2 center;
    double radius;
  };
  struct Segment {  // a polygon edge (radius 0) or a piece of a wall (radius = thickness / 2)
    Vec2 a, b;
    double radius;
  };
  struct Polygon {
    std::size_t first, count;  // into vertices_
  };
  // Index entries: the kind in the top two bits, the primitive's number below.
  enum : std::uint32_t { kDisc = 0u << 30, kSegment = 1u << 30, kArea = 2u << 30 };
  static constexpr std::uint32_t kKindMask = 3u << 30;

  void build_index(double cell_m);
  int cell_x(double x) const;
  int cell_y(double y) const;
  template <class F>
  void for_each_in_cell(int cx, int cy, F&& f) const {
    const std::size_t c = static_cast<std::size_t>(cy) * nx_ + cx;
    for (std::uint32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) f(cell_entries_[k]);
  }
  // raycast_fan's beam tests of the gathered scratch.candidates, through the vectorised arcs
  // (fan_kernels.hpp) or one primitive after another.
  void cast_candidates(const RayFan& fan, std::span<const Vec2> directions, FanScratch& scratch,
                       std::span<double> out, SimdLevel level) const;
  void cast_candidates_scalar(const RayFan& fan, std::span<const Vec2> directions,
                              FanScratch& scratch, std::span<double> out) const;
  double polygon_edge_distance(const Polygon& polygon, const Vec2& p, Vec2& point) const;
  bool inside_entry(std::uint32_t entry, const Vec2& p) const;

  WorldConfig config_;
  std::optional<GridMap> map_;
  std::vector<Disc> discs_;
  std::vector<Segment> segments_;
  std::vector<Polygon> polygons_;
  std::vector<Vec2> vertices_;
  std::vector<int> segment_polygon_;  // per segment: its polygon, or -1 for a wall piece
  // The index: nx_ x ny_ cells of side cell_ from lo_, entries of cell i in
  // cell_entries_[cell_start_[i] .. cell_start_[i + 1]).
  Vec2 lo_ = Vec2::Zero();
  double cell_ = 1.0, inv_cell_ = 1.0;
  int nx_ = 0, ny_ = 0;
  std::vector<std::uint32_t> cell_start_;
  std::vector<std::uint32_t> cell_entries_;
};

}  // namespace fleetform::world
