#include "fleetform/world/distance_transform.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace fleetform::world {

namespace {

// A large finite stand-in for "no site" (the paper's INF): infinities would give inf - inf in the
// intersection of two parabolas.
constexpr double kFar = 1e20;

// 1-D transform of f over n samples: d[q] = min_p (q - p)^2 + f[p], arg[q] = that p.
void transform_1d(int n, DistanceTransformScratch& s) {
  int k = 0;
  s.v[0] = 0;
  s.z[0] = -std::numeric_limits<double>::infinity();
  s.z[1] = std::numeric_limits<double>::infinity();
  for (int q = 1; q < n; ++q) {
    // x: where the parabola from q meets the lowest one so far; z[0] = -inf ends the loop.
    double x = 0.0;
    while (true) {
      const int p = s.v[k];
      x = ((s.f[q] + static_cast<double>(q) * q) - (s.f[p] + static_cast<double>(p) * p)) /
          (2.0 * q - 2.0 * p);
      if (x > s.z[k]) break;
      --k;
    }
    ++k;
    s.v[k] = q;
    s.z[k] = x;
    s.z[k + 1] = std::numeric_limits<double>::infinity();
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (s.z[k + 1] < q) ++k;
    const int p = s.v[k];
    s.d[q] = static_cast<double>(q - p) * (q - p) + s.f[p];
    s.arg[q] = p;
  }
}

}  // namespace

void DistanceTransformScratch::reserve(std::size_t n) {
  f.resize(n);
  d.resize(n);
  v.resize(n);
  arg.resize(n);
  z.resize(n + 1);
}

void DistanceTransformScratch::reserve(int width, int height) {
  const std::size_t n = static_cast<std::size_t>(std::max(width, 0)) * std::max(height, 0);
  if (f.size() < static_cast<std::size_t>(std::max(width, height)))
    reserve(static_cast<std::size_t>(std::max(width, height)));
  if (nearest_row.size() < n) nearest_row.resize(n);
}

void distance_transform(std::span<const std::uint8_t> site, int width, int height,
                        std::span<double> squared_distance, std::span<std::int32_t> nearest) {
  DistanceTransformScratch s;
  distance_transform(site, width, height, squared_distance, nearest, s);
}

void distance_transform(std::span<const std::uint8_t> site, int width, int height,
                        std::span<double> squared_distance, std::span<std::int32_t> nearest,
                        DistanceTransformScratch& s) {
  const std::size_t n = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  if (width < 0 || height < 0 || site.size() != n || squared_distance.size() != n ||
      nearest.size() != n) {
    throw std::invalid_argument("distance_transform: the spans must all hold width * height cells");
  }
  if (n == 0) return;
  s.reserve(width, height);
  std::vector<std::int32_t>& nearest_row = s.nearest_row;  // pass 1: the nearest site's row
  for (int c = 0; c < width; ++c) {
    for (int r = 0; r < height; ++r)
      s.f[r] = site[static_cast<std::size_t>(r) * width + c] ? 0.0 : kFar;
    transform_1d(height, s);
    for (int r = 0; r < height; ++r) {
      const std::size_t i = static_cast<std::size_t>(r) * width + c;
      squared_distance[i] = s.d[r];
      nearest_row[i] = s.arg[r];
    }
  }
  for (int r = 0; r < height; ++r) {
    const std::size_t row = static_cast<std::size_t>(r) * width;
    for (int c = 0; c < width; ++c) s.f[c] = squared_distance[row + c];
    transform_1d(width, s);
    for (int c = 0; c < width; ++c) {
      const int col = s.arg[c];
      if (s.d[c] >= kFar) {
        squared_distance[row + c] = std::numeric_limits<double>::infinity();
        nearest[row + c] = -1;
      } else {
        squared_distance[row + c] = s.d[c];
        nearest[row + c] = static_cast<std::int32_t>(
            static_cast<std::size_t>(nearest_row[row + col]) * width + col);
      }
    }
  }
}

}  // namespace fleetform::world
