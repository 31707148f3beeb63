#pragma once
// Uniform spatial grid for neighbour queries, so that neighbour search is linear in the fleet size
// (docs/design.md §1.3). Points are binned into square cells of side `cell_size_m` (normally the
// sensing range), cells are hashed into a power-of-two bucket table, and the points are stored
// bucket by bucket with a stable counting sort. build() is O(n) and, once the capacity for n
// points has been reached (reserve() or a first build), allocates nothing. A query visits the
// cells overlapping the disc and reports every point within the radius exactly once.
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "fleetform/common/types.hpp"

namespace fleetform::formation {

class NeighborGrid {
 public:
  /// cell_size_m as for set_cell_size(). Never throws.
  explicit NeighborGrid(double cell_size_m = 4.0);

  /// Cell side (m); a value that is not finite and > 0 is replaced by 1 m. Call build() again
  /// before the next query: the stored points are binned with the old side. Never throws.
  void set_cell_size(double cell_size_m);
  double cell_size_m() const { return cell_; }

  /// Preallocates for up to `points` points so that build() never allocates (may throw
  /// std::bad_alloc).
  void reserve(std::size_t points);

  /// Bins the points; ids reported by queries are indices into `points`. The grid copies the
  /// positions, so `points` may change afterwards (queries then see the positions at build time).
  /// Non-finite points are stored but never reported (their distance test fails).
  /// @pre points.size() < 2^31. Allocates only beyond the reserved capacity.
  void build(std::span<const Vec2> points);

  std::size_t size() const { return entries_.size(); }

  /// Calls f(id, position) for every point with |position - p| <= radius_m, in a deterministic
  /// order (cells row by row, points within a cell by increasing id). No allocation. A negative or
  /// NaN radius_m, or a non-finite p, reports nothing. Throws only what f throws.
  template <class F>
  void for_each_within(const Vec2& p, double radius_m, F&& f) const;

 private:
  struct Entry {
    Vec2 position;
    std::int64_t cx;
    std::int64_t cy;
    int id;
  };

  std::int64_t cell_coord(double v) const {
    // Clamp so that far-away or non-finite points still map to a valid integer cell.
    constexpr double kLimit = 4.0e15;
    const double c = std::floor(v * inv_cell_);
    if (!(c > -kLimit)) return static_cast<std::int64_t>(-kLimit);  // also NaN
    if (c > kLimit) return static_cast<std::int64_t>(kLimit);
    return static_cast<std::int64_t>(c);
  }
  std::size_t bucket_of(std::int64_t cx, std::int64_t cy) const {
    std::uint64_t h = static_cast<std::uint64_t>(cx) * 0x9E3779B97F4A7C15ULL ^
                      static_cast<std::uint64_t>(cy) * 0xC2B2AE3D27D4EB4FULL;
    h ^= h >> 29;
    return static_cast<std::size_t>(h) & mask_;
  }

  double cell_ = 4.0;
  double inv_cell_ = 0.25;
  std::size_t mask_ = 0;
  std::vector<std::uint32_t> bucket_start_;  // bucket b occupies [start[b], start[b+1])
  std::vector<std::uint32_t> point_bucket_;  // scratch: bucket of each input point
  std::vector<Entry> entries_;
};

template <class F>
void NeighborGrid::for_each_within(const Vec2& p, double radius_m, F&& f) const {
  if (entries_.empty() || !(radius_m >= 0.0) || !p.allFinite()) return;
  const double r2 = radius_m * radius_m;
  const std::int64_t x0 = cell_coord(p.x() - radius_m), x1 = cell_coord(p.x() + radius_m);
  const std::int64_t y0 = cell_coord(p.y() - radius_m), y1 = cell_coord(p.y() + radius_m);
  for (std::int64_t cy = y0; cy <= y1; ++cy) {
    for (std::int64_t cx = x0; cx <= x1; ++cx) {
      const std::size_t b = bucket_of(cx, cy);
      for (std::uint32_t k = bucket_start_[b]; k < bucket_start_[b + 1]; ++k) {
        const Entry& e = entries_[k];
        // Other cells hashed into the same bucket are skipped, so no point is reported twice.
        if (e.cx != cx || e.cy != cy) continue;
        if ((e.position - p).squaredNorm() <= r2) f(e.id, e.position);
      }
    }
  }
}

}  // namespace fleetform::formation
