#pragma once
// The moving discs of a tick (robot bodies) for ray casting: a hashed uniform grid rebuilt from
// the arrays of centres and radii every tick (counting sort, O(n), no allocation once reserved),
// walked along a ray like the World's index. A caster excludes its own body by index.
#include <cstdint>
#include <span>
#include <vector>

#include "fleetform/common/types.hpp"
#include "fleetform/world/primitives.hpp"
#include "fleetform/world/ray_fan.hpp"

namespace fleetform::world {

class BodyIndex {
 public:
  /// @param cell_size_m side of the grid cells (a non-positive or non-finite value reads as 1 m);
  ///        about twice the largest body radius works well.
  explicit BodyIndex(double cell_size_m = 1.5);

  /// Sizes the storage for `bodies` discs of radius <= cell size / 2 (each in at most 4 cells),
  /// so build() does not allocate.
  void reserve(std::size_t bodies);
  /// Indexes the discs (centers[i], radii[i]); the spans are copied.
  /// @pre centers.size() == radii.size(), finite centres, radii >= 0
  /// @throws std::invalid_argument otherwise.
  void build(std::span<const Vec2> centers, std::span<const double> radii);

  std::size_t size() const { return centers_.size(); }
  /// First t in [0, max_range_m] where o + t d meets a disc other than `exclude` (-1: none
  /// excluded), 0 when o is inside one, else kNoHit. @pre |d| = 1.
  double raycast(const Vec2& o, const Vec2& d, double max_range_m, int exclude) const;

  /// Lowers out[k] to the first hit of beam k of `fan` on a body other than `exclude`, when that
  /// is nearer (and within fan.max_range_m): the same values as raycast() per beam, with the
  /// bodies within range gathered once. No allocation once `scratch` is reserved for size().
  /// @pre directions.size() == out.size() == fan.beams, fan.increment_rad > 0
  /// @throws std::invalid_argument otherwise.
  void raycast_fan(const RayFan& fan, std::span<const Vec2> directions, int exclude,
                   FanScratch& scratch, std::span<double> out) const;
  /// The same at a given SIMD level (World::raycast_fan's): the same values at every level.
  /// @throws std::invalid_argument also when this CPU lacks `level`.
  void raycast_fan(const RayFan& fan, std::span<const Vec2> directions, int exclude,
                   FanScratch& scratch, std::span<double> out, SimdLevel level) const;

 private:
  std::int64_t coord(double v) const {
    return static_cast<std::int64_t>(std::floor(v * inv_cell_));
  }
  std::size_t bucket(std::int64_t x, std::int64_t y) const;

  double cell_ = 1.5, inv_cell_ = 1.0 / 1.5;
  std::size_t mask_ = 0;
  std::vector<Vec2> centers_;
  std::vector<double> radii_;
  std::vector<std::uint32_t> bucket_start_;
  std::vector<std::uint32_t> entries_;  // body indices by bucket
  std::vector<std::uint32_t> pair_bucket_;
  std::vector<std::uint32_t> pair_body_;
};

}  // namespace fleetform::world
