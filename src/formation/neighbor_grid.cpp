#include "fleetform/formation/neighbor_grid.hpp"

#include <algorithm>

namespace fleetform::formation {

namespace {

// Bucket table size: a power of two >= 2 n keeps the expected bucket load below one cell.
std::size_t bucket_count_for(std::size_t points) {
  std::size_t buckets = 16;
  while (buckets < 2 * points) buckets *= 2;
  return buckets;
}

}  // namespace

NeighborGrid::NeighborGrid(double cell_size_m) {
  set_cell_size(cell_size_m);
}

void NeighborGrid::set_cell_size(double cell_size_m) {
  cell_ = cell_size_m > 0.0 && std::isfinite(cell_size_m) ? cell_size_m : 1.0;
  inv_cell_ = 1.0 / cell_;
}

void NeighborGrid::reserve(std::size_t points) {
  const std::size_t buckets = bucket_count_for(points);
  if (bucket_start_.capacity() < buckets + 1) bucket_start_.reserve(buckets + 1);
  point_bucket_.reserve(points);
  entries_.reserve(points);
}

void NeighborGrid::build(std::span<const Vec2> points) {
  const std::size_t n = points.size();
  const std::size_t buckets = bucket_count_for(n);
  mask_ = buckets - 1;
  bucket_start_.assign(buckets + 1, 0u);  // no allocation once capacity suffices
  point_bucket_.resize(n);
  entries_.resize(n);
  // Counting sort by bucket, stable in the point index (deterministic query order).
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t b = bucket_of(cell_coord(points[i].x()), cell_coord(points[i].y()));
    point_bucket_[i] = static_cast<std::uint32_t>(b);
    ++bucket_start_[b + 1];
  }
  for (std::size_t b = 0; b < buckets; ++b) bucket_start_[b + 1] += bucket_start_[b];
  // Fill using bucket_start_[b] as a cursor, then shift back (start[b] = old start[b]).
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t slot = bucket_start_[point_bucket_[i]]++;
    entries_[slot] =
        Entry{points[i], cell_coord(points[i].x()), cell_coord(points[i].y()), static_cast<int>(i)};
  }
  for (std::size_t b = buckets; b > 0; --b) bucket_start_[b] = bucket_start_[b - 1];
  bucket_start_[0] = 0;
}

}  // namespace fleetform::formation
