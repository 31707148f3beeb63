#pragma once
// Felzenszwalb and Huttenlocher's exact Euclidean distance transform ("Distance Transforms of
// Sampled Functions", Theory of Computing 8, 2012): the lower envelope of the parabolas
// (q - p)^2 + f(p), one pass per axis, O(n) per row and column. Besides the squared distance it
// keeps which site is nearest, so the nearest obstacle cell of every cell is known.
#include <cstdint>
#include <span>
#include <vector>

namespace fleetform::world {

/// Scratch buffers of the transform, sized once for grids up to `max(width, height)` cells.
struct DistanceTransformScratch {
  std::vector<double> f, d;
  std::vector<int> v, arg;
  std::vector<double> z;
  std::vector<std::int32_t> nearest_row;  // width * height (the overload with a scratch only)
  /// Sizes the 1-D buffers for `n` samples (max(width, height)).
  void reserve(std::size_t n);
  /// Sizes every buffer for a width x height grid, so that the overload below does not allocate.
  void reserve(int width, int height);
};

/// For every cell of a width x height grid (row-major), the squared distance in cells to the
/// nearest cell with site[i] != 0 and that cell's index (-1, distance +infinity, when there is no
/// site). Ties between equally near sites are broken the same way on every run.
/// @pre site.size() == squared_distance.size() == nearest.size() == width * height
/// @throws std::invalid_argument otherwise.
void distance_transform(std::span<const std::uint8_t> site, int width, int height,
                        std::span<double> squared_distance, std::span<std::int32_t> nearest);

/// The same with the caller's scratch: no allocation when `scratch` was reserved for this grid
/// size (it grows otherwise), so a grid can be transformed again every tick.
void distance_transform(std::span<const std::uint8_t> site, int width, int height,
                        std::span<double> squared_distance, std::span<std::int32_t> nearest,
                        DistanceTransformScratch& scratch);

}  // namespace fleetform::world
